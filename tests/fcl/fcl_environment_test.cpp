// FclEnvironment: hit/miss per obstacle type, attitude, margin, tunnelling, and agreement of
// the broad phase + exact tests with a brute-force pure-FCL check on random edges.
#include "sbmpo/spacecraft/constraints/fcl_environment.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <new>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

// Count heap allocations made by this binary (to check that edge_valid makes none).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // GCC 12 false positive on malloc/free
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using sbmpo::spacecraft::FclEnvironment;
using sbmpo::spacecraft::FclEnvironmentOptions;
using sbmpo::spacecraft::State;
using sbmpo::spacecraft::TriangleMesh;

const double kPi = std::acos(-1.0);

// The Checker interface SpacecraftModel<Checker> calls, exactly: const, noexcept, bool.
static_assert(std::is_same_v<decltype(std::declval<const FclEnvironment&>().state_valid(
                                 std::declval<const State&>())),
                             bool>);
static_assert(std::is_same_v<decltype(std::declval<const FclEnvironment&>().edge_valid(
                                 std::declval<const State&>(), std::declval<const State&>(), 1.0)),
                             bool>);
static_assert(
    noexcept(std::declval<const FclEnvironment&>().state_valid(std::declval<const State&>())));
static_assert(noexcept(std::declval<const FclEnvironment&>().edge_valid(
    std::declval<const State&>(), std::declval<const State&>(), 1.0)));
static_assert(std::is_copy_constructible_v<FclEnvironment>);

std::string data_dir() {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

State make_state(const Vector3d& r, const Vector3d& v = Vector3d::Zero(),
                 const Quaterniond& q = Quaterniond::Identity()) {
  State x = State::Zero();
  x.segment<3>(sbmpo::spacecraft::kPos) = r;
  x.segment<3>(sbmpo::spacecraft::kVel) = v;
  x.segment<4>(sbmpo::spacecraft::kQuat) << q.w(), q.x(), q.y(), q.z();
  return x;
}

Quaterniond about_z(double deg) {
  return Quaterniond(Eigen::AngleAxisd(deg * kPi / 180.0, Vector3d::UnitZ()));
}
Quaterniond about_y(double deg) {
  return Quaterniond(Eigen::AngleAxisd(deg * kPi / 180.0, Vector3d::UnitY()));
}

// A 1 m cube at the origin reaches x = 0.5 aligned and x = 0.7071 when turned 45 deg about z.
// Each obstacle below has its near surface at x = 0.6: the aligned box misses, the turned hits.
TEST(FclEnvironment, SphereHitMissAndAttitude) {
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(1.6, 0, 0), 1.0), "");
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero())));
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(45))));
  EXPECT_FALSE(env.state_valid(make_state(Vector3d(0.2, 0, 0))));
  EXPECT_TRUE(env.state_valid(make_state(Vector3d(-0.2, 0, 0), Vector3d::Zero(), about_z(45))));
  // Corner case: sphere off the diagonal, the box corner (0.5, 0.5, 0.5) is the nearest point.
  FclEnvironment corner;
  const Vector3d dir = Vector3d(1, 1, 1).normalized();
  ASSERT_EQ(corner.add_sphere(Vector3d::Constant(0.5) + 0.3 * dir, 0.29), "");
  EXPECT_TRUE(corner.state_valid(make_state(Vector3d::Zero())));
  ASSERT_EQ(corner.add_sphere(Vector3d::Constant(0.5) + 0.3 * dir, 0.31), "");
  EXPECT_FALSE(corner.state_valid(make_state(Vector3d::Zero())));
}

TEST(FclEnvironment, BoxHitMissAndAttitude) {
  FclEnvironment env;
  ASSERT_EQ(env.add_box(Vector3d(0.7, 0, 0), Vector3d(0.2, 3, 3)), "");
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero())));
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(45))));
  // The obstacle's own attitude: a thin plate turned 90 deg about y lies flat (normal x -> z).
  FclEnvironment plate;
  ASSERT_EQ(plate.add_box(Vector3d(0, 0, 0.62), Vector3d(3, 3, 0.2)), "");
  EXPECT_FALSE(plate.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_y(45))));
  FclEnvironment turned;
  ASSERT_EQ(turned.add_box(Vector3d(0, 0, 0.62), Vector3d(0.2, 3, 3), about_y(90)), "");
  EXPECT_TRUE(turned.state_valid(make_state(Vector3d::Zero())));
  EXPECT_FALSE(turned.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_y(45))));
}

