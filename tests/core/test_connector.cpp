// Analytic expansion (Connector): an exact bang-bang connection is integrated through the model,
// accepted only when valid and inside the goal, appended with its own durations, and replays.
#include <gtest/gtest.h>

#include <cmath>

#include "test_fixtures.hpp"

using namespace fixtures;
using DI1 = sbmpo::models::DoubleIntegrator<1>;

namespace {
// Rest-to-rest-capable 1-D bang-bang connector toward x = 0, v = 0 with |a| <= 1:
// accelerate toward the switching curve, then brake. Declines when |x| > radius.
struct BangBangConnector {
  double radius_m = 1e9;
  int calls = 0;
  int operator()(const DI1::State& s, DI1::Control* u, double* dt, int cap) {
    ++calls;
    if (std::fabs(s[0]) > radius_m || cap < 2) return 0;
    const double x = s[0], v = s[1];
    // side of the switching curve x = -v|v|/2
    const double sw = x + 0.5 * v * std::fabs(v);
    const double a1 = sw > 0 ? -1.0 : 1.0;
    // first arc with a1 until reaching the curve: solve for peak velocity
    const double vm = a1 * std::sqrt(0.5 * v * v - a1 * x);  // x -/+ v^2/2 is constant on each arc
    const double t1 = (vm - v) / a1, t2 = std::fabs(vm);
    int n = 0;
    if (t1 > 1e-12) {
      u[n] = DI1::Control(a1);
      dt[n++] = t1;
    }
    if (t2 > 1e-12) {
      u[n] = DI1::Control(-a1);
      dt[n++] = t2;
    }
    return n;
  }
};
using PlannerC = sbmpo::Planner<DI1::State, DI1::Control, DI1, sbmpo::models::DoubleIntegratorMinTime<1>,
                                sbmpo::ComponentToleranceGoal<DI1::State>, sbmpo::ElapsedTimeCost,
                                sbmpo::UniformBoxSampler<DI1::Control>, BangBangConnector>;
sbmpo::Params params1() {
  sbmpo::Params p;
  p.step_s = 0.5;
  p.samples_per_expansion = 6;
  p.max_nodes = 20000;
  p.grid(0, 0, 0.05).grid(1, 1, 0.05);
  return p;
}
}  // namespace

TEST(Connector, ExactConnectionIsAcceptedAndReplays) {
  sbmpo::ComponentToleranceGoal<DI1::State> goal;
  goal.require(0, 0.0, 1e-6).require(1, 0.0, 1e-6);  // exact goal: sampling alone cannot hit it
  sbmpo::models::DoubleIntegratorMinTime<1> h;
  h.goal.setZero();
  BangBangConnector c;
  c.radius_m = 2.0;  // only near the goal
  PlannerC planner(DI1{}, h, {}, sbmpo::UniformBoxSampler<DI1::Control>(DI1::Control(-1), DI1::Control(1)),
                   params1(), c);
  const DI1::State s0(5.0, 0.0);
  const auto& r = planner.plan(s0, goal);
  ASSERT_TRUE(r.solved());
  EXPECT_GE(r.connected_segments, 1);
  EXPECT_GT(r.iterations, 1) << "the connector declines far from the goal, so search happened";
  EXPECT_TRUE(goal.contains(r.states.back()));
  // replay with the returned durations
  DI1::State x = s0;
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    const double dt = r.times_s[i + 1] - r.times_s[i];
    EXPECT_GT(dt, 0.0);
    DI1::State n;
    ASSERT_TRUE(DI1{}.propagate(x, r.controls[i], dt, n));
    x = n;
    EXPECT_NEAR((x - r.states[i + 1]).norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(r.cost, r.times_s.back(), 1e-9);
  // the minimum time from rest at 5 m is 2 sqrt(5) = 4.47 s: the plan cannot beat it
  EXPECT_GE(r.cost, 2 * std::sqrt(5.0) - 1e-9);
}

TEST(Connector, InvalidConnectionIsRejected) {
  sbmpo::ComponentToleranceGoal<DI1::State> goal;
  goal.require(0, 0.0, 1e-6).require(1, 0.0, 1e-6);
  DI1 walled;
  walled.pos_min << -0.05;  // the bang-bang from x = 0.4 m at -1 m/s dips to -0.1 m
  sbmpo::Params p = params1();
  p.max_iterations = 1;
  PlannerC planner(walled, {}, {}, sbmpo::UniformBoxSampler<DI1::Control>(DI1::Control(-1), DI1::Control(1)), p,
                   BangBangConnector{});
  const auto& r = planner.plan(DI1::State(0.4, -1.0), goal);
  EXPECT_FALSE(r.solved());
  EXPECT_EQ(r.connect_attempts, 1);
  EXPECT_EQ(r.connected_segments, 0);
}
