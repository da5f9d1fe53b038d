// The closed-loop simulator (closed_loop.hpp): with zero dispersions and no replanning it flies
// the plan and ends where the plan ends; a run is reproduced from its seed alone; dispersions
// move the truth, replanning brings it to the goal, and the truth checker's verdict is applied.
#include <gtest/gtest.h>

#include <cmath>

#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

sc::RendezvousSettings settings() {
  sc::RendezvousSettings s;
  s.max_iterations = 20000;
  s.time_budget_s = 0.0;  // no wall clock: the plans are a function of the seed alone
  return s;
}

sc::Dispersions issue_dispersions() {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  sc::Dispersions d;
  d.start_position_m = 1.0;
  d.start_velocity_mps = 0.005;
  d.start_attitude_rad = 1.0 * deg;
  d.start_angular_velocity_radps = 0.05 * deg;
  d.navigation_position_m = 0.05;
  d.navigation_velocity_mps = 0.0005;
  d.navigation_attitude_rad = 0.1 * deg;
  d.navigation_angular_velocity_radps = 0.005 * deg;
  d.thrust_scale = 0.02;
  d.thrust_misalignment_rad = 0.5 * deg;
  d.torque_scale = 0.02;
  return d;
}

//! Rejects every state within 5 m of a point (target frame): a stand-in obstacle for the truth.
struct Ball {
  Eigen::Vector3d c;
  bool state_valid(const sc::State& x) const noexcept { return (x.segment<3>(sc::kPos) - c).norm() > 5.0; }
  bool edge_valid(const sc::State&, const sc::State& b, double) const noexcept { return state_valid(b); }
};

struct Fixture {
  sc::RendezvousPlanner<> planner;
  sc::GoalRegion goal = sc::paper_goal();
  sc::RendezvousSettings s = settings();
  explicit Fixture(int substeps = 1) {
    s.model.substeps = substeps;
    EXPECT_EQ(planner.configure(sc::SpacecraftParams{}, goal, sc::NoObstacles{}, s), sbmpo::Status::Ok);
  }
};

}  // namespace

// The truth is integrated 4x finer than the plan: what separates them is the plan's own RK4
// error (2.1e-5 m at the end with the default 1 sub-step per 5 s edge while the body slews). With
// 4 sub-steps in the planner's model that error drops below 1e-7 m (fourth order), so the 1e-6
// bound tests the execution, not the planner's step size.
TEST(ClosedLoop, ZeroDispersionsOpenLoopEndsWhereThePlanEnds) {
  Fixture f(4);
  const auto nominal = f.planner.plan(sc::paper_start_state());  // a copy
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.replan = false;
  const sc::RunOutcome out = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                              f.goal, f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, 7);
  const sc::State& end = nominal.states.back();
  const sc::State& got = out.states.back();
  EXPECT_LT((got.segment<3>(sc::kPos) - end.segment<3>(sc::kPos)).norm(), 1e-6);
  EXPECT_LT((got.segment<3>(sc::kVel) - end.segment<3>(sc::kVel)).norm(), 1e-6);
  EXPECT_NEAR(out.duration_s, nominal.times_s.back(), 1e-9);
  EXPECT_EQ(out.replans, 0);
  EXPECT_TRUE(out.success);
  // One row per flown stretch (a plan segment: no replan cuts one here), and the last state.
  EXPECT_EQ(out.states.size(), nominal.states.size());
  // Δv of the truth equals the plan's with perfect actuators.
  EXPECT_NEAR(out.delta_v_mps, f.planner.metrics(nominal).delta_v_mps, 1e-9);
}

TEST(ClosedLoop, ZeroDispersionsUnderHcwEndWhereThePlanEnds) {
  sc::RendezvousPlanner<sc::NoObstacles, sc::Hcw> planner;
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0);
  sc::RendezvousSettings s = settings();
  s.model.substeps = 4;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s, hcw),
            sbmpo::Status::Ok);
  const auto nominal = planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<sc::NoObstacles, sc::Hcw> rp(planner);
  sc::ClosedLoopOptions opt;
  opt.replan = false;
  const sc::RunOutcome out = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                              sc::paper_goal(), s.model, hcw, sc::NoObstacles{}, opt, 7);
  const sc::State& end = nominal.states.back();
  EXPECT_LT((out.states.back().segment<3>(sc::kPos) - end.segment<3>(sc::kPos)).norm(), 1e-6);
  EXPECT_LT((out.states.back().segment<3>(sc::kVel) - end.segment<3>(sc::kVel)).norm(), 1e-6);
}

