// ObstacleField: the Checker interface, errors naming the YAML field, hit/miss per kind and
// attitude, the margin, the queries for summaries, the broad phase against a brute-force loop,
// 100 000 obstacles, threads.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>
#include <type_traits>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace {

using namespace fixtures;
using sc::ObstacleField;
using sc::State;

// The Checker interface SpacecraftModel<Checker> calls, exactly: const, noexcept, bool.
static_assert(std::is_same_v<decltype(std::declval<const ObstacleField&>().state_valid(std::declval<const State&>())), bool>);
static_assert(noexcept(std::declval<const ObstacleField&>().state_valid(std::declval<const State&>())));
static_assert(noexcept(std::declval<const ObstacleField&>().edge_valid(std::declval<const State&>(),
                                                                       std::declval<const State&>(), 1.0)));
static_assert(noexcept(std::declval<const ObstacleField&>().edge_valid(
    std::declval<const State&>(), std::declval<const sc::Control&>(), std::declval<const State&>(), 1.0)));
static_assert(noexcept(std::declval<const ObstacleField&>().edge_collision_free(
    std::declval<const State&>(), std::declval<const sc::Control&>(), std::declval<const State&>(), 1.0)));
static_assert(std::is_nothrow_copy_constructible_v<ObstacleField> || std::is_copy_constructible_v<ObstacleField>);
static_assert(sc::detail::has_edge_valid_u<ObstacleField>::value, "the model passes the control");
static_assert(sc::detail::has_edge_collision_free_u<ObstacleField>::value);

// A 1 m cube at the origin reaches x = 0.5 aligned and x = 0.7071 when turned 45 deg about z.
// Each obstacle below has its near surface at x = 0.6: the aligned box misses, the turned hits.
TEST(ObstacleField, HitMissAndAttitudePerKind) {
  const State aligned = make_state(Vector3d::Zero());
  const State turned = make_state(Vector3d::Zero(), Vector3d::Zero(), about(Vector3d::UnitZ(), 45));
  for (const sc::Obstacle& o :
       {sphere(Vector3d(1.6, 0, 0), 1.0), box(Vector3d(0.7, 0, 0), Vector3d(0.2, 3, 3)),
        cylinder(Vector3d(1.1, 0, 0), 0.5, 4.0), mesh(cube_mesh(), Vector3d(1.2, 0, 0), Quaterniond::Identity(), 1.2)}) {
    const ObstacleField f = make_field({o});
    EXPECT_TRUE(f.state_valid(aligned)) << o.kind_name();
    EXPECT_FALSE(f.state_valid(turned)) << o.kind_name();
    EXPECT_FALSE(f.state_valid(make_state(Vector3d(0.15, 0, 0)))) << o.kind_name();
    EXPECT_EQ(f.first_violation(turned), 0) << o.kind_name();
    EXPECT_EQ(f.first_violation(aligned), -1) << o.kind_name();
    EXPECT_NEAR(f.clearance(aligned, 0), 0.1, 1e-6) << o.kind_name();
    // Margin: face-on clearance 0.1 m.
    EXPECT_TRUE(make_field({o}, 0.09).state_valid(aligned)) << o.kind_name();
    EXPECT_FALSE(make_field({o}, 0.11).state_valid(aligned)) << o.kind_name();
  }
  // Corner case: sphere off the diagonal, the box corner (0.5, 0.5, 0.5) is the nearest point.
  const Vector3d dir = Vector3d(1, 1, 1).normalized();
  EXPECT_TRUE(make_field({sphere(Vector3d::Constant(0.5) + 0.3 * dir, 0.29)}).state_valid(aligned));
  EXPECT_FALSE(make_field({sphere(Vector3d::Constant(0.5) + 0.3 * dir, 0.31)}).state_valid(aligned));
  // Obstacle attitudes: a thin plate turned 90 deg about y lies flat; the z-axis cylinder above
  // the box touches with its cap, the same one laid along x is a rod 2.4 m up.
  EXPECT_TRUE(make_field({box(Vector3d(0, 0, 0.62), Vector3d(0.2, 3, 3), about(Vector3d::UnitY(), 90))}).state_valid(aligned));
  EXPECT_FALSE(make_field({box(Vector3d(0, 0, 0.62), Vector3d(0.2, 3, 3), about(Vector3d::UnitY(), 90))})
                   .state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about(Vector3d::UnitY(), 45))));
  EXPECT_FALSE(make_field({cylinder(Vector3d(0, 0, 2.4), 0.5, 4.0)}).state_valid(aligned));
  EXPECT_TRUE(make_field({cylinder(Vector3d(0, 0, 2.4), 0.5, 4.0, about(Vector3d::UnitY(), 90))}).state_valid(aligned));
  // The mesh's own attitude: the cube turned 45 deg about z reaches x = 1.2 - 0.6 * 1.414.
  const ObstacleField m = make_field({mesh(cube_mesh(), Vector3d(1.2, 0, 0), about(Vector3d::UnitZ(), 45), 1.2)});
  EXPECT_FALSE(m.state_valid(aligned));
  EXPECT_TRUE(m.state_valid(make_state(Vector3d(-0.2, 0, 0))));
  // A mesh is a surface: a box deep inside the cube touches nothing (documented).
  EXPECT_TRUE(make_field({mesh(cube_mesh(), Vector3d::Zero(), Quaterniond::Identity(), 10.0)}).state_valid(aligned));
}

