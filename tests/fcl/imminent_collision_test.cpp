// Eq. (10) imminent-collision rule: the Eigen-only helpers and its use in FclEnvironment.
#include "sbmpo/spacecraft/constraints/imminent_collision.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "sbmpo/spacecraft/constraints/fcl_environment.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using sbmpo::spacecraft::FclEnvironment;
using sbmpo::spacecraft::FclEnvironmentOptions;
using sbmpo::spacecraft::State;

std::string data_dir() {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

State make_state(const Vector3d& r, const Vector3d& v,
                 const Quaterniond& q = Quaterniond::Identity()) {
  State x = State::Zero();
  x.segment<3>(sbmpo::spacecraft::kPos) = r;
  x.segment<3>(sbmpo::spacecraft::kVel) = v;
  x.segment<4>(sbmpo::spacecraft::kQuat) << q.w(), q.x(), q.y(), q.z();
  return x;
}

// The edge that arrives at the origin with velocity v after 0.1 s of uniform motion.
bool arrive_valid(const FclEnvironment& env, const Vector3d& v,
                  const Quaterniond& q = Quaterniond::Identity()) {
  return env.edge_valid(make_state(-0.1 * v, v, q), make_state(Vector3d::Zero(), v, q), 0.1);
}

TEST(ImminentCollision, MaxApproachSpeedIsSqrt2ad) {
  using sbmpo::spacecraft::max_approach_speed_mps;
  EXPECT_DOUBLE_EQ(max_approach_speed_mps(8.5, 0.01), std::sqrt(0.17));
  EXPECT_DOUBLE_EQ(max_approach_speed_mps(2.0, 0.25), 1.0);
  EXPECT_EQ(max_approach_speed_mps(0.0, 0.01), 0.0);
  EXPECT_EQ(max_approach_speed_mps(-1.0, 0.01), 0.0);
  EXPECT_EQ(max_approach_speed_mps(5.0, 0.0), std::numeric_limits<double>::infinity());
}

TEST(ImminentCollision, ViolationAroundTheThreshold) {
  using sbmpo::spacecraft::violates_imminent_collision;
  const Vector3d n = Vector3d::UnitX();
  // a = 0.25, d = 2: v_max = 1 exactly.
  EXPECT_FALSE(violates_imminent_collision(Vector3d(1.0, 0, 0), n, 2.0, 0.25));
  EXPECT_FALSE(violates_imminent_collision(Vector3d(0.999, 0, 0), n, 2.0, 0.25));
  EXPECT_TRUE(violates_imminent_collision(Vector3d(1.001, 0, 0), n, 2.0, 0.25));
  // Only the component toward the obstacle counts.
  EXPECT_FALSE(violates_imminent_collision(Vector3d(0.999, 50, -50), n, 2.0, 0.25));
  EXPECT_FALSE(violates_imminent_collision(Vector3d(-100, 0, 0), n, 2.0, 0.25));
  // Off, no obstacle direction, touching.
  EXPECT_FALSE(violates_imminent_collision(Vector3d(100, 0, 0), n, 2.0, 0.0));
  EXPECT_FALSE(violates_imminent_collision(Vector3d(100, 0, 0), Vector3d::Zero(), 2.0, 0.25));
  EXPECT_TRUE(violates_imminent_collision(Vector3d(1e-6, 0, 0), n, 0.0, 0.25));
  EXPECT_FALSE(violates_imminent_collision(Vector3d::Zero(), n, 0.0, 0.25));
}

TEST(ImminentCollision, ConservativeDeceleration) {
  using sbmpo::spacecraft::conservative_decel_mps2;
  EXPECT_DOUBLE_EQ(conservative_decel_mps2(Vector3d(1, 1, 1), 100.0), 0.01);  // Table 2
  EXPECT_DOUBLE_EQ(conservative_decel_mps2(Vector3d(2, 1, 3), 10.0), 0.1);
  EXPECT_EQ(conservative_decel_mps2(Vector3d(1, 1, 1), 0.0), 0.0);
}

// One sphere of radius 1 at 10 m along x; the 1 m cube at the origin: d = 10 - 1 - 0.5 = 8.5.
TEST(ImminentCollision, NearestObstacleDistanceAndDirection) {
  FclEnvironment env;
  Vector3d dir;
  EXPECT_EQ(env.nearest_obstacle(Vector3d::Zero(), dir), std::numeric_limits<double>::infinity());
  EXPECT_EQ(dir, Vector3d::Zero());
  ASSERT_EQ(env.add_sphere(Vector3d(10, 0, 0), 1.0), "");
  const double rho = std::sqrt(0.75);
  EXPECT_NEAR(env.nearest_obstacle(Vector3d::Zero(), dir), 9.0 - rho, 1e-12);  // bounding sphere
  EXPECT_TRUE(dir.isApprox(Vector3d::UnitX()));
  EXPECT_NEAR(env.nearest_obstacle_box(make_state(Vector3d::Zero(), Vector3d::Zero()), dir), 8.5,
              1e-12);
  EXPECT_TRUE(dir.isApprox(Vector3d::UnitX()));
  const Quaterniond turned(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()));
  EXPECT_NEAR(env.nearest_obstacle_box(make_state(Vector3d::Zero(), Vector3d::Zero(), turned), dir),
              9.0 - std::sqrt(0.5), 1e-12);
  // A nearer obstacle on +y takes over.
  ASSERT_EQ(env.add_sphere(Vector3d(0, 5, 0), 1.0), "");
  EXPECT_NEAR(env.nearest_obstacle_box(make_state(Vector3d::Zero(), Vector3d::Zero()), dir), 3.5,
              1e-12);
  EXPECT_TRUE(dir.isApprox(Vector3d::UnitY()));
}