TEST(FclEnvironment, CylinderHitMissAttitudeAndAxisIsLocalZ) {
  FclEnvironment env;  // axis along z, surface at x = 0.6
  ASSERT_EQ(env.add_cylinder(Vector3d(1.1, 0, 0), 0.5, 4.0), "");
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero())));
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(45))));
  // A z-axis cylinder above the box with its cap at z = 0.4 touches; the same cylinder laid
  // along x (turned 90 deg about y) at that height is a rod 2.4 m up, far from the box.
  FclEnvironment up, rod;
  ASSERT_EQ(up.add_cylinder(Vector3d(0, 0, 2.4), 0.5, 4.0), "");
  ASSERT_EQ(rod.add_cylinder(Vector3d(0, 0, 2.4), 0.5, 4.0, about_y(90)), "");
  EXPECT_FALSE(up.state_valid(make_state(Vector3d::Zero())));
  EXPECT_TRUE(rod.state_valid(make_state(Vector3d::Zero())));
}

TEST(FclEnvironment, MeshHitMissAttitudeAndScale) {
  for (const char* file : {"/cube_binary.stl", "/cube.obj"}) {
    FclEnvironment env;  // the unit cube scaled to 1.2 m, face at x = 0.6
    ASSERT_EQ(env.add_mesh(data_dir() + file, Vector3d(1.2, 0, 0), Quaterniond::Identity(), 1.2),
              "");
    EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero()))) << file;
    EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(45))))
        << file;
    EXPECT_FALSE(env.state_valid(make_state(Vector3d(0.15, 0, 0)))) << file;
  }
  // The mesh's own attitude: the cube turned 45 deg about z reaches x = 1.2 - 0.6 * 1.414.
  FclEnvironment env;
  ASSERT_EQ(env.add_mesh(data_dir() + "/cube_binary.stl", Vector3d(1.2, 0, 0), about_z(45), 1.2),
            "");
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero())));
  EXPECT_TRUE(env.state_valid(make_state(Vector3d(-0.2, 0, 0))));
  // Loader errors come back from add_mesh, nothing is added.
  const std::string err = env.add_mesh(data_dir() + "/nope.stl", Vector3d::Zero());
  EXPECT_NE(err.find("nope.stl"), std::string::npos);
  EXPECT_EQ(env.num_obstacles(), 1u);
}

TEST(FclEnvironment, ClearanceMargin) {
  // Sphere: exact Euclidean clearance 3 - 0.5 - 1 = 1.5 m.
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(3, 0, 0), 1.0), "");
  FclEnvironmentOptions o;
  o.clearance_margin_m = 1.49;
  ASSERT_EQ(env.set_options(o), "");
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero())));
  o.clearance_margin_m = 1.51;
  ASSERT_EQ(env.set_options(o), "");
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero())));
  // Box, cylinder, mesh: face-on clearance 0.6 - 0.5 = 0.1 m.
  for (int kind = 0; kind < 3; ++kind) {
    FclEnvironment e;
    if (kind == 0) {
      ASSERT_EQ(e.add_box(Vector3d(0.7, 0, 0), Vector3d(0.2, 3, 3)), "");
    }
    if (kind == 1) {
      ASSERT_EQ(e.add_cylinder(Vector3d(1.1, 0, 0), 0.5, 4.0), "");
    }
    if (kind == 2) {
      ASSERT_EQ(
          e.add_mesh(data_dir() + "/cube.obj", Vector3d(1.2, 0, 0), Quaterniond::Identity(), 1.2),
          "");
    }
    o.clearance_margin_m = 0.09;
    ASSERT_EQ(e.set_options(o), "");
    EXPECT_TRUE(e.state_valid(make_state(Vector3d::Zero()))) << kind;
    o.clearance_margin_m = 0.11;
    ASSERT_EQ(e.set_options(o), "");
    EXPECT_FALSE(e.state_valid(make_state(Vector3d::Zero()))) << kind;
  }
  // Bad options are refused and leave the environment unchanged.
  o.clearance_margin_m = -1;
  EXPECT_FALSE(env.set_options(o).empty());
  o.clearance_margin_m = 0;
  o.spacecraft_size_m = Vector3d(1, 0, 1);
  EXPECT_FALSE(env.set_options(o).empty());
  EXPECT_DOUBLE_EQ(env.options().clearance_margin_m, 1.51);
}

