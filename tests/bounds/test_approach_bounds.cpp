// Bounded work of the approach checker (issue 18, limits.hpp): the HCW passive-safety decision
// has a work meter (one state check stays in milliseconds whatever the horizon and the options),
// the reported margin samples a bounded number of points, and rules handed to
// ApproachConstraints directly are validated: invalid rules (or a horizon above the bound)
// reject every state instead of being accepted.
#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <limits>

#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/limits.hpp"

namespace sc = sbmpo::spacecraft;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kLeoMeanMotion = 0.0011;  // rad/s

sc::ApproachRules rules(double horizon_s) {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 30.0};
  a.keep_out = {true, Vector3d::Zero(), 20.0};
  a.passive_safety = {true, horizon_s};
  return a;
}

sc::State state_at(const Vector3d& r, const Vector3d& v) {
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = r;
  x.segment<3>(sc::kVel) = v;
  x[sc::kQuat] = 1.0;
  return x;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(ApproachBounds, HugeHorizonIsRefusedNotSearched) {
  const sc::ApproachConstraints c(rules(1e12), sc::SpacecraftParams{}, kLeoMeanMotion);
  ASSERT_NE(c.invalid_rule(), nullptr);
  EXPECT_STREQ(c.invalid_rule(), "passive_safety.horizon_s");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(c.state_valid(state_at(Vector3d(-100.0, 40.0, 0.0), Vector3d(0.01, 0.0, 0.0))));
  EXPECT_EQ(c.first_violation(state_at(Vector3d(-100.0, 40.0, 0.0), Vector3d::Zero())), sc::ApproachRule::InvalidRules);
  EXPECT_LT(seconds(t0), 0.1);
}

TEST(ApproachBounds, InvalidRulesRejectEveryState) {
  sc::ApproachRules a = rules(1800.0);
  a.keep_out.radius_m = std::numeric_limits<double>::quiet_NaN();
  const sc::ApproachConstraints c(a, sc::SpacecraftParams{}, 0.0);
  ASSERT_NE(c.invalid_rule(), nullptr);
  EXPECT_FALSE(c.state_valid(state_at(Vector3d(-500.0, 0.0, 0.0), Vector3d::Zero())));
  const sc::ApproachConstraints ok(rules(1800.0), sc::SpacecraftParams{}, 0.0);
  EXPECT_EQ(ok.invalid_rule(), nullptr);
  EXPECT_TRUE(ok.state_valid(state_at(Vector3d(-500.0, 0.0, 0.0), Vector3d::Zero())));
}

TEST(ApproachBounds, OneHcwDecisionIsMeteredWhateverTheOptions) {
  sc::ApproachCheckOptions o;
  o.drift_samples = INT_MAX;  // the options are the caller's: the meter holds anyway
  o.max_drift_depth = 60;
  const sc::ApproachConstraints c(rules(sc::limits::kMaxPassiveSafetyHorizon_s), sc::SpacecraftParams{},
                                  kLeoMeanMotion, o);
  ASSERT_EQ(c.invalid_rule(), nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  int decided = 0;
  for (int i = 0; i < 20; ++i)
    decided += c.state_valid(state_at(Vector3d(-60.0 - i, 25.0, 3.0), Vector3d(0.02, -0.01, 0.0))) ? 1 : 0;
  (void)decided;
  // 20 decisions of at most kMaxDriftEvaluations drift evaluations each (about 1 ms each).
  EXPECT_LT(seconds(t0), 2.0);
  const auto t1 = std::chrono::steady_clock::now();
  const double m = c.passive_safety_margin_m(Vector3d(-60.0, 25.0, 3.0), Vector3d(0.02, -0.01, 0.0));
  EXPECT_FALSE(std::isnan(m));
  EXPECT_LT(seconds(t1), 1.0) << "the report margin samples at most kMaxDriftReportSamples points";
}
