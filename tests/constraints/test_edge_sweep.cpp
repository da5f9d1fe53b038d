// The edge check: the deviation bound against the integrated motion, the slerp-attitude case
// that used to be accepted, no tunnelling through thin or fast obstacles, the curve followed
// (arc, not chord; attitude swept), and bounded work on huge edges.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/edge_sweep.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace {

using namespace fixtures;
namespace g = sbmpo::spacecraft::geometry;

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Random vehicles (isotropic and not), rates, torques and steps: the integrated attitude and
// position stay within the EdgeCurve's deviation bounds of the reference curve.
TEST(EdgeCurve, DeviationBoundCoversTheIntegratedMotion) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_att = 0.0, worst_pos = 0.0;
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    sc::SpacecraftParams p;
    if (k % 2) {  // a physical non-isotropic inertia, turned
      const double a = 5 + 20 * std::abs(u(rng)), b = 5 + 20 * std::abs(u(rng));
      const double c = std::abs(a - b) + (a + b - std::abs(a - b)) * std::abs(u(rng));
      const Eigen::Matrix3d Q = brute::rotation(brute::random_quaternion(rng));
      p.inertia_kgm2 = Q * Vector3d(a, b, c).asDiagonal() * Q.transpose();
      p.inertia_kgm2 = (0.5 * (p.inertia_kgm2 + p.inertia_kgm2.transpose())).eval();
      if (p.validate() != nullptr) continue;
    }
    if (k % 3 == 0) p.max_torque_Nm *= 10.0;
    const sc::SpacecraftModel<> model(p);
    const double T = 0.5 + 10.0 * std::abs(u(rng));
    sc::State x = make_state(Vector3d::Zero(), 0.5 * Vector3d(u(rng), u(rng), u(rng)),
                             Quaterniond(brute::rotation(brute::random_quaternion(rng))),
                             (k % 4) * 0.12 * std::abs(u(rng)) * Vector3d(u(rng), u(rng), u(rng)).normalized());
    sc::Control c;
    for (int i = 0; i < 3; ++i) {
      c[i] = p.max_thrust_N[i] * (u(rng) > 0 ? 1 : -1);
      c[3 + i] = p.max_torque_Nm[i] * (k % 5 == 0 ? u(rng) : (u(rng) > 0 ? 1 : -1));
    }
    const sc::State y = model.step(x, c, T, 256);
    sc::EdgeCurve curve;
    ASSERT_TRUE(curve.init(x, y, T, c.tail<3>().norm(), c.head<3>().norm() / p.mass_kg,
                           sc::MotionBounds::of(p)));
    if (curve.attitude_deviation_rad() >= 3.0) continue;  // the bound gave up (W T > 2 rad)
    ++checked;
    double att = 0.0, pos = 0.0;
    sc::State z = x;
    for (int i = 1; i < 64; ++i) {
      z = model.step(z, c, T / 64, 8);
      const g::Pose ref = curve.pose(i / 64.0);
      const Quaterniond qt(z[sc::kQuat], z[sc::kQuat + 1], z[sc::kQuat + 2], z[sc::kQuat + 3]);
      att = std::max(att, qt.angularDistance(Quaterniond(ref.R)));
      pos = std::max(pos, (ref.p - z.segment<3>(sc::kPos)).norm());
    }
    EXPECT_LE(att, curve.attitude_deviation_rad() + 1e-12) << k;
    EXPECT_LE(pos, curve.position_deviation_m() + 1e-9) << k;
    if (curve.attitude_deviation_rad() > 0) worst_att = std::max(worst_att, att / curve.attitude_deviation_rad());
    if (curve.position_deviation_m() > 0) worst_pos = std::max(worst_pos, pos / curve.position_deviation_m());
  }
  std::printf("deviation bound: %d edges, largest ratio real/bound: attitude %.3f, position %.3f\n",
              checked, worst_att, worst_pos);
  EXPECT_GT(checked, 2000);
  EXPECT_GT(worst_att, 0.9);  // the bound is tight (from rest, a fixed axis: exactly T^2 alpha / 8)
}