TEST(FclEnvironment, SpacecraftSizeIsConfigurable) {
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(2.0, 0, 0), 1.0), "");
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero())));
  FclEnvironmentOptions o;
  o.spacecraft_size_m = Vector3d(2.2, 0.5, 0.5);  // long along body x: reaches 1.1 > 1.0
  ASSERT_EQ(env.set_options(o), "");
  EXPECT_FALSE(env.state_valid(make_state(Vector3d::Zero())));
  EXPECT_TRUE(env.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(90))));
}

TEST(FclEnvironment, InvalidObstaclesAreRefused) {
  FclEnvironment env;
  EXPECT_FALSE(env.add_sphere(Vector3d::Zero(), 0.0).empty());
  EXPECT_FALSE(env.add_sphere(Vector3d(NAN, 0, 0), 1.0).empty());
  EXPECT_FALSE(env.add_box(Vector3d::Zero(), Vector3d(1, -1, 1)).empty());
  EXPECT_FALSE(env.add_box(Vector3d::Zero(), Vector3d(1, 1, 1), Quaterniond(0, 0, 0, 0)).empty());
  EXPECT_FALSE(env.add_cylinder(Vector3d::Zero(), 1.0, 0.0).empty());
  EXPECT_FALSE(env.add_mesh(TriangleMesh{}, Vector3d::Zero()).empty());
  EXPECT_EQ(env.num_obstacles(), 0u);
  State bad = make_state(Vector3d::Zero());
  bad.segment<4>(sbmpo::spacecraft::kQuat).setZero();
  EXPECT_FALSE(env.state_valid(bad));
  EXPECT_FALSE(env.edge_valid(make_state(Vector3d::Zero()), bad, 1.0));
  EXPECT_TRUE(env.edge_valid(make_state(Vector3d::Zero()), make_state(Vector3d(1, 0, 0)), 1.0));
}

// Both ends are free and an obstacle far thinner than the step lies between them.
TEST(FclEnvironment, ThinObstaclesBetweenTheEndsAreNotTunnelled) {
  const State a = make_state(Vector3d(0, 0, 0), Vector3d(2, 0, 0));
  const State b = make_state(Vector3d(10, 0, 0), Vector3d(2, 0, 0));
  const State b_miss = make_state(Vector3d(10, 6, 0), Vector3d(2, 0, 0));
  TriangleMesh wall;  // a single triangle standing across the path at x = 5
  wall.vertices = {Vector3d(0, -2, -2), Vector3d(0, 2, -2), Vector3d(0, 0, 2)};
  wall.triangles = {{0u, 1u, 2u}};
  for (int kind = 0; kind < 4; ++kind) {
    FclEnvironment env;
    if (kind == 0) {
      ASSERT_EQ(env.add_sphere(Vector3d(5, 0, 0), 0.01), "");
    }
    if (kind == 1) {
      ASSERT_EQ(env.add_box(Vector3d(5, 0, 0), Vector3d(0.005, 1.2, 1.2)), "");
    }
    if (kind == 2) {
      ASSERT_EQ(env.add_cylinder(Vector3d(5, 0, 0), 0.003, 2.0), "");
    }
    if (kind == 3) {
      ASSERT_EQ(env.add_mesh(wall, Vector3d(5, 0, 0)), "");
    }
    ASSERT_TRUE(env.state_valid(a) && env.state_valid(b)) << kind;
    EXPECT_FALSE(env.edge_valid(a, b, 5.0)) << kind;
    EXPECT_FALSE(env.edge_valid(b, a, 5.0)) << kind;
    EXPECT_TRUE(env.edge_valid(a, b_miss, 5.0)) << kind;
  }
}

