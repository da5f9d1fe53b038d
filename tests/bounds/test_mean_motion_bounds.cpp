// The HCW mean motion's range, one rule in limits.hpp for the library's two validators (the
// dynamics policy and the problem's dynamics choice): a denormal or tiny rate, which silently
// disabled the connection's closed forms, and a rate above 0.01 rad/s are refused; the bounds
// themselves are accepted (README: "[1e-6, 0.01] rad/s").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sc = sbmpo::spacecraft;

namespace {
const char* hcw_error(double n) { return sc::Hcw(n).validate(); }
const char* choice_error(double n) {
  sc::DynamicsChoice d;
  d.model = sc::DynamicsChoice::Model::Hcw;
  d.mean_motion_radps = n;
  return d.validate();
}
}  // namespace

TEST(MeanMotionBounds, BothValidatorsFollowLimits) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {0.0, -1e-3, 4.9e-324, 1e-300, 9.99e-7, 0.0100000001, 1.0, nan, inf}) {
    EXPECT_NE(hcw_error(bad), nullptr) << bad;
    EXPECT_NE(choice_error(bad), nullptr) << bad;
  }
  for (const double good : {sc::limits::kMinMeanMotion_radps, 1.1313e-3, sc::limits::kMaxMeanMotion_radps}) {
    EXPECT_EQ(hcw_error(good), nullptr) << good;
    EXPECT_EQ(choice_error(good), nullptr) << good;
  }
  // 400 km (the shipped scenarios) and GEO lie inside.
  EXPECT_EQ(hcw_error(sc::Hcw::for_altitude_km(400.0).mean_motion_radps), nullptr);
  EXPECT_EQ(hcw_error(sc::Hcw::for_altitude_km(35786.0).mean_motion_radps), nullptr);
}