// The case: full torque from rest for 5 s, the box turning about (1,1,1). The real
// attitude lags the slerp by alpha T^2/8 = 0.018 rad at mid-step; a 2 mm sphere placed where the
// real box's corner passes is penetrated by 1.4 mm. The reference curve alone misses it by more
// than the 1 cm tolerance; the deviation bound makes the check reject the edge.
TEST(EdgeSweep, SlerpAttitudeErrorIsBoundedByTheRealMotion) {
  const sc::SpacecraftParams p;  // Table 2
  const sc::SpacecraftModel<> model(p);
  const double T = 5.0;
  sc::Control u = sc::Control::Zero();
  u.tail<3>() = p.max_torque_Nm;
  const sc::State x0 = make_state(Vector3d::Zero());
  const sc::State x1 = model.step(x0, u, T);
  // The real pose at mid-step, and the corner that leads the rotation.
  const sc::State xm = model.step(x0, u, 0.5 * T);
  const Eigen::Matrix3d Rm =
      Quaterniond(xm[sc::kQuat], xm[sc::kQuat + 1], xm[sc::kQuat + 2], xm[sc::kQuat + 3]).toRotationMatrix();
  const Vector3d corner_B(0.5, -0.5, 0.5);
  const Vector3d corner = Rm * corner_B;
  const Vector3d out = corner.normalized();
  const double r = 0.002;
  const Vector3d centre = corner + (r - 0.0014) * out;  // penetration 1.4 mm at mid-step
  const sc::Obstacle s = sphere(centre, r);
  // (a) the real motion does penetrate it (fine replay, brute-force distance)
  double real_min = 1e9;
  sc::State z = x0;
  for (int i = 0; i < 400; ++i) {
    z = model.step(z, u, T / 400, 4);
    const Eigen::Matrix3d R =
        Quaterniond(z[sc::kQuat], z[sc::kQuat + 1], z[sc::kQuat + 2], z[sc::kQuat + 3]).toRotationMatrix();
    real_min = std::min(real_min, brute::box_obstacle(Vector3d::Constant(0.5), {z.segment<3>(0), R}, s.shape, 60));
  }
  EXPECT_LT(real_min, -0.0) << "the real box must reach the sphere";
  // (b) the reference curve alone (no deviation allowance) accepts the edge: the old check
  sc::EdgeCurve bare;
  ASSERT_TRUE(bare.init(x0, x1, T, 0.0, 0.0, sc::MotionBounds::of(p)));
  EXPECT_EQ(bare.attitude_deviation_rad(), 0.0);
  ob::SphereGeometry geo;
  ASSERT_EQ(ob::SphereGeometry::build(std::get<ob::Sphere>(s.shape), geo), nullptr);
  g::WorkMeter w;
  const auto clear = [&](const g::Pose& pose, double cap) { return geo.clearance(Vector3d::Constant(0.5), pose, cap, w); };
  EXPECT_EQ(sc::sweep_edge(bare, 0.0, std::sqrt(0.75), 0.01, clear, w), sc::SweepResult::Free);
  // (c) with the bound from the real torque the edge is rejected, through every entry point
  sc::EdgeCurve real;
  ASSERT_TRUE(real.init(x0, x1, T, u.tail<3>().norm(), 0.0, sc::MotionBounds::of(p)));
  EXPECT_NEAR(real.attitude_deviation_rad(), 0.018, 0.001);
  EXPECT_EQ(sc::sweep_edge(real, 0.0, std::sqrt(0.75), 0.01, clear, w), sc::SweepResult::Blocked);
  const sc::ObstacleField f = make_field({s});
  EXPECT_TRUE(f.state_valid(x0));
  EXPECT_TRUE(f.state_valid(x1));
  EXPECT_FALSE(f.edge_valid(x0, u, x1, T));
  EXPECT_FALSE(f.edge_valid(x0, x1, T));
  const sc::SpacecraftModel<sc::ObstacleField> checked(p, f);
  sc::State next;
  EXPECT_FALSE(checked.propagate(x0, u, T, next));
  // Without torque the slerp is exact (isotropic body): the same sphere, not reached, passes.
  const sc::State still = model.step(make_state(Vector3d::Zero(), Vector3d::Zero(), Quaterniond::Identity(),
                                                Vector3d(0.0, 0.0, 0.01)),
                                     sc::Control::Zero(), T);
  EXPECT_TRUE(checked.propagate(make_state(Vector3d::Zero(), Vector3d::Zero(), Quaterniond::Identity(),
                                           Vector3d(0.0, 0.0, 0.01)),
                                sc::Control::Zero(), T, next));
  EXPECT_TRUE(next.isApprox(still));
}