// The checked path is the Hermite arc through the velocities, not the chord.
TEST(FclEnvironment, EdgeFollowsTheArcNotTheChord) {
  // y(s) = 10 s (1 - s) for these end velocities and dt = 5 s: 2.5 m at the middle.
  const State a = make_state(Vector3d(0, 0, 0), Vector3d(2, 2, 0));
  const State b = make_state(Vector3d(10, 0, 0), Vector3d(2, -2, 0));
  FclEnvironment on_arc, on_chord;
  ASSERT_EQ(on_arc.add_sphere(Vector3d(5, 2.5, 0), 0.3), "");
  ASSERT_EQ(on_chord.add_sphere(Vector3d(5, 0, 0), 0.3), "");
  EXPECT_FALSE(on_arc.edge_valid(a, b, 5.0));
  EXPECT_TRUE(on_chord.edge_valid(a, b, 5.0));
  // The attitude is slerped: a turn of 90 deg about z passes 45 deg, where the box is widest.
  FclEnvironment side;
  ASSERT_EQ(side.add_box(Vector3d(0.7, 0, 0), Vector3d(0.2, 3, 3)), "");
  const State s0 = make_state(Vector3d::Zero());
  const State s1 = make_state(Vector3d::Zero(), Vector3d::Zero(), about_z(90));
  ASSERT_TRUE(side.state_valid(s0) && side.state_valid(s1));
  EXPECT_FALSE(side.edge_valid(s0, s1, 2.0));
}

TEST(FclEnvironment, EdgeMarginAndEnds) {
  // Passing a sphere at 1.0 m clearance (centre offset 2.5, radius 1, half size 0.5).
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(5, 2.5, 0), 1.0), "");
  const State a = make_state(Vector3d(0, 0, 0), Vector3d(2, 0, 0));
  const State b = make_state(Vector3d(10, 0, 0), Vector3d(2, 0, 0));
  FclEnvironmentOptions o;
  o.clearance_margin_m = 0.95;
  ASSERT_EQ(env.set_options(o), "");
  EXPECT_TRUE(env.edge_valid(a, b, 5.0));
  o.clearance_margin_m = 1.05;
  ASSERT_EQ(env.set_options(o), "");
  EXPECT_FALSE(env.edge_valid(a, b, 5.0));
  // End state in collision, start state in collision.
  FclEnvironment e2;
  ASSERT_EQ(e2.add_box(Vector3d(10, 0, 0), Vector3d(1, 1, 1)), "");
  EXPECT_FALSE(e2.edge_valid(a, b, 5.0));
  EXPECT_FALSE(e2.edge_valid(b, a, 5.0));
}

// The separating-axis box test used for box obstacles gives FCL's box-box answer.
TEST(FclEnvironment, BoxSeparatingAxisTestMatchesFcl) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int overlaps = 0;
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    const Vector3d ha(0.1 + std::abs(u(rng)), 0.1 + std::abs(u(rng)), 0.1 + std::abs(u(rng)));
    const Vector3d hb(0.05 + std::abs(u(rng)), 0.05 + 2 * std::abs(u(rng)),
                      0.05 + std::abs(u(rng)));
    const Eigen::Matrix3d Ra = Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)))
                                   .normalized()
                                   .toRotationMatrix();
    const Eigen::Matrix3d Rb = Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)))
                                   .normalized()
                                   .toRotationMatrix();
    const Vector3d pa(u(rng), u(rng), u(rng)), pb = pa + 2.0 * Vector3d(u(rng), u(rng), u(rng));
    const bool sat = sbmpo::spacecraft::detail::fcl_env::boxes_overlap(ha, Ra, pa, hb, Rb, pb);
    const fcl::Boxd a(2 * ha.x(), 2 * ha.y(), 2 * ha.z()), b(2 * hb.x(), 2 * hb.y(), 2 * hb.z());
    fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
    ta.linear() = Ra;
    ta.translation() = pa;
    tb.linear() = Rb;
    tb.translation() = pb;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    const bool ref = fcl::collide(&a, ta, &b, tb, req, res) > 0;
    EXPECT_EQ(sat, ref) << k;
    overlaps += ref ? 1 : 0;
  }
  EXPECT_GT(overlaps, n / 5);
  EXPECT_LT(overlaps, n - n / 5);
}

// ---- brute force ----------------------------------------------------------------------------

struct Field {
  struct Sphere {
    Vector3d c;
    double r;
  };
  struct Shape {
    std::shared_ptr<fcl::CollisionGeometryd> geom;
    fcl::Transform3d tf;
    double bound;  // bounding radius about tf.translation() (generous)
  };
  std::vector<Sphere> spheres;
  std::vector<Shape> shapes;
};

