// The Dormand-Prince 5(4) integrator (adaptive_integrator.hpp) against closed forms: its fixed-step
// order is 5, the error control meets the tolerance it is given, it lands on t1 exactly, and it
// reports bad input, non-finite derivatives and exhausted step budgets as statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/adaptive_integrator.hpp"

namespace {

using V2 = Eigen::Vector2d;
using V1 = Eigen::Matrix<double, 1, 1>;

const auto oscillator = [](double, const V2& x) noexcept { return V2(x[1], -x[0]); };

// y' = y t^2, y(0) = 1: y = exp(t^3 / 3) (time-dependent, so the stage times c_i are tested).
const auto cubic_growth = [](double t, const V1& y) noexcept { return V1(y[0] * t * t); };

double fixed_step_error(double h) {
  sbmpo::AdaptiveOptions o;
  o.rel_tol = 1e3;  // never rejects: the steps are max_step
  o.max_step = h;
  V1 y(1.0);
  const auto r = sbmpo::dormand_prince_integrate(cubic_growth, 0.0, y, 1.0, V1(1e3), o, h);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.rejected, 0);
  return std::fabs(y[0] - std::exp(1.0 / 3.0));
}

}  // namespace

// Halving a fixed step divides the global error by about 2^5 = 32.
TEST(DormandPrince, FixedStepOrderIsFive) {
  const double e1 = fixed_step_error(0.1), e2 = fixed_step_error(0.05), e3 = fixed_step_error(0.025);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  EXPECT_NEAR(p1, 5.0, 0.35) << e1 << " " << e2;
  EXPECT_NEAR(p2, 5.0, 0.35) << e2 << " " << e3;
}

// Ten periods of the harmonic oscillator: the error follows the tolerance down (the global error
// is a modest multiple of the per-step tolerance times the number of steps).
TEST(DormandPrince, ToleranceControlsTheError) {
  const double t1 = 20.0 * 3.14159265358979323846;
  double previous = 1.0;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    sbmpo::AdaptiveOptions o;
    o.rel_tol = tol;
    V2 x(1.0, 0.0);
    const auto r = sbmpo::dormand_prince_integrate(oscillator, 0.0, x, t1, V2::Constant(tol), o);
    ASSERT_TRUE(r.ok()) << tol;
    EXPECT_EQ(r.t_reached, t1);
    const double err = (x - V2(std::cos(t1), -std::sin(t1))).norm();
    EXPECT_LT(err, 50.0 * tol * r.accepted) << tol;
    EXPECT_LT(err, previous) << tol;
    previous = err;
    // FSAL: six evaluations per step after the first.
    EXPECT_EQ(r.evaluations, 1 + 6 * (r.accepted + r.rejected));
  }
}

// Many short calls with the hint passed back reach the same answer as one long call, to the
// tolerance, and the hint keeps the steps long (no shrinking to the interval length).
TEST(DormandPrince, ChainedCallsAndTheHint) {
  sbmpo::AdaptiveOptions o;
  o.rel_tol = 1e-11;
  V2 a(1.0, 0.0), b(1.0, 0.0);
  const auto whole = sbmpo::dormand_prince_integrate(oscillator, 0.0, a, 10.0, V2::Constant(1e-11), o);
  ASSERT_TRUE(whole.ok());
  double hint = 0.0, t = 0.0;
  int steps = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto r = sbmpo::dormand_prince_integrate(oscillator, t, b, t + 0.01, V2::Constant(1e-11), o, hint);
    ASSERT_TRUE(r.ok());
    hint = r.next_step;
    steps += r.accepted;
    t += 0.01;
  }
  EXPECT_LT((a - b).norm(), 1e-9);
  EXPECT_LE(steps, 1002);  // one step per 0.01 s interval (the first call may take two): no shrinking
  EXPECT_GT(hint, 0.01);
}

TEST(DormandPrince, StatusesInsteadOfFailures) {
  sbmpo::AdaptiveOptions o;
  V2 x(1.0, 0.0);
  EXPECT_EQ(sbmpo::dormand_prince_integrate(oscillator, 1.0, x, 0.0, V2::Constant(1e-9), o).status,
            sbmpo::AdaptiveStatus::BadInput);
  EXPECT_EQ(sbmpo::dormand_prince_integrate(oscillator, 0.0, x, 1.0, V2::Zero(), o).status,
            sbmpo::AdaptiveStatus::BadInput);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sbmpo::dormand_prince_integrate(oscillator, 0.0, x, nan, V2::Constant(1e-9), o).status,
            sbmpo::AdaptiveStatus::BadInput);
  // A derivative that turns NaN at t = 0.5: the step shrinks to nothing and stops there.
  const auto blows_up = [nan](double t, const V2& y) noexcept { return t > 0.5 ? V2(nan, nan) : V2(y[1], -y[0]); };
  V2 y(1.0, 0.0);
  const auto r = sbmpo::dormand_prince_integrate(blows_up, 0.0, y, 1.0, V2::Constant(1e-9), o);
  EXPECT_EQ(r.status, sbmpo::AdaptiveStatus::NonFinite);
  EXPECT_LE(r.t_reached, 0.5);
  EXPECT_TRUE(y.allFinite());
  // A step budget too small for the interval.
  o.max_steps = 3;
  V2 z(1.0, 0.0);
  const auto m = sbmpo::dormand_prince_integrate(oscillator, 0.0, z, 100.0, V2::Constant(1e-12), o);
  EXPECT_EQ(m.status, sbmpo::AdaptiveStatus::MaxSteps);
  EXPECT_GT(m.t_reached, 0.0);
  EXPECT_LT(m.t_reached, 100.0);
  // A zero-length interval does nothing.
  o.max_steps = 10;
  V2 w(1.0, 0.0);
  const auto zr = sbmpo::dormand_prince_integrate(oscillator, 2.0, w, 2.0, V2::Constant(1e-12), o);
  EXPECT_TRUE(zr.ok());
  EXPECT_EQ(zr.evaluations, 0);
  EXPECT_EQ(w, V2(1.0, 0.0));
  EXPECT_STREQ(sbmpo::adaptive_status_name(sbmpo::AdaptiveStatus::StepTooSmall), "step_too_small");
}

// A stiff problem at a tolerance the explicit method cannot meet with any step above min_step.
TEST(DormandPrince, StepTooSmallIsReported) {
  sbmpo::AdaptiveOptions o;
  o.rel_tol = 1e-12;
  o.min_step = 0.5;
  V1 y(1.0);
  const auto fast = [](double, const V1& v) noexcept { return V1(-1e4 * v[0]); };
  const auto r = sbmpo::dormand_prince_integrate(fast, 0.0, y, 10.0, V1(1e-12), o, 1.0);
  EXPECT_EQ(r.status, sbmpo::AdaptiveStatus::StepTooSmall);
}