TEST(ObstacleField, SpacecraftSizeIsConfigurable) {
  const std::vector<sc::Obstacle> s = {sphere(Vector3d(2.0, 0, 0), 1.0)};
  EXPECT_TRUE(make_field(s).state_valid(make_state(Vector3d::Zero())));
  const ObstacleField f = make_field(s, 0.0, Vector3d(2.2, 0.5, 0.5));  // long along body x
  EXPECT_FALSE(f.state_valid(make_state(Vector3d::Zero())));
  EXPECT_TRUE(f.state_valid(make_state(Vector3d::Zero(), Vector3d::Zero(), about(Vector3d::UnitZ(), 90))));
}

TEST(ObstacleField, ErrorsNameTheField) {
  ObstacleField f;
  sc::ObstacleFieldOptions o;
  std::vector<sc::Obstacle> obs = {sphere(Vector3d(5, 0, 0), 1.0), box(Vector3d::Zero(), Vector3d(1, -1, 1))};
  sc::ProblemError e = f.build(obs, o);
  EXPECT_EQ(e.field, "obstacles[1].box.size");
  EXPECT_EQ(f.num_obstacles(), 0u);  // nothing half-built
  obs[1] = cylinder(Vector3d::Zero(), 1.0, 0.0);
  EXPECT_EQ(f.build(obs, o).field, "obstacles[1].cylinder.length");
  obs[1] = sphere(Vector3d(NAN, 0, 0), 1.0);
  EXPECT_EQ(f.build(obs, o).field, "obstacles[1].sphere.center");
  obs[1] = box(Vector3d::Zero(), Vector3d::Ones());
  std::get<ob::Box>(obs[1].shape).attitude = Vector4d(0, 0, 0, 0);
  EXPECT_EQ(f.build(obs, o).field, "obstacles[1].box.attitude");
  obs[1] = mesh(std::make_shared<sc::TriangleMesh>(), Vector3d::Zero());
  EXPECT_EQ(f.build(obs, o).field, "obstacles[1].mesh.file");
  auto bad = std::make_shared<sc::TriangleMesh>(*cube_mesh());
  bad->triangles.push_back({0u, 1u, 99u});
  obs[1] = mesh(bad, Vector3d::Zero());
  EXPECT_EQ(f.build(obs, o).field, "obstacles[1].mesh.file");
  obs.pop_back();
  o.clearance_margin_m = -1.0;
  EXPECT_EQ(f.build(obs, o).field, "planner.clearance_m");
  o.clearance_margin_m = 0.0;
  o.spacecraft.size_m = Vector3d(1, 0, 1);
  EXPECT_EQ(f.build(obs, o).field, "spacecraft.size_m");
  o.spacecraft.size_m = Vector3d::Ones();
  o.edge_tolerance_m = 0.0;
  EXPECT_EQ(f.build(obs, o).field, "edge_tolerance_m");
  o.edge_tolerance_m = 0.01;
  EXPECT_FALSE(f.build(obs, o));
  EXPECT_EQ(f.num_obstacles(), 1u);
}