// Independent re-implementation of the documented path: Hermite basis and Eigen slerp.
void path_pose(const State& a, const State& b, double dt, double s, Vector3d& p, Quaterniond& q) {
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  p = h00 * a.segment<3>(0) + h10 * dt * a.segment<3>(3) + h01 * b.segment<3>(0) +
      h11 * dt * b.segment<3>(3);
  const Quaterniond qa(a[6], a[7], a[8], a[9]), qb(b[6], b[7], b[8], b[9]);
  q = qa.normalized().slerp(s, qb.normalized());
}

// True when some pose sampled along the path violates `margin` in the sense the environment
// uses: Euclidean for spheres (FCL sphere of radius r + margin against the real box), an
// inflated box for the other shapes. `inflate_scale` shrinks the box inflation (see below).
bool brute_force_hits(const Field& f, const Vector3d& size, const State& a, const State& b,
                      double dt, double margin, double box_inflation, double step_m) {
  const double rho_big = (0.5 * size + Vector3d::Constant(std::max(box_inflation, 0.0))).norm();
  // Sample count: consecutive poses move every point of the inflated box by <= step_m.
  double len = 0.0, ang = 0.0;
  Vector3d prev_p;
  Quaterniond prev_q;
  path_pose(a, b, dt, 0.0, prev_p, prev_q);
  for (int k = 1; k <= 200; ++k) {
    Vector3d p;
    Quaterniond q;
    path_pose(a, b, dt, k / 200.0, p, q);
    len = std::max(len, (p - prev_p).norm() * 200.0);
    ang = std::max(ang, prev_q.angularDistance(q) * 200.0);
    prev_p = p;
    prev_q = q;
  }
  const int n = std::max(2, static_cast<int>(std::ceil(1.2 * (len + ang * rho_big) / step_m)));
  const auto real_box = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  const Vector3d big = size + Vector3d::Constant(2.0 * box_inflation);
  const auto big_box = std::make_shared<fcl::Boxd>(big.x(), big.y(), big.z());
  fcl::CollisionRequestd req;
  for (int k = 0; k <= n; ++k) {
    Vector3d p;
    Quaterniond q;
    path_pose(a, b, dt, static_cast<double>(k) / n, p, q);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() = q.toRotationMatrix();
    tf.translation() = p;
    for (const auto& s : f.spheres) {
      if ((s.c - p).norm() > s.r + margin + rho_big + 1.0) continue;
      const fcl::Sphered ball(s.r + margin);
      fcl::Transform3d ts = fcl::Transform3d::Identity();
      ts.translation() = s.c;
      fcl::CollisionResultd res;
      if (fcl::collide(&ball, ts, real_box.get(), tf, req, res) > 0) return true;
    }
    for (const auto& s : f.shapes) {
      if ((s.tf.translation() - p).norm() > s.bound + rho_big + 1.0) continue;
      fcl::CollisionResultd res;
      if (fcl::collide(s.geom.get(), s.tf, big_box.get(), tf, req, res) > 0) return true;
    }
  }
  return false;
}