// Both ends are free and an obstacle far thinner than the step lies between them, for a slow
// and a very fast edge.
TEST(EdgeSweep, ThinObstaclesBetweenTheEndsAreNotTunnelled) {
  for (double speed : {2.0, 200.0}) {
    const double len = 5.0 * speed;
    const sc::State a = make_state(Vector3d(-len / 2, 0, 0), Vector3d(speed, 0, 0));
    const sc::State b = make_state(Vector3d(len / 2, 0, 0), Vector3d(speed, 0, 0));
    const sc::State b_miss = make_state(Vector3d(len / 2, 6, 0), Vector3d(speed, 0, 0));
    const std::vector<sc::Obstacle> thin = {sphere(Vector3d::Zero(), 0.01), box(Vector3d::Zero(), Vector3d(0.005, 1.2, 1.2)),
                                            cylinder(Vector3d::Zero(), 0.003, 2.0),
                                            mesh(wall_triangle(2.0), Vector3d::Zero())};
    for (std::size_t kind = 0; kind < thin.size(); ++kind) {
      const sc::ObstacleField f = make_field({thin[kind]});
      ASSERT_TRUE(f.state_valid(a) && f.state_valid(b)) << kind;
      EXPECT_FALSE(f.edge_valid(a, b, 5.0)) << kind << " at " << speed;
      EXPECT_FALSE(f.edge_valid(b, a, 5.0)) << kind << " at " << speed;
      EXPECT_FALSE(f.edge_valid(a, b, 0.0)) << kind << " straight segment";
      const bool miss = f.edge_valid(a, b_miss, 5.0);
      if (speed < 10.0) {
        EXPECT_TRUE(miss) << kind;  // at 200 m/s the 6 m offset edge is a work-limit question
      }
    }
  }
}

// The checked path is the Hermite arc through the velocities, not the chord; and the attitude
// is swept: a turn of 90 deg about z passes 45 deg, where the box is widest.
TEST(EdgeSweep, FollowsTheArcAndTheTurn) {
  const sc::State a = make_state(Vector3d(0, 0, 0), Vector3d(2, 2, 0));
  const sc::State b = make_state(Vector3d(10, 0, 0), Vector3d(2, -2, 0));  // y(s) = 10 s (1 - s)
  EXPECT_FALSE(make_field({sphere(Vector3d(5, 2.5, 0), 0.3)}).edge_valid(a, b, 5.0));
  EXPECT_TRUE(make_field({sphere(Vector3d(5, 0, 0), 0.3)}).edge_valid(a, b, 5.0));
  for (const sc::Obstacle& o : {box(Vector3d(0.7, 0, 0), Vector3d(0.2, 3, 3)), cylinder(Vector3d(1.1, 0, 0), 0.5, 4.0),
                                mesh(cube_mesh(), Vector3d(1.2, 0, 0), Quaterniond::Identity(), 1.2)}) {
    const sc::ObstacleField side = make_field({o});
    const sc::State s0 = make_state(Vector3d::Zero());
    const sc::State s1 = make_state(Vector3d::Zero(), Vector3d::Zero(), about(Vector3d::UnitZ(), 90));
    ASSERT_TRUE(side.state_valid(s0) && side.state_valid(s1));
    EXPECT_FALSE(side.edge_valid(s0, s1, 2.0));
  }
}

TEST(EdgeSweep, MarginAndEnds) {
  // Passing a sphere at 1.0 m clearance (centre offset 2.5, radius 1, half size 0.5).
  const sc::State a = make_state(Vector3d(0, 0, 0), Vector3d(2, 0, 0));
  const sc::State b = make_state(Vector3d(10, 0, 0), Vector3d(2, 0, 0));
  const std::vector<sc::Obstacle> s = {sphere(Vector3d(5, 2.5, 0), 1.0)};
  EXPECT_TRUE(make_field(s, 0.95).edge_valid(a, b, 5.0));
  EXPECT_FALSE(make_field(s, 1.05).edge_valid(a, b, 5.0));
  // End state in collision, start state in collision.
  const sc::ObstacleField f = make_field({box(Vector3d(10, 0, 0), Vector3d(1, 1, 1))});
  EXPECT_FALSE(f.edge_valid(a, b, 5.0));
  EXPECT_FALSE(f.edge_valid(b, a, 5.0));
  // Unusable states.
  sc::State bad = make_state(Vector3d::Zero());
  bad.segment<4>(sc::kQuat).setZero();
  EXPECT_FALSE(f.state_valid(bad));
  EXPECT_FALSE(f.edge_valid(a, bad, 1.0));
  bad = a;
  bad[sc::kPos] = NAN;
  EXPECT_FALSE(f.edge_valid(a, bad, 1.0));
  EXPECT_FALSE(sc::ObstacleField{}.edge_valid(a, bad, 1.0));
  EXPECT_TRUE(sc::ObstacleField{}.edge_valid(a, b, 5.0));
}