TEST(ObstacleField, MakeObstacleFieldFromAProblem) {
  sc::Problem p;
  p.obstacles = {sphere(Vector3d(10, 0, 0), 2.0), box(Vector3d(0, 10, 0), Vector3d(1, 2, 3))};
  p.obstacles[1].target_body = true;
  p.planner.clearance_m = 0.25;
  ObstacleField f;
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  EXPECT_EQ(f.num_obstacles(), 2u);
  EXPECT_DOUBLE_EQ(f.options().clearance_margin_m, 0.25);
  EXPECT_EQ(f.options().imminent_collision, p.planner.imminent_collision);
  EXPECT_FALSE(f.target_body(0));
  EXPECT_TRUE(f.target_body(1));
  p.obstacles.push_back(sphere(Vector3d::Zero(), -1.0));
  const sc::ProblemError e = sc::make_obstacle_field(p, f);
  EXPECT_EQ(e.field, "obstacles[2].sphere.radius");
  EXPECT_EQ(e.field, p.validate().field);  // the same name Problem::validate gives
}

TEST(ObstacleField, QueriesForSummaries) {
  const ObstacleField f = make_field({sphere(Vector3d(5, 3, 0), 1.0), box(Vector3d(-5, 0, 0), Vector3d(1, 1, 1)),
                                      sphere(Vector3d(0.6, 0, 0), 0.2)});
  const State x = make_state(Vector3d::Zero());
  EXPECT_EQ(f.first_violation(x), 2);
  EXPECT_NEAR(f.clearance(x, 2), -0.1, 1e-12);  // the centre 0.1 m outside the face
  EXPECT_NEAR(f.clearance(x, 0), std::hypot(4.5, 2.5) - 1.0, 1e-9);
  EXPECT_NEAR(f.clearance(x, 1), 4.0, 1e-9);
  EXPECT_EQ(f.clearance(x, 7), std::numeric_limits<double>::infinity());
  int which = -1;
  EXPECT_LT(f.min_clearance(x, &which), 0.0);
  EXPECT_EQ(which, 2);
  // A straight pass along x at y = 0, z = 0 from x = 2 to 8 passes the sphere at (5, 3) with
  // clearance 3 - 0.5 - 1 = 1.5 m at t = 3 s (uniform 1 m/s).
  std::vector<State> states;
  std::vector<double> times;
  for (int k = 0; k <= 6; ++k) {
    states.push_back(make_state(Vector3d(2 + k, 0, 0), Vector3d(1, 0, 0)));
    times.push_back(k);
  }
  const ObstacleField pass = make_field({sphere(Vector3d(5.5, 3, 0), 1.0)});
  const sc::ClearanceAlong c = pass.min_clearance_along(states, times);
  EXPECT_NEAR(c.clearance_m, 1.5, 1e-9);  // reached for the box centre anywhere in [5, 6]
  EXPECT_GE(c.time_s, 3.0);
  EXPECT_LE(c.time_s, 4.0);
  // Between the states: a pass at 1 m steps whose closest point (x = 5.5, sphere at y = 2.1)
  // falls between two states.
  const ObstacleField mid = make_field({sphere(Vector3d(5.5, 2.1, 0), 0.1)});
  const sc::ClearanceAlong cm = mid.min_clearance_along(states, times);
  EXPECT_NEAR(cm.clearance_m, 2.1 - 0.5 - 0.1, 1e-9);
  EXPECT_LT(mid.min_clearance(states[3]), cm.clearance_m + 1e-12);
  EXPECT_EQ(c.obstacle, 0);
}