// Random edges through a cluttered field. The environment's guarantee brackets it between two
// brute-force runs: a violation of (margin - tol) anywhere forces a rejection, and a rejection
// always has a pose that violates the margin (seen by a fine brute force at margin + tol).
// For boxes, cylinders and meshes the Euclidean (margin - tol) neighbourhood is probed with the
// box inflated by (margin - tol) / sqrt(3), which lies inside it.
TEST(FclEnvironment, AgreesWithBruteForceFclOnRandomEdges) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double margin = 0.2, tol = 0.02, dt = 2.0;
  FclEnvironmentOptions o;
  o.clearance_margin_m = margin;
  o.edge_tolerance_m = tol;
  o.spacecraft_size_m = Vector3d(1.0, 0.8, 0.6);
  FclEnvironment env;
  ASSERT_EQ(env.set_options(o), "");
  Field field;
  TriangleMesh cube;
  ASSERT_EQ(sbmpo::spacecraft::load_mesh(data_dir() + "/cube_binary.stl", cube), "");
  for (int i = 0; i < 36; ++i) {
    const Vector3d c(5 * u(rng), 5 * u(rng), 5 * u(rng));
    const Quaterniond q = Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng))).normalized();
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() = q.toRotationMatrix();
    tf.translation() = c;
    const int kind = i % 4;
    if (kind == 0) {
      const double r = 0.3 + 0.7 * std::abs(u(rng));
      ASSERT_EQ(env.add_sphere(c, r), "");
      field.spheres.push_back({c, r});
    } else if (kind == 1) {
      // Every other box is a 1 cm plate: thin obstacles are where tunnelling would show.
      const double thick = (i % 8 == 1) ? 0.01 : 0.1 + std::abs(u(rng));
      const Vector3d sz(thick, 0.1 + 2 * std::abs(u(rng)), 0.1 + std::abs(u(rng)));
      ASSERT_EQ(env.add_box(c, sz, q), "");
      field.shapes.push_back(
          {std::make_shared<fcl::Boxd>(sz.x(), sz.y(), sz.z()), tf, 0.5 * sz.norm()});
    } else if (kind == 2) {
      const double r = 0.1 + 0.5 * std::abs(u(rng)), len = 0.2 + 2 * std::abs(u(rng));
      ASSERT_EQ(env.add_cylinder(c, r, len, q), "");
      field.shapes.push_back(
          {std::make_shared<fcl::Cylinderd>(r, len), tf, std::hypot(r, len / 2)});
    } else {
      const double scale = 0.5 + std::abs(u(rng));
      ASSERT_EQ(env.add_mesh(cube, c, q, scale), "");
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> vs;
      std::vector<fcl::Triangle> ts;
      for (const auto& v : cube.vertices) vs.push_back(scale * v);
      for (const auto& t : cube.triangles) ts.emplace_back(t[0], t[1], t[2]);
      bvh->beginModel();
      bvh->addSubModel(vs, ts);
      bvh->endModel();
      field.shapes.push_back({bvh, tf, scale * 0.9});
    }
  }
  int rejected = 0, exact_agree = 0, total = 0;
  const int n_edges = 2000;
  for (int e = 0; e < n_edges; ++e) {
    const Vector3d p0(5 * u(rng), 5 * u(rng), 5 * u(rng));
    const Vector3d v0(u(rng), u(rng), u(rng));
    const Vector3d v1 = v0 + 0.3 * Vector3d(u(rng), u(rng), u(rng));
    const Vector3d p1 = p0 + 0.5 * dt * (v0 + v1);
    const Quaterniond q0 =
        Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng))).normalized();
    const Quaterniond q1 = q0 * Quaterniond(Eigen::AngleAxisd(
                                    0.8 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()));
    const State a = make_state(p0, v0, q0), b = make_state(p1, v1, q1);
    if (!env.state_valid(a)) continue;  // the planner only expands valid states
    ++total;
    const bool ok = env.edge_valid(a, b, dt);
    rejected += ok ? 0 : 1;
    const bool must_reject = brute_force_hits(field, o.spacecraft_size_m, a, b, dt, margin - tol,
                                              (margin - tol) / std::sqrt(3.0), tol);
    if (must_reject) {
      EXPECT_FALSE(ok) << "edge " << e << " accepted with a violation of margin - tol";
    }
    if (!ok) {
      EXPECT_TRUE(brute_force_hits(field, o.spacecraft_size_m, a, b, dt, margin + tol, margin + tol,
                                   tol / 2))
          << "edge " << e << " rejected without a witness";
    }
    const bool bf = brute_force_hits(field, o.spacecraft_size_m, a, b, dt, margin, margin, tol / 2);
    exact_agree += (bf == !ok) ? 1 : 0;
  }
  std::printf(
      "random edges: %d checked, %d rejected, %d agree exactly with brute force at the margin\n",
      total, rejected, exact_agree);
  EXPECT_GT(total, 1000);
  EXPECT_GT(rejected, total / 10);  // the field is cluttered enough to be a real test
  EXPECT_LT(rejected, total - total / 10);
  EXPECT_GE(exact_agree, total * 97 / 100);
}

