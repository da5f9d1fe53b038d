// Eq. (10) as sbmpo defines it (imminent_collision.hpp): a complete pruning rule, rejecting only
// states doomed by some obstacle. Tested both ways: states it must keep (among them the issue's
// swerve case, with the swerve flown) and states it must reject (among them a state the paper's
// nearest-obstacle form keeps), plus the threshold for a wall and randomized rollouts from every
// rejected state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/imminent_collision.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"

namespace {

using namespace fixtures;

const double kAmax = std::sqrt(3.0) / 100.0;  // Table 2: |(1, 1, 1) N| / 100 kg

sc::ObstacleField eq10_field(const std::vector<sc::Obstacle>& obs, double margin = 0.0) {
  return make_field(obs, margin, Vector3d::Ones(), true);
}

// The edge that arrives at x with its velocity after 0.1 s of uniform motion.
bool arrive_valid(const sc::ObstacleField& f, const sc::State& x) {
  sc::State from = x;
  from.segment<3>(sc::kPos) -= 0.1 * x.segment<3>(sc::kVel);
  return f.edge_valid(from, x, 0.1);
}

// Minimum box-obstacle clearance along a flown control sequence (brute force, fine replay).
double flown_clearance(const sc::State& x0, const std::vector<std::pair<sc::Control, double>>& plan,
                       const sc::Obstacle& o, sc::State* end = nullptr) {
  const sc::SpacecraftModel<> model;
  sc::State x = x0;
  double best = 1e300;
  for (const auto& [u, T] : plan) {
    const int n = std::max(1, static_cast<int>(T / 0.5));
    for (int i = 0; i < n; ++i) {
      x = model.step(x, u, T / n, 2);
      const Eigen::Matrix3d R =
          Quaterniond(x[sc::kQuat], x[sc::kQuat + 1], x[sc::kQuat + 2], x[sc::kQuat + 3]).toRotationMatrix();
      best = std::min(best, brute::box_obstacle(Vector3d::Constant(0.5), {x.segment<3>(0), R}, o.shape, 12));
    }
  }
  if (end) *end = x;
  return best;
}

TEST(ImminentCollision, PaperFormHelpers) {
  using sc::max_approach_speed_mps;
  EXPECT_DOUBLE_EQ(max_approach_speed_mps(8.5, 0.01), std::sqrt(0.17));
  EXPECT_EQ(max_approach_speed_mps(0.0, 0.01), 0.0);
  EXPECT_EQ(max_approach_speed_mps(5.0, 0.0), std::numeric_limits<double>::infinity());
  const Vector3d n = Vector3d::UnitX();
  EXPECT_FALSE(sc::violates_imminent_collision(Vector3d(1.0, 0, 0), n, 2.0, 0.25));
  EXPECT_TRUE(sc::violates_imminent_collision(Vector3d(1.001, 0, 0), n, 2.0, 0.25));
  EXPECT_FALSE(sc::violates_imminent_collision(Vector3d(0.999, 50, -50), n, 2.0, 0.25));
  EXPECT_DOUBLE_EQ(sc::conservative_decel_mps2(Vector3d(1, 1, 1), 100.0), 0.01);
  EXPECT_DOUBLE_EQ(sc::max_acceleration_mps2(Vector3d(1, 1, 1), 100.0), kAmax);
  EXPECT_EQ(sc::max_acceleration_mps2(Vector3d(1, 1, 1), 0.0), 0.0);
}

// The state: 0.6 m/s toward a 0.3 m sphere 9.2 m away (surface to surface). The paper's
// form prunes it (sqrt(2 * 0.01 * 9.2) = 0.43 m/s); a swerve-and-stop clears the sphere.
TEST(ImminentCollision, KeepsTheSwerveCase) {
  const sc::Obstacle ball = sphere(Vector3d(10.0, 0, 0), 0.3);
  const sc::State x = make_state(Vector3d::Zero(), Vector3d(0.6, 0, 0));
  EXPECT_TRUE(sc::violates_imminent_collision(x.segment<3>(sc::kVel), Vector3d::UnitX(), 9.2, 0.01));
  const sc::ObstacleField f = eq10_field({ball});
  EXPECT_FALSE(f.doomed(x));
  EXPECT_TRUE(arrive_valid(f, x));
  // Fly it: brake along x and push along y, then cancel the y velocity, then stop.
  sc::Control swerve = sc::Control::Zero(), back = sc::Control::Zero(), brake = sc::Control::Zero();
  swerve << -1.0, 1.0, 0, 0, 0, 0;
  back << -1.0, -1.0, 0, 0, 0, 0;
  brake << -1.0, 0, 0, 0, 0, 0;
  sc::State end;
  const double c = flown_clearance(x, {{swerve, 30.0}, {back, 30.0}}, ball, &end);
  std::printf("swerve-and-stop from 0.6 m/s, 9.2 m: clearance %.2f m, end speed %.3f m/s\n", c,
              end.segment<3>(sc::kVel).norm());
  EXPECT_GT(c, 0.5);
  EXPECT_LT(end.segment<3>(sc::kVel).norm(), 1e-9);
}

TEST(ImminentCollision, KeepsStatesWithAFuture) {
  const sc::Obstacle wall = box(Vector3d(15, 0, 0), Vector3d(20, 200, 200));  // face at x = 5
  const sc::ObstacleField f = eq10_field({wall});
  const double v_star = std::sqrt(2.0 * kAmax * (5.0 - 0.5));                 // the threshold below
  EXPECT_FALSE(f.doomed(make_state(Vector3d::Zero(), Vector3d(-3.0, 0, 0))));            // away
  EXPECT_FALSE(f.doomed(make_state(Vector3d::Zero(), Vector3d(0.9 * v_star, 0, 0))));     // can brake
  EXPECT_FALSE(f.doomed(make_state(Vector3d::Zero(), Vector3d(0, 5.0, 0))));             // along it
  EXPECT_FALSE(f.doomed(make_state(Vector3d::Zero(), Vector3d::Zero())));               // at rest
  EXPECT_FALSE(f.doomed(make_state(Vector3d(4.45, 0, 0), Vector3d::Zero())));            // at rest, close
  // A small sphere passed sideways fast: straight motion misses it; the paper's form would
  // judge only the component toward it (it is the nearest obstacle) and rejects.
  const sc::ObstacleField s = eq10_field({sphere(Vector3d(6, 2.0, 0), 0.5)});
  const sc::State pass = make_state(Vector3d::Zero(), Vector3d(2.0, 0.25, 0));
  EXPECT_FALSE(s.doomed(pass));
}

// A wall straight ahead: doomed exactly when v > sqrt(2 a (d - delta)), a = |u_max| / m,
// d the centre's distance to the face, delta = margin + the box's inscribed radius.
TEST(ImminentCollision, WallThresholdIsEq10WithTheLargestAcceleration) {
  for (double margin : {0.0, 0.5}) {
    const sc::ObstacleField f = eq10_field({box(Vector3d(15, 0, 0), Vector3d(20, 200, 200))}, margin);
    const double v_star = std::sqrt(2.0 * kAmax * (5.0 - 0.5 - margin));
    EXPECT_FALSE(f.doomed(make_state(Vector3d::Zero(), Vector3d(0.99 * v_star, 0, 0)))) << margin;
    EXPECT_TRUE(f.doomed(make_state(Vector3d::Zero(), Vector3d(1.01 * v_star, 0, 0)))) << margin;
  }
}

TEST(ImminentCollision, RejectsDoomedStatesOfEveryKind) {
  // Large solid obstacles of each kind with the near surface 5 m ahead.
  const std::vector<sc::Obstacle> big = {sphere(Vector3d(55, 0, 0), 50.0), box(Vector3d(15, 0, 0), Vector3d(20, 100, 100)),
                                         cylinder(Vector3d(55, 0, 0), 50.0, 100.0)};
  const double v_star = std::sqrt(2.0 * kAmax * (5.0 - 0.5));
  for (const auto& o : big) {
    const sc::ObstacleField f = eq10_field({o});
    const sc::State slow = make_state(Vector3d::Zero(), Vector3d(0.95 * v_star, 0, 0));
    const sc::State fast = make_state(Vector3d::Zero(), Vector3d(1.05 * v_star, 0, 0));
    EXPECT_FALSE(f.doomed(slow)) << o.kind_name();
    EXPECT_TRUE(f.doomed(fast)) << o.kind_name();
    EXPECT_TRUE(arrive_valid(f, slow)) << o.kind_name();
    EXPECT_FALSE(arrive_valid(f, fast)) << o.kind_name();
    EXPECT_TRUE(f.edge_collision_free(make_state(-0.1 * fast.segment<3>(sc::kVel), fast.segment<3>(sc::kVel)), fast, 0.1))
        << o.kind_name() << ": analytic connections are not pruned";
    EXPECT_TRUE(f.state_valid(fast)) << o.kind_name() << ": nor is the start";
    // Off: the same edge passes.
    EXPECT_TRUE(arrive_valid(make_field({o}), fast)) << o.kind_name();
  }
  // A mesh is a surface (mesh.hpp): the test sees doom only while every reachable position lies
  // within delta of the surface, i.e. when contact comes before the reachable ball outgrows
  // delta. At 5 m/s toward a face 5 m ahead it does (ball 9 mm at contact); just above the
  // braking threshold it does not, and the state is kept: complete, not conservative.
  const sc::ObstacleField m = eq10_field({mesh(cube_mesh(), Vector3d(55, 0, 0), Quaterniond::Identity(), 100.0)});
  EXPECT_TRUE(m.doomed(make_state(Vector3d::Zero(), Vector3d(5.0, 0, 0))));
  EXPECT_FALSE(m.doomed(make_state(Vector3d::Zero(), Vector3d(1.05 * v_star, 0, 0))));
}

// Doomed by an obstacle that is not the nearest: a small sphere beside the path is nearest, a
// wall ahead dooms the state. The paper's nearest-obstacle form keeps it.
TEST(ImminentCollision, RejectsStatesDoomedByAnObstacleThatIsNotTheNearest) {
  const sc::Obstacle near_ball = sphere(Vector3d(-0.5, 1.6, 0), 0.5);        // 0.6 m beside the box
  const sc::Obstacle wall = box(Vector3d(16, 0, 0), Vector3d(20, 200, 200));  // face 6 m ahead
  const sc::State x = make_state(Vector3d::Zero(), Vector3d(0.6, 0, 0));
  // The paper's form with its nearest obstacle: closest box point (-0.5, 0.5, 0), direction +y,
  // distance 0.6 m; the velocity has no component toward it, so the state is kept.
  EXPECT_FALSE(sc::violates_imminent_collision(x.segment<3>(sc::kVel), Vector3d::UnitY(), 0.6, 0.01));
  const sc::ObstacleField f = eq10_field({near_ball, wall});
  EXPECT_TRUE(f.state_valid(x));
  EXPECT_TRUE(f.doomed(x));
  EXPECT_FALSE(arrive_valid(f, x));
  EXPECT_FALSE(eq10_field({near_ball}).doomed(x));
}

// Every state the rule rejects has no way out: random bang-bang control sequences (each axis at
// +-max, switched every 5-20 s) from it all hit the obstacle. States just below the threshold are
// mostly saved by full braking.
TEST(ImminentCollision, RejectedStatesHaveNoEscapeInRandomRollouts) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), t(5.0, 20.0);
  int rejected = 0;
  for (int k = 0; k < 40; ++k) {
    const sc::Obstacle o = k % 2 ? sphere(Vector3d(20 + 5 * u(rng), 3 * u(rng), 3 * u(rng)), 12.0 + 4 * u(rng))
                                 : box(Vector3d(20, 2 * u(rng), 0), Vector3d(8, 40, 40), about(Vector3d::UnitZ(), 20 * u(rng)));
    const sc::ObstacleField f = eq10_field({o});
    const sc::State x = make_state(Vector3d::Zero(), Vector3d(0.55 + 0.25 * u(rng), 0.1 * u(rng), 0.1 * u(rng)));
    if (!f.state_valid(x) || !f.doomed(x)) continue;
    ++rejected;
    for (int r = 0; r < 60; ++r) {
      std::vector<std::pair<sc::Control, double>> plan;
      double total = 0.0;
      while (total < 120.0) {
        sc::Control c = sc::Control::Zero();
        for (int i = 0; i < 3; ++i) c[i] = u(rng) > 0 ? 1.0 : -1.0;
        if (r == 0) c.head<3>() = -x.segment<3>(sc::kVel).normalized() * std::sqrt(3.0);  // straight braking (beyond the box: a bound)
        const double T = t(rng);
        plan.push_back({c, T});
        total += T;
      }
      EXPECT_LT(flown_clearance(x, plan, o), 1e-9) << "state " << k << " rollout " << r << " escaped";
    }
  }
  std::printf("doomed states checked by rollouts: %d\n", rejected);
  EXPECT_GT(rejected, 5);
}

TEST(ImminentCollision, CountedInTheStats) {
  const sc::ObstacleField f = eq10_field({box(Vector3d(15, 0, 0), Vector3d(20, 200, 200))});
  f.reset_stats();
  EXPECT_FALSE(arrive_valid(f, make_state(Vector3d::Zero(), Vector3d(2.0, 0, 0))));
  EXPECT_TRUE(arrive_valid(f, make_state(Vector3d::Zero(), Vector3d(0.1, 0, 0))));
  EXPECT_EQ(f.stats().imminent_rejections, 1u);
  EXPECT_EQ(f.stats().work_limit_rejections, 0u);
}

}  // namespace