TEST(ImminentCollision, EdgeValidAcceptsAndRejectsAroundSqrt2ad) {
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(10, 0, 0), 1.0), "");
  FclEnvironmentOptions o;
  o.imminent_collision_decel_mps2 = 0.01;
  ASSERT_EQ(env.set_options(o), "");
  const double v_max = std::sqrt(2 * 0.01 * 8.5);
  EXPECT_TRUE(arrive_valid(env, Vector3d(0.99 * v_max, 0, 0)));
  EXPECT_FALSE(arrive_valid(env, Vector3d(1.01 * v_max, 0, 0)));
  EXPECT_TRUE(arrive_valid(env, Vector3d(-5.0, 0, 0)));               // moving away
  EXPECT_TRUE(arrive_valid(env, Vector3d(0.99 * v_max, 3.0, -3.0)));  // sideways does not count
  // state_valid judges geometry only.
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero(), Vector3d(5.0, 0, 0))));
  // The box's attitude changes d: turned 45 deg it reaches 0.707 m toward the sphere.
  const Quaterniond turned(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()));
  const double v_turned = std::sqrt(2 * 0.01 * (9.0 - std::sqrt(0.5)));
  const double v_mid = 0.5 * (v_max + v_turned);
  EXPECT_TRUE(arrive_valid(env, Vector3d(v_mid, 0, 0)));
  EXPECT_FALSE(arrive_valid(env, Vector3d(v_mid, 0, 0), turned));
  // Only the nearest obstacle is used (eq. 10): with a nearer sphere on +y, the fast approach
  // toward the +x sphere is not judged.
  FclEnvironment two = env;
  ASSERT_EQ(two.add_sphere(Vector3d(0, 5, 0), 1.0), "");
  EXPECT_TRUE(arrive_valid(two, Vector3d(1.01 * v_max, 0, 0)));
  EXPECT_FALSE(arrive_valid(two, Vector3d(0, std::sqrt(2 * 0.01 * 3.5) * 1.01, 0)));
}