// Const calls from several threads give the same answers as one thread (FCL shapes included).
TEST(FclEnvironment, ConcurrentConstCallsAgree) {
  FclEnvironment env;
  ASSERT_EQ(env.add_sphere(Vector3d(3, 0, 0), 1.0), "");
  ASSERT_EQ(env.add_box(Vector3d(0, 3, 0), Vector3d(1, 2, 1), about_z(30)), "");
  ASSERT_EQ(env.add_cylinder(Vector3d(0, 0, 3), 0.5, 2.0, about_y(40)), "");
  ASSERT_EQ(env.add_mesh(data_dir() + "/cube_binary.stl", Vector3d(-3, 0, 0), about_z(10), 1.5),
            "");
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> from, to;
  for (int k = 0; k < 2000; ++k) {
    const Vector3d p(4 * u(rng), 4 * u(rng), 4 * u(rng)), v(u(rng), u(rng), u(rng));
    from.push_back(make_state(p, v, about_z(180 * u(rng))));
    to.push_back(make_state(p + 2 * v, v, about_y(180 * u(rng))));
  }
  std::vector<char> expected(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) expected[k] = env.edge_valid(from[k], to[k], 2.0);
  std::vector<char> got_a(from.size()), got_b(from.size());
  auto run = [&](std::vector<char>& out) {
    for (std::size_t k = 0; k < from.size(); ++k) out[k] = env.edge_valid(from[k], to[k], 2.0);
  };
  std::thread ta(run, std::ref(got_a)), tb(run, std::ref(got_b));
  ta.join();
  tb.join();
  EXPECT_EQ(got_a, expected);
  EXPECT_EQ(got_b, expected);
}

// Spheres (analytic) and boxes (separating axes) allocate nothing per call, near or far, valid
// or not, with eq. (10) on.
TEST(FclEnvironment, EdgeValidDoesNotAllocate) {
  FclEnvironment env;
  FclEnvironmentOptions o;
  o.clearance_margin_m = 0.3;
  o.imminent_collision_decel_mps2 = 0.01;
  ASSERT_EQ(env.set_options(o), "");
  ASSERT_EQ(env.add_sphere(Vector3d(3, 0, 0), 1.0), "");
  ASSERT_EQ(env.add_sphere(Vector3d(-3, 1, 0), 0.5), "");
  ASSERT_EQ(env.add_box(Vector3d(0, 3, 0), Vector3d(1, 2, 1), about_z(30)), "");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> from, to;
  for (int k = 0; k < 1000; ++k) {
    const Vector3d p(4 * u(rng), 4 * u(rng), 4 * u(rng)), v(u(rng), u(rng), u(rng));
    from.push_back(make_state(p, v, about_z(180 * u(rng))));
    to.push_back(make_state(p + 2 * v, v, about_y(180 * u(rng))));
  }
  int valid = 0;
  for (std::size_t k = 0; k < from.size(); ++k)
    valid += env.edge_valid(from[k], to[k], 2.0);  // warm
  const long before = g_allocations.load();
  for (int rep = 0; rep < 3; ++rep) {
    for (std::size_t k = 0; k < from.size(); ++k) {
      valid += env.edge_valid(from[k], to[k], 2.0);
      valid += env.state_valid(to[k]);
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 7000);  // some edges and states were rejected: the near paths ran
}

// ---- timing (printed; loose bound only) -----------------------------------------------------

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

TEST(FclEnvironment, EdgeValidTiming) {
  for (int n : {1, 7, 50}) {
    std::mt19937 rng(n);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    FclEnvironment env;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(env.add_sphere(Vector3d(100 * u(rng), 100 * u(rng), 100 * u(rng)),
                               5 + 10 * std::abs(u(rng))),
                "");
    }
    FclEnvironmentOptions o;
    o.clearance_margin_m = 0.5;
    o.imminent_collision_decel_mps2 = 0.01;
    ASSERT_EQ(env.set_options(o), "");
    std::vector<State> from, to;
    for (int k = 0; k < 4096; ++k) {
      const Vector3d p(110 * u(rng), 110 * u(rng), 110 * u(rng)), v(u(rng), u(rng), u(rng));
      const Quaterniond q =
          Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng))).normalized();
      from.push_back(make_state(p, 0.3 * v, q));
      to.push_back(make_state(p + 3 * 0.3 * v, 0.3 * v, q * about_z(5)));
    }
    int valid = 0;
    const int reps = 100;
    const double t0 = thread_cpu_ns();  // CPU time: the machine may be shared
    for (int r = 0; r < reps; ++r) {
      for (std::size_t k = 0; k < from.size(); ++k)
        valid += env.edge_valid(from[k], to[k], 3.0) ? 1 : 0;
    }
    const double ns = (thread_cpu_ns() - t0) / (reps * from.size());
    std::printf("edge_valid, %2d spheres (margin 0.5 m, eq. 10 on): %.1f ns/call, %.1f%% valid\n",
                n, ns, 100.0 * valid / (reps * from.size()));
    EXPECT_LT(ns, 20000.0);
  }
}

}  // namespace