// Bounded work: edges of a 1000 s step beside boxes, and a 200 m and a 2000 m edge sliding along
// a cylinder just outside the margin, all return within the work cap; the ones that would need
// more are rejected and counted.
TEST(EdgeSweep, HugeEdgesAreBoundedInWork) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sc::Obstacle> boxes;
  for (int i = 0; i < 30; ++i)
    boxes.push_back(box(Vector3d(40 * u(rng), 40 * u(rng), 40 * u(rng)), Vector3d(2 + u(rng), 3, 1), about(Vector3d(u(rng), 1, 0), 30 * u(rng))));
  const sc::ObstacleField f = make_field(boxes, 0.5);
  const sc::SpacecraftModel<sc::ObstacleField> model(sc::SpacecraftParams{}, f);
  double worst = 0.0;
  int valid = 0, n = 0;
  for (int k = 0; k < 300; ++k) {
    const sc::State x = make_state(Vector3d(40 * u(rng), 40 * u(rng), 40 * u(rng)), 0.05 * Vector3d(u(rng), u(rng), u(rng)));
    if (!f.state_valid(x)) continue;
    sc::Control c;
    c << u(rng), u(rng), u(rng), 0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng);
    sc::State next;
    const double t0 = thread_cpu_s();
    valid += model.propagate(x, c, 1000.0, next) ? 1 : 0;
    worst = std::max(worst, thread_cpu_s() - t0);
    ++n;
  }
  std::printf("1000 s steps beside 30 boxes: %d edges, %d valid, slowest propagate %.3f ms\n", n, valid, 1e3 * worst);
  EXPECT_GT(n, 100);
  EXPECT_LT(worst, 0.05);  // the integration (4096 sub-steps at most) dominates

  f.reset_stats();
  const sc::ObstacleField cyl = make_field({cylinder(Vector3d::Zero(), 1.0, 4000.0, about(Vector3d::UnitY(), 90))}, 0.5);
  for (double len : {200.0, 2000.0}) {
    // Along the axis (now x) at 1.0 + 0.5 (half size) + 0.5 (margin) + 3 cm: just outside.
    const double y = 1.0 + 0.5 + 0.5 + 0.03;
    const sc::State a = make_state(Vector3d(-len / 2, y, 0), Vector3d(len / 5, 0, 0));
    const sc::State b = make_state(Vector3d(len / 2, y, 0), Vector3d(len / 5, 0, 0));
    ASSERT_TRUE(cyl.state_valid(a) && cyl.state_valid(b));
    const double t0 = thread_cpu_s();
    const bool ok = cyl.edge_valid(a, b, 5.0);
    const double dt = thread_cpu_s() - t0;
    std::printf("%.0f m edge along a cylinder: %s in %.3f ms (%llu work-limit rejections so far)\n", len,
                ok ? "accepted" : "rejected", 1e3 * dt,
                static_cast<unsigned long long>(cyl.stats().work_limit_rejections));
    EXPECT_LT(dt, 0.02);
  }
  EXPECT_GE(cyl.stats().work_limit_rejections, 1u);  // the 2000 m one needs ~10^5 poses
}

// The plan: step_s 1000 beside boxes never returned. Now every edge check is capped, so
// the plan returns, and in time bounded by its iteration limit.
TEST(EdgeSweep, PlanWithThousandSecondStepsBesideBoxesReturns) {
  sc::Problem p;
  p.start = sc::paper_start_state();
  p.goal = sc::paper_goal(sc::standard_tolerance());
  for (const auto& b : sc::paper_clutter(1))
    p.obstacles.push_back(box(b.center_m, Vector3d::Constant(1.5 * b.radius_m), about(Vector3d(1, 1, 0), 30)));
  p.planner.step_s = 1000.0;
  p.planner.max_iterations = 40;
  p.planner.time_budget_s = 0.0;  // no wall-clock budget: the work caps alone bound the time
  p.planner.analytic_connection = false;
  sc::ObstacleField f;
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  sc::RendezvousPlanner<sc::ObstacleField> planner;
  ASSERT_FALSE(planner.configure(p, f));
  const double t0 = thread_cpu_s();
  const auto& r = planner.plan();
  const double dt = thread_cpu_s() - t0;
  std::printf("plan with 1000 s steps beside 7 boxes: %s after %lld iterations, %lld edges rejected, %.2f s CPU\n",
              sbmpo::to_string(r.status), static_cast<long long>(r.iterations), static_cast<long long>(r.rejected), dt);
  EXPECT_LT(dt, 10.0);
}

}  // namespace