// The broad phase changes nothing: the field's answer equals the conjunction of one-obstacle
// fields, on random edges through clutter of every kind.
TEST(ObstacleField, BroadPhaseAgreesWithOneFieldPerObstacle) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sc::Obstacle> obs;
  for (int i = 0; i < 60; ++i) obs.push_back(random_obstacle(i % 4, Vector3d(8 * u(rng), 8 * u(rng), 8 * u(rng)), rng));
  const ObstacleField all = make_field(obs, 0.2);
  std::vector<ObstacleField> one;
  for (const auto& o : obs) one.push_back(make_field({o}, 0.2));
  int rejected = 0, n = 0;
  for (int e = 0; e < 3000; ++e) {
    const Vector3d p0(8 * u(rng), 8 * u(rng), 8 * u(rng)), v0(u(rng), u(rng), u(rng));
    const Vector3d v1 = v0 + 0.3 * Vector3d(u(rng), u(rng), u(rng));
    const State a = make_state(p0, v0, Quaterniond(brute::rotation(brute::random_quaternion(rng))));
    const State b = make_state(p0 + (v0 + v1), v1, Quaterniond(brute::rotation(brute::random_quaternion(rng))));
    bool expect_state = true, expect_edge = true;
    for (const auto& f : one) {
      expect_state = expect_state && f.state_valid(a);
      expect_edge = expect_edge && f.edge_valid(a, b, 2.0);
    }
    EXPECT_EQ(all.state_valid(a), expect_state) << e;
    EXPECT_EQ(all.edge_valid(a, b, 2.0), expect_edge) << e;
    rejected += expect_edge ? 0 : 1;
    ++n;
  }
  EXPECT_GT(rejected, n / 10);
  EXPECT_LT(rejected, n - n / 10);
  EXPECT_EQ(all.stats().work_limit_rejections, 0u);
}

// 100 000 obstacles: memory and build time in proportion, and queries as fast as with a few.
TEST(ObstacleField, HundredThousandObstacles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.5, 3.0);
  std::vector<sc::Obstacle> obs;
  obs.reserve(100000);
  for (int i = 0; i < 100000; ++i) {
    const Vector3d c(2000 * u(rng), 2000 * u(rng), 2000 * u(rng));
    if (c.norm() < 30.0) continue;  // keep the start clear
    if (i % 2)
      obs.push_back(sphere(c, r(rng)));
    else
      obs.push_back(box(c, Vector3d(r(rng), r(rng), r(rng)), about(Vector3d(u(rng), u(rng), 1), 90 * u(rng))));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ObstacleField f = make_field(obs, 0.5);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double mb = f.memory_bytes() / 1e6;
  std::printf("100000 obstacles: built in %.3f s, %.1f MB (%.0f bytes each)\n", build_s, mb,
              f.memory_bytes() / static_cast<double>(obs.size()));
  EXPECT_LT(mb, 40.0);
  // Build and plan times are printed, not asserted: speed is checked by bench/, not unit tests.
  // A one-node plan: 20 m from the goal, the root's analytic connection is the whole plan.
  sc::RendezvousSettings st;
  st.max_iterations = 1;
  st.max_nodes = 1000;
  sc::RendezvousPlanner<ObstacleField> planner;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(sc::standard_tolerance()), f, st),
            sbmpo::Status::Ok);
  const auto t1 = std::chrono::steady_clock::now();
  const auto& res = planner.plan(make_state(Vector3d(20, 0, 0)));
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("one-iteration plan among 100000 obstacles: %s, %lld nodes, %.3f ms\n", sbmpo::to_string(res.status),
              static_cast<long long>(res.nodes), 1e3 * plan_s);
  EXPECT_TRUE(res.solved());  // the root connects analytically: its segments checked among them all
  EXPECT_GT(res.connected_segments, 0);
  // Edge checks cost what they cost among a few obstacles.
  int valid = 0;
  const auto t2 = std::chrono::steady_clock::now();
  for (int k = 0; k < 20000; ++k) {
    const Vector3d p(1900 * u(rng), 1900 * u(rng), 1900 * u(rng)), v = Vector3d(u(rng), u(rng), u(rng));
    valid += f.edge_valid(make_state(p, v), make_state(p + 5 * v, v), 5.0) ? 1 : 0;
  }
  const double per_edge_us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count() / 20000;
  std::printf("edge_valid among 100000 obstacles: %.2f us per edge, %.1f%% valid\n", per_edge_us, valid / 200.0);
}