TEST(ImminentCollision, SwitchesOnAndOff) {
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(10, 0, 0), 1.0), "");
  const Vector3d fast(1.0, 0, 0);        // far above sqrt(0.17) = 0.41 m/s
  EXPECT_TRUE(arrive_valid(env, fast));  // off by default
  env.set_imminent_collision_decel(0.01);
  EXPECT_FALSE(arrive_valid(env, fast));
  env.set_imminent_collision_decel(0.0);
  EXPECT_TRUE(arrive_valid(env, fast));
  env.set_imminent_collision_decel(-1.0);
  EXPECT_TRUE(arrive_valid(env, fast));
  env.set_imminent_collision_decel(0.1);  // more braking: sqrt(1.7) = 1.30 m/s allowed
  EXPECT_TRUE(arrive_valid(env, fast));
  EXPECT_DOUBLE_EQ(env.options().imminent_collision_decel_mps2, 0.1);
}

// Boxes, cylinders and meshes with the face 9 m away along x.
TEST(ImminentCollision, OtherObstacleTypes) {
  const double a = 0.01;
  const double rho = std::sqrt(0.75);
  struct Case {
    int kind;
    double d;  // the distance eq. (10) uses for the aligned 1 m cube at the origin
  };
  for (const Case c : {Case{0, 8.5}, Case{1, 8.5}, Case{2, 9.0 - rho}}) {
    FclEnvironment env;
    if (c.kind == 0) {
      ASSERT_EQ(env.add_box(Vector3d(10, 0, 0), Vector3d(2, 2, 2)), "");
    } else if (c.kind == 1) {
      ASSERT_EQ(env.add_cylinder(Vector3d(10, 0, 0), 1.0, 2.0), "");
    } else {
      ASSERT_EQ(env.add_mesh(data_dir() + "/cube_binary.stl", Vector3d(10, 0, 0),
                             Quaterniond::Identity(), 2.0),
                "");
    }
    Vector3d dir;
    EXPECT_NEAR(env.nearest_obstacle(Vector3d::Zero(), dir), 9.0 - rho, 1e-6) << c.kind;
    EXPECT_TRUE(dir.isApprox(Vector3d::UnitX(), 1e-6)) << c.kind << " " << dir.transpose();
    EXPECT_NEAR(env.nearest_obstacle_box(make_state(Vector3d::Zero(), Vector3d::Zero()), dir), c.d,
                1e-6)
        << c.kind;
    env.set_imminent_collision_decel(a);
    const double v_max = std::sqrt(2 * a * c.d);
    EXPECT_TRUE(arrive_valid(env, Vector3d(0.99 * v_max, 0, 0))) << c.kind;
    EXPECT_FALSE(arrive_valid(env, Vector3d(1.01 * v_max, 0, 0))) << c.kind;
  }
}

// A turned mesh cube and the same cube as a box obstacle give the same nearest distance and
// direction (the mesh path goes through FCL, the box path is analytic).
TEST(ImminentCollision, MeshAndBoxNearestAgreeWhenTurned) {
  const Quaterniond q(Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.2, Vector3d::UnitX()));
  FclEnvironment mesh, box;
  ASSERT_EQ(mesh.add_mesh(data_dir() + "/cube.obj", Vector3d(10, 0, 0), q, 2.0), "");
  ASSERT_EQ(box.add_box(Vector3d(10, 0, 0), Vector3d(2, 2, 2), q), "");
  for (const Vector3d& p : {Vector3d(0, 2, 0.5), Vector3d(8, -3, 1), Vector3d(12, 4, -4)}) {
    Vector3d dm, db;
    EXPECT_NEAR(mesh.nearest_obstacle(p, dm), box.nearest_obstacle(p, db), 1e-6);
    EXPECT_TRUE(dm.isApprox(db, 1e-5)) << dm.transpose() << " vs " << db.transpose();
  }
}

}  // namespace
