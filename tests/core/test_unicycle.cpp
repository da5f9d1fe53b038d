// The Table 1 scenario of eq. (1): the plan reaches the goal, is collision-free by an independent
// dense check, is no shorter than the straight line and replays exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"

using namespace sbmpo::models;

TEST(Unicycle, Table1ScenarioPlansCollisionFree) {
  const Table1Scenario sc;
  const sbmpo::Params p = sc.params();
  using S = sbmpo::UniformBoxSampler<Unicycle::Control>;
  sbmpo::Planner<Unicycle::State, Unicycle::Control, Unicycle, PlanarDistanceHeuristic, PlanarDiscGoal,
                 PlanarPathLength, S>
      planner(sc.model, {sc.goal.goal_x_m, sc.goal.goal_y_m, sc.goal.goal_radius_m}, {},
              S(Unicycle::Control(0, -sc.w_max_radps), Unicycle::Control(sc.v_max_mps, sc.w_max_radps)), p);
  const auto& r = planner.plan(sc.start, sc.goal);
  ASSERT_TRUE(r.solved());
  EXPECT_TRUE(sc.goal.contains(r.states.back()));
  const double straight = std::hypot(sc.goal.goal_x_m - sc.start[0], sc.goal.goal_y_m - sc.start[1]);
  EXPECT_GE(r.cost, straight - sc.goal.goal_radius_m - 1e-9);
  EXPECT_LT(r.cost, 1.25 * straight);
  // independent dense check of every edge against every circle, and replay of eq. (1)
  Unicycle::State x = sc.start;
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    const auto& u = r.controls[i];
    ASSERT_GE(u[0], 0.0);
    ASSERT_LE(u[0], sc.v_max_mps);
    ASSERT_LE(std::fabs(u[1]), sc.w_max_radps);
    const double th = x[2] + u[1] * sc.step_s;
    const Unicycle::State n(x[0] + u[0] * std::cos(th) * sc.step_s, x[1] + u[0] * std::sin(th) * sc.step_s, th);
    for (int k = 0; k <= 100; ++k) {
      const double s = k / 100.0;
      const double px = x[0] + s * (n[0] - x[0]), py = x[1] + s * (n[1] - x[1]);
      for (int c = 0; c < sc.model.obstacle_count; ++c) {
        const auto& o = sc.model.obstacles[static_cast<std::size_t>(c)];
        ASSERT_GT(std::hypot(px - o.x_m, py - o.y_m), o.radius_m + sc.model.robot_radius_m);
      }
    }
    x = n;
    ASSERT_NEAR((x - r.states[i + 1]).norm(), 0.0, 1e-12);
  }
}

TEST(Unicycle, SegmentThroughObstacleIsRejected) {
  Unicycle m;
  m.add_obstacle({0.0, 0.0, 0.1});
  // both end points are free but the segment crosses the circle
  EXPECT_TRUE(m.point_free(-1.0, 0.0));
  EXPECT_TRUE(m.point_free(1.0, 0.0));
  EXPECT_FALSE(m.segment_free(-1.0, 0.0, 1.0, 0.0));
  Unicycle::State next;
  EXPECT_FALSE(m.propagate(Unicycle::State(-1.0, 0.0, 0.0), Unicycle::Control(1.0, 0.0), 2.0, next));
  EXPECT_TRUE(m.propagate(Unicycle::State(-1.0, 0.5, 0.0), Unicycle::Control(1.0, 0.0), 2.0, next));
}
