// Library bounds of the closed-loop simulator (issue 18, limits.hpp): a replan period below
// kMinReplanPeriod_s returns a status (aborted) instead of never returning; a refinement of
// INT_MAX is capped (no signed overflow, no crash); collisions and rule violations are counted
// apart; a run that planned nothing at t = 0 reports no initial-plan latency.
#include <gtest/gtest.h>

#include <chrono>
#include <climits>

#include "sbmpo/constraints.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

struct Fixture {
  sc::RendezvousPlanner<> planner;
  sc::GoalRegion goal = sc::paper_goal();
  sc::RendezvousSettings s;
  Fixture() {
    s.max_iterations = 20000;
    s.time_budget_s = 0.0;
    EXPECT_EQ(planner.configure(sc::SpacecraftParams{}, goal, sc::NoObstacles{}, s), sbmpo::Status::Ok);
  }
};

}  // namespace

TEST(ClosedLoopBounds, TinyReplanPeriodReturnsAStatus) {
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.replan_every_s = 1e-300;
  opt.replan_budget_s = 0.01;
  const auto t0 = std::chrono::steady_clock::now();
  const sc::RunOutcome out = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                              f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, 1);
  EXPECT_TRUE(out.aborted);
  EXPECT_FALSE(out.success);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  opt.replan_every_s = sc::limits::kMinReplanPeriod_s * 0.5;
  EXPECT_TRUE(sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal, f.s.model,
                               sc::FreeSpace{}, sc::NoObstacles{}, opt, 1)
                  .aborted);
}

TEST(ClosedLoopBounds, HugeRefinementIsCappedNotOverflowed) {
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.replan = false;
  opt.record_trajectory = false;
  opt.refinement = INT_MAX;
  const sc::RunOutcome out = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                              f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, 1);
  EXPECT_TRUE(out.in_goal) << "the capped refinement still flies the plan";
  EXPECT_FALSE(out.initial_plan_attempted);
}

TEST(ClosedLoopBounds, CollisionsAndRuleViolationsAreCountedApart) {
  std::vector<sc::RunOutcome> runs(4);
  runs[0].success = true;
  runs[1].collision_free = false;
  runs[1].obstacle_contact = true;
  runs[2].collision_free = false;
  runs[2].rule_violation = true;
  runs[3].initial_plan_attempted = true;
  runs[3].initial_plan_latency_s = 0.25;
  const sc::CampaignSummary s = sc::summarize(runs);
  EXPECT_EQ(s.collisions, 1);
  EXPECT_EQ(s.rule_violations, 1);
  EXPECT_EQ(s.initial_plans, 1);
  EXPECT_DOUBLE_EQ(s.initial_plan_latency_s.p50, 0.25) << "runs that did not plan at t = 0 are not 0 s latencies";
}

//! The checker's first part is the obstacles: a composite whose second part alone rejects a
//! state is a rule violation, not a collision.
struct Reject {
  bool state_valid(const sc::State& x) const noexcept { return x[0] < -50.0; }
  bool edge_valid(const sc::State&, const sc::State& b, double) const noexcept { return state_valid(b); }
};
TEST(ClosedLoopBounds, ARuleOfTheCheckerIsNotACollision) {
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.replan = false;
  const sbmpo::AllOf<sc::NoObstacles, Reject> checker{};
  const sc::RunOutcome out = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                              f.s.model, sc::FreeSpace{}, checker, opt, 1);
  EXPECT_FALSE(out.collision_free);
  EXPECT_TRUE(out.rule_violation);
  EXPECT_FALSE(out.obstacle_contact);
}