// A kind with exactly the documented interface and nothing more satisfies the field (the
// static_asserts of check_obstacle_kind), and a field can be built for fewer kinds.
struct MinimalKind {
  struct Spec {
    static constexpr const char* kName = "minimal";
    const char* validate() const noexcept { return nullptr; }
  };
  static const char* build(const Spec&, MinimalKind&) { return nullptr; }
  sc::geometry::Ball bounding_sphere() const noexcept { return {}; }
  sc::geometry::Aabb bounds() const noexcept { return {}; }
  double clearance(const Vector3d&, const sc::geometry::Pose&, double, sc::geometry::WorkMeter&) const noexcept {
    return 1.0;
  }
  double signed_distance(const Vector3d&, double, sc::geometry::WorkMeter&) const noexcept { return 1.0; }
  std::size_t memory_bytes() const noexcept { return 0; }
};
static_assert(sc::check_obstacle_kind<MinimalKind>::value);

TEST(ObstacleField, FewerKindsAndAMinimalKind) {
  using SpheresOnly = sc::BasicObstacleField<ob::KindList<ob::SphereGeometry>>;
  SpheresOnly f;
  EXPECT_FALSE(f.build({sphere(Vector3d(3, 0, 0), 1.0)}, sc::ObstacleFieldOptions{}));
  EXPECT_FALSE(f.state_valid(make_state(Vector3d(2, 0, 0))));
  EXPECT_TRUE(f.edge_valid(make_state(Vector3d(-3, 0, 0)), make_state(Vector3d(-3, 2, 0)), 1.0));
  const sc::ProblemError e = f.build({sphere(Vector3d(3, 0, 0), 1.0), box(Vector3d::Zero(), Vector3d::Ones())},
                                     sc::ObstacleFieldOptions{});
  EXPECT_EQ(e.field, "obstacles[1].box");
  EXPECT_EQ(f.num_obstacles(), 0u);
  const sc::SpacecraftModel<SpheresOnly> model(sc::SpacecraftParams{}, f);
  EXPECT_TRUE(model.is_valid(make_state(Vector3d::Zero())));
  using WithMinimal = sc::BasicObstacleField<ob::KindList<ob::SphereGeometry, MinimalKind>>;
  WithMinimal g;
  EXPECT_FALSE(g.build({sphere(Vector3d(3, 0, 0), 1.0)}, sc::ObstacleFieldOptions{}));
  EXPECT_TRUE(g.state_valid(make_state(Vector3d::Zero())));
}

// Const calls from several threads give the same answers as one thread.
TEST(ObstacleField, ConcurrentConstCallsAgree) {
  const ObstacleField f = make_field({sphere(Vector3d(3, 0, 0), 1.0), box(Vector3d(0, 3, 0), Vector3d(1, 2, 1), about(Vector3d::UnitZ(), 30)),
                                      cylinder(Vector3d(0, 0, 3), 0.5, 2.0, about(Vector3d::UnitY(), 40)),
                                      mesh(uv_sphere(8), Vector3d(-3, 0, 0), about(Vector3d::UnitZ(), 10), 1.5)},
                                     0.1, Vector3d::Ones(), true);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> from, to;
  for (int k = 0; k < 2000; ++k) {
    const Vector3d p(4 * u(rng), 4 * u(rng), 4 * u(rng)), v(u(rng), u(rng), u(rng));
    from.push_back(make_state(p, v, about(Vector3d::UnitZ(), 180 * u(rng))));
    to.push_back(make_state(p + 2 * v, v, about(Vector3d::UnitY(), 180 * u(rng))));
  }
  std::vector<char> expected(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) expected[k] = f.edge_valid(from[k], to[k], 2.0);
  std::vector<char> got_a(from.size()), got_b(from.size());
  auto run = [&](std::vector<char>& out) {
    const ObstacleField copy = f;  // a copy shares the obstacles
    for (std::size_t k = 0; k < from.size(); ++k) out[k] = copy.edge_valid(from[k], to[k], 2.0);
  };
  std::thread ta(run, std::ref(got_a)), tb(run, std::ref(got_b));
  ta.join();
  tb.join();
  EXPECT_EQ(got_a, expected);
  EXPECT_EQ(got_b, expected);
}

}  // namespace