TEST(ClosedLoop, ARunIsReproducedFromItsSeedAlone) {
  sc::ClosedLoopOptions opt;
  opt.dispersions = issue_dispersions();
  opt.replan_every_s = 30.0;
  opt.replan_budget_s = 0.0;  // the planner's own: none (iteration limits only)
  const std::uint64_t seed5 = sc::run_seed(1, 5);
  // A campaign: runs 0..5 in order through one planner.
  sc::RunOutcome in_campaign;
  {
    Fixture f;
    const auto nominal = f.planner.plan(sc::paper_start_state());
    sc::Replanner<> rp(f.planner);
    for (int k = 0; k <= 5; ++k)
      in_campaign = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                     f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, sc::run_seed(1, k), k);
  }
  // Run 5 alone, in a fresh planner.
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  sc::Replanner<> rp(f.planner);
  const sc::RunOutcome alone = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                                f.goal, f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, seed5, 5);
  ASSERT_EQ(in_campaign.seed, alone.seed);
  ASSERT_EQ(in_campaign.states.size(), alone.states.size());
  EXPECT_GT(alone.replans, 1);
  for (std::size_t i = 0; i < alone.states.size(); ++i) {
    ASSERT_EQ(in_campaign.states[i], alone.states[i]) << "row " << i;
    ASSERT_EQ(in_campaign.applied[i], alone.applied[i]) << "row " << i;
  }
  EXPECT_EQ(in_campaign.delta_v_mps, alone.delta_v_mps);
  // Another seed gives another start.
  const sc::RunOutcome other = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                                f.goal, f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt,
                                                sc::run_seed(1, 6), 6);
  EXPECT_NE(other.states.front(), alone.states.front());
}

TEST(ClosedLoop, ReplanningBringsDispersedRunsToTheGoal) {
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.dispersions = issue_dispersions();
  opt.replan_every_s = 30.0;
  opt.replan_budget_s = 0.0;
  int closed_ok = 0, open_ok = 0;
  for (int k = 0; k < 5; ++k) {
    const auto seed = sc::run_seed(3, k);
    opt.replan = true;
    const sc::RunOutcome c = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                              f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, seed, k);
    closed_ok += c.success ? 1 : 0;
    EXPECT_NE(c.states.front(), nominal.states.front()) << "the start is dispersed";
    EXPECT_EQ(c.replan_latency_s.size(), static_cast<std::size_t>(c.replans));
    opt.replan = false;
    const sc::RunOutcome o = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, f.goal,
                                              f.s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt, seed, k);
    open_ok += o.success ? 1 : 0;
    // Same seed, same draws in both modes.
    EXPECT_EQ(c.draws.start, o.draws.start);
    EXPECT_EQ(c.draws.thrust_scale, o.draws.thrust_scale);
  }
  EXPECT_EQ(closed_ok, 5);
  EXPECT_LT(open_ok, 5) << "a 1 m start error flown open loop misses a 1 m goal tolerance";
}

TEST(ClosedLoop, TheTruthCheckerDecidesCollisions) {
  Fixture f;
  const auto nominal = f.planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(f.planner);
  sc::ClosedLoopOptions opt;
  opt.replan = false;
  // A ball on the plan's path at its middle state: the truth touches it.
  const Ball on_path{nominal.states[nominal.states.size() / 2].segment<3>(sc::kPos)};
  const sc::RunOutcome hit = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                              f.goal, f.s.model, sc::FreeSpace{}, on_path, opt, 1);
  EXPECT_TRUE(hit.in_goal);
  EXPECT_FALSE(hit.collision_free);
  EXPECT_FALSE(hit.success);
  EXPECT_GT(hit.first_violation_time_s, 0.0);
  const Ball far{Eigen::Vector3d(500.0, 500.0, 500.0)};
  const sc::RunOutcome clear = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                                f.goal, f.s.model, sc::FreeSpace{}, far, opt, 1);
  EXPECT_TRUE(clear.success);
}

TEST(ClosedLoop, QuantilesAndSummary) {
  EXPECT_DOUBLE_EQ(sc::quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(sc::quantile({0.0, 10.0}, 0.95), 9.5);
  EXPECT_DOUBLE_EQ(sc::quantile({}, 0.5), 0.0);
  std::vector<sc::RunOutcome> runs(4);
  runs[0].success = true;
  runs[1].success = true;
  runs[2].collision_free = false;
  for (int i = 0; i < 4; ++i) runs[i].delta_v_mps = i;
  const sc::CampaignSummary s = sc::summarize(runs);
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.successes, 2);
  EXPECT_EQ(s.collisions, 1);
  EXPECT_DOUBLE_EQ(s.delta_v_mps.max, 3.0);
  EXPECT_DOUBLE_EQ(s.success_rate(), 0.5);
}
