// End-to-end rendezvous plans through the facade with FCL obstacles, checked independently:
// the controls are replayed with a 16x finer RK4, every replayed sub-step's box is checked
// against every sphere with a box-sphere distance written here (not the library's), and the
// final replayed state must lie inside the goal tolerances.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "sbmpo/spacecraft/constraints/fcl_environment.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

// Distance from an axis-aligned (body-frame) box of half extents h, centred at p with rotation R
// (body to target), to a sphere (c, r): the closest box point to c, minus r.
double box_sphere_distance(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& h,
                           const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d local = R.transpose() * (c - p);
  const Eigen::Vector3d q = local.cwiseMax(-h).cwiseMin(h);
  return (local - q).norm() - r;
}

struct Checked {
  bool solved = false;
  double min_clearance_m = INFINITY;
  bool final_in_goal = false;
  double path_m = 0.0, duration_s = 0.0;
};

Checked plan_and_check(const std::vector<sc::SphereObstacle>& spheres, const sc::GoalRegion& goal,
                       sc::Objective objective) {
  sc::FclEnvironment env;
  sc::FclEnvironmentOptions o;
  o.clearance_margin_m = 0.5;
  o.imminent_collision_decel_mps2 = 0.01;
  EXPECT_TRUE(env.set_options(o).empty());
  for (const auto& s : spheres) EXPECT_TRUE(env.add_sphere(s.center_m, s.radius_m).empty());
  sc::RendezvousSettings st;
  st.objective = objective;
  st.time_budget_s = 20.0;
  sc::RendezvousPlanner<sc::FclEnvironment> planner;
  EXPECT_EQ(planner.configure(sc::SpacecraftParams{}, goal, env, st), sbmpo::Status::Ok);
  const auto& r = planner.plan(sc::paper_start_state());
  Checked out;
  out.solved = r.solved();
  if (!out.solved) return out;
  const sc::SpacecraftModel<> model;
  const Eigen::Vector3d half(0.5, 0.5, 0.5);
  sc::State x = r.states.front();
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    const double dt = r.times_s[i + 1] - r.times_s[i];
    for (int k = 0; k < 16; ++k) {
      x = model.step(x, r.controls[i], dt / 16.0, 4);
      const Eigen::Quaterniond q(x[sc::kQuat], x[sc::kQuat + 1], x[sc::kQuat + 2], x[sc::kQuat + 3]);
      const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
      for (const auto& s : spheres)
        out.min_clearance_m = std::min(
            out.min_clearance_m, box_sphere_distance(x.segment<3>(sc::kPos), R, half, s.center_m, s.radius_m));
    }
  }
  out.final_in_goal = goal.contains(x);
  const sc::TrajectoryMetrics m = planner.metrics(r);
  out.path_m = m.path_length_m;
  out.duration_s = m.duration_s;
  return out;
}

sc::GoalRegion default_goal() { return sc::paper_goal(sc::standard_tolerance()); }

}  // namespace

TEST(RendezvousPlans, ClutteredLayoutsAreCollisionFreeAndArrive) {
  for (std::uint64_t layout = 1; layout <= 5; ++layout) {
    const Checked c = plan_and_check(sc::paper_clutter(layout), default_goal(), sc::Objective::MinTime);
    ASSERT_TRUE(c.solved) << "layout " << layout;
    EXPECT_TRUE(c.final_in_goal) << "layout " << layout;
    // the margin is 0.5 m; between checked poses the library allows edge_tolerance_m (1 cm)
    // and the replay here is finer than the planner's own integration
    EXPECT_GT(c.min_clearance_m, 0.5 - 0.02) << "layout " << layout;
    // the spheres sit across the straight line: a path that never came near them would make
    // this check vacuous
    EXPECT_LT(c.min_clearance_m, 10.0) << "layout " << layout;
  }
}

TEST(RendezvousPlans, UnclutteredMinimumDistanceAtDockingGrade) {
  const sc::GoalRegion g = sc::paper_goal(sc::docking_tolerance());
  const Checked c = plan_and_check({}, g, sc::Objective::MinDistance);
  ASSERT_TRUE(c.solved);
  EXPECT_TRUE(c.final_in_goal);
  const double straight = sc::paper_start_state().segment<3>(sc::kPos).norm();
  EXPECT_GE(c.path_m, straight - 0.1 - 1e-9);
  EXPECT_LE(c.path_m, 174.02);  // the paper's figure
}

TEST(RendezvousPlans, UnclutteredMinimumTimeNearTheBangBangBound) {
  const Checked c = plan_and_check({}, default_goal(), sc::Objective::MinTime);
  ASSERT_TRUE(c.solved);
  EXPECT_TRUE(c.final_in_goal);
  const double bound_s = 2.0 * std::sqrt(111.2 / 0.01);  // slowest axis, aligned, rest to rest
  EXPECT_LE(c.duration_s, 1.05 * bound_s);
  // and it cannot beat the attitude-free admissible bound of the heuristic
  EXPECT_GE(c.duration_s, sc::MinTimeHeuristic(sc::SpacecraftParams{}, default_goal())(sc::paper_start_state()) - 1e-6);
}
