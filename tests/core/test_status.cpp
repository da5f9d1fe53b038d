// Every invalid parameter gives InvalidParameters naming it (no crash, no exception), and each
// stopping criterion gives its own status.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "test_fixtures.hpp"

using namespace fixtures;

namespace {
const char* plan_invalid(const sbmpo::Params& p) {
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
  const auto& r = planner.plan(di3_start(), di3_goal());
  EXPECT_EQ(r.status, sbmpo::Status::InvalidParameters);
  EXPECT_TRUE(r.states.empty());
  return r.invalid_parameter ? r.invalid_parameter : "";
}
}  // namespace

TEST(Status, EveryInvalidParameterIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* name;
    void (*mutate)(sbmpo::Params&);
  };
  const Case cases[] = {
      {"step_s", [](sbmpo::Params& p) { p.step_s = 0.0; }},
      {"step_s", [](sbmpo::Params& p) { p.step_s = -1.0; }},
      {"step_s", [](sbmpo::Params& p) { p.step_s = std::numeric_limits<double>::quiet_NaN(); }},
      {"samples_per_expansion", [](sbmpo::Params& p) { p.samples_per_expansion = 0; }},
      {"max_iterations", [](sbmpo::Params& p) { p.max_iterations = 0; }},
      {"max_nodes", [](sbmpo::Params& p) { p.max_nodes = 0; }},
      {"max_nodes", [](sbmpo::Params& p) { p.max_nodes = -5; }},
      {"time_budget_s", [](sbmpo::Params& p) { p.time_budget_s = -1.0; }},
      {"time_budget_s", [](sbmpo::Params& p) { p.time_budget_s = std::numeric_limits<double>::infinity(); }},
      {"heuristic_weight", [](sbmpo::Params& p) { p.heuristic_weight = -0.5; }},
      {"heuristic_weight", [](sbmpo::Params& p) { p.heuristic_weight = std::numeric_limits<double>::quiet_NaN(); }},
      {"grid_dims", [](sbmpo::Params& p) { p.grid_dims = 0; }},
      {"grid_dims", [](sbmpo::Params& p) { p.grid_dims = sbmpo::kMaxGridDims + 1; }},
      {"grid_index", [](sbmpo::Params& p) { p.grid_index[2] = 6; }},  // the state has 6 components
      {"grid_index", [](sbmpo::Params& p) { p.grid_index[0] = -1; }},
      {"grid_resolution", [](sbmpo::Params& p) { p.grid_resolution[1] = 0.0; }},
      {"grid_resolution", [](sbmpo::Params& p) { p.grid_resolution[1] = std::numeric_limits<double>::infinity(); }},
  };
  (void)nan;
  (void)inf;
  for (const auto& c : cases) {
    auto p = di3_params();
    c.mutate(p);
    EXPECT_STREQ(plan_invalid(p), c.name);
  }
}

TEST(Status, SetParamsRecoversFromInvalid) {
  auto bad = di3_params();
  bad.step_s = -1;
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), bad);
  EXPECT_EQ(planner.plan(di3_start(), di3_goal()).status, sbmpo::Status::InvalidParameters);
  EXPECT_EQ(planner.set_params(di3_params()), sbmpo::Status::Ok);
  EXPECT_EQ(planner.plan(di3_start(), di3_goal()).status, sbmpo::Status::Solved);
}

TEST(Status, InvalidStart) {
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), di3_params());
  DI3::State s = di3_start();
  s[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner.plan(s, di3_goal()).status, sbmpo::Status::InvalidStart);
  DI3 walled;
  walled.pos_max << 1.0, 1.0, 1.0;  // the start at x = 5 m is outside
  Planner3<> p2(walled, di3_heuristic(), {}, di3_sampler(), di3_params());
  EXPECT_EQ(p2.plan(di3_start(), di3_goal()).status, sbmpo::Status::InvalidStart);
}

TEST(Status, StartInsideGoalIsSolvedWithOneState) {
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), di3_params());
  const auto& r = planner.plan(DI3::State::Zero(), di3_goal());
  EXPECT_EQ(r.status, sbmpo::Status::Solved);
  EXPECT_EQ(r.states.size(), 1u);
  EXPECT_TRUE(r.controls.empty());
}

TEST(Status, IterationNodeTimeAndExhaustionLimits) {
  {
    auto p = di3_params();
    p.max_iterations = 10;
    Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
    const auto& r = planner.plan(di3_start(), di3_goal());
    EXPECT_EQ(r.status, sbmpo::Status::IterationLimit);
    EXPECT_EQ(r.iterations, 10);
    // best partial path: ends at the lowest-heuristic vertex, and is a consistent chain
    EXPECT_GE(r.states.size(), 2u);
    EXPECT_LT(r.final_heuristic, di3_heuristic()(di3_start()));
  }
  {
    auto p = di3_params();
    p.max_nodes = 50;
    Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
    const auto& r = planner.plan(di3_start(), di3_goal());
    EXPECT_EQ(r.status, sbmpo::Status::NodeLimit);
    EXPECT_LE(r.nodes, 50);
  }
  {
    auto p = di3_params();
    p.time_budget_s = 1e-6;
    p.max_iterations = 100000000;
    p.max_nodes = 2000000;
    p.heuristic_weight = 0.0;  // Dijkstra: slow enough to hit the budget
    Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
    DI3::State far = di3_start();
    far[0] = 500;
    const auto& r = planner.plan(far, di3_goal());
    EXPECT_EQ(r.status, sbmpo::Status::TimeLimit);
  }
  {
    // a box that confines the vehicle away from the goal: the open list runs dry
    DI3 boxed;
    boxed.pos_min << 4.0, -4.0, 1.0;
    boxed.pos_max << 6.0, -2.0, 3.0;
    auto p = di3_params();
    for (int i = 0; i < 6; ++i) p.grid_resolution[i] = 1.0;
    Planner3<> planner(boxed, di3_heuristic(), {}, di3_sampler(), p);
    const auto& r = planner.plan(di3_start(), di3_goal());
    EXPECT_EQ(r.status, sbmpo::Status::OpenListExhausted);
  }
}

TEST(Status, ToStringNamesEveryStatus) {
  using S = sbmpo::Status;
  for (S s : {S::Solved, S::IterationLimit, S::NodeLimit, S::TimeLimit, S::OpenListExhausted,
              S::InvalidParameters, S::InvalidStart})
    EXPECT_STRNE(sbmpo::to_string(s), "unknown");
}
