// Nothing on the planning path allocates: global operator new and malloc/calloc/realloc are
// replaced in this binary and counted while the checks run, for every obstacle kind (none,
// spheres, boxes, cylinders, meshes, all together): the field's state and edge checks, the
// model's propagate, and whole RendezvousPlanner<ObstacleField>::plan() calls for every objective
// with the analytic connection on and off. When something does allocate, the first call site is
// printed (backtrace), so a failure names the culprit.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <execinfo.h>
#include <new>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/constraints.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/problem_planner.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
thread_local bool t_in_hook = false;
void* g_site[32];
int g_site_depth = 0;

void note_allocation() noexcept {
  if (!g_counting.load(std::memory_order_relaxed) || t_in_hook) return;
  if (g_allocations.fetch_add(1) == 0) {
    t_in_hook = true;
    g_site_depth = backtrace(g_site, 32);
    t_in_hook = false;
  }
}

void print_first_site() {
  if (g_site_depth == 0) return;
  std::printf("first allocation at:\n");
  backtrace_symbols_fd(g_site, g_site_depth, 1);
}
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note_allocation();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
#endif

void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  note_allocation();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(a), n ? n : 1) == 0) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

using namespace fixtures;

struct Counting {
  Counting() {
    g_allocations = 0;
    g_site_depth = 0;
    g_counting = true;
  }
  long stop() {
    g_counting = false;
    return g_allocations.load();
  }
};

// Obstacles of one kind (0-3), or all kinds (4), or none (5), around the paper's straight path.
std::vector<sc::Obstacle> clutter(int kind) {
  std::vector<sc::Obstacle> out;
  if (kind == 5) return out;
  std::mt19937 rng(17 + kind);
  const auto spheres = sc::paper_clutter(1);
  static const auto ball = uv_sphere(10);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const int k = kind == 4 ? static_cast<int>(i % 4) : kind;
    const Vector3d c = spheres[i].center_m;
    const double r = spheres[i].radius_m;
    const Quaterniond q = about(Vector3d(1, 2, 3), 25.0 * static_cast<double>(i));
    if (k == 0) out.push_back(sphere(c, r));
    if (k == 1) out.push_back(box(c, Vector3d(1.6 * r, 1.2 * r, 1.4 * r), q));
    if (k == 2) out.push_back(cylinder(c, r, 1.5 * r, q));
    if (k == 3) out.push_back(mesh(ball, c, q, r));
  }
  return out;
}
const char* clutter_name(int kind) {
  static const char* names[] = {"spheres", "boxes", "cylinders", "meshes", "all kinds", "no obstacles"};
  return names[kind];
}

TEST(NoAllocation, TheCounterSeesNewAndMalloc) {
  Counting c;
  auto* v = new std::vector<int>(100);
  void* p = std::malloc(64);
  const long n = c.stop();
  delete v;
  std::free(p);
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(n, 3);
#else
  EXPECT_GE(n, 2);
#endif
}

class NoAllocationKind : public ::testing::TestWithParam<int> {};

TEST_P(NoAllocationKind, StateAndEdgeChecksAndPropagate) {
  const int kind = GetParam();
  sc::ObstacleFieldOptions o;
  o.clearance_margin_m = 0.5;
  o.imminent_collision = true;
  sc::ObstacleField f;
  ASSERT_FALSE(f.build(clutter(kind), o));
  const sc::SpacecraftModel<sc::ObstacleField> model(sc::SpacecraftParams{}, f);
  // States along and around the path, tumbling, some inside obstacles.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.0, 1.0);
  const Vector3d start = sc::paper_start_state().segment<3>(sc::kPos);
  std::vector<sc::State> xs;
  std::vector<sc::Control> us;
  for (int k = 0; k < 3000; ++k) {
    const Vector3d p = s(rng) * start + 12.0 * Vector3d(u(rng), u(rng), u(rng));
    xs.push_back(make_state(p, 0.6 * Vector3d(u(rng), u(rng), u(rng)), Quaterniond(brute::rotation(brute::random_quaternion(rng))),
                            0.05 * Vector3d(u(rng), u(rng), u(rng))));
    sc::Control c;
    c << u(rng), u(rng), u(rng), 0.055 * u(rng), 0.055 * u(rng), 0.055 * u(rng);
    us.push_back(c);
  }
  std::vector<sc::State> next(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) next[k] = model.step(xs[k], us[k], 5.0);
  int valid = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) valid += f.edge_valid(xs[k], next[k], 5.0);  // warm up
  Counting c;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    valid += f.state_valid(xs[k]);
    valid += f.edge_valid(xs[k], next[k], 5.0);
    valid += f.edge_valid(xs[k], us[k], next[k], 5.0);
    valid += f.edge_collision_free(xs[k], us[k], next[k], 5.0);
    valid += f.doomed(xs[k]);
    sc::State out;
    valid += model.propagate(xs[k], us[k], 5.0, out);
    valid += model.propagate_connection(xs[k], us[k], 5.0, out);
    valid += model.is_valid(xs[k]);
  }
  const long n = c.stop();
  if (n) print_first_site();
  EXPECT_EQ(n, 0) << clutter_name(kind);
  EXPECT_GT(valid, 0);
  if (kind < 5) {
    EXPECT_LT(valid, 8 * static_cast<int>(xs.size()) * 98 / 100) << "some checks must fail: near paths ran";
  }
}

// A whole plan, for every objective, with the analytic connection on and off, twice (the
// first call and a reuse).
TEST_P(NoAllocationKind, WholePlans) {
  const int kind = GetParam();
  sc::Problem p;
  p.start = sc::paper_start_state();
  p.goal = sc::paper_goal(sc::standard_tolerance());
  p.obstacles = clutter(kind);
  for (sc::Objective obj : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    for (int variant = 0; variant < 3; ++variant) {
      const bool connect = variant != 1;
      p.planner = sc::RendezvousSettings{};
      p.planner.objective = obj;
      p.planner.analytic_connection = connect;
      // variant 2: the obstacle-aware heuristic on (its field is computed inside plan()).
      if (variant == 2) p.planner.obstacle_bound = true;
      p.planner.max_iterations = 1500;
      p.planner.max_nodes = 60000;
      sc::ObstacleField f;
      ASSERT_FALSE(sc::make_obstacle_field(p, f));
      sc::RendezvousPlanner<sc::ObstacleField> planner;
      ASSERT_FALSE(planner.configure(p, f));
      for (int round = 0; round < 2; ++round) {
        Counting c;
        const auto& r = planner.plan();
        const long n = c.stop();
        if (n) print_first_site();
        EXPECT_EQ(n, 0) << clutter_name(kind) << ", objective " << static_cast<int>(obj) << ", connection "
                        << connect << ", obstacle bound " << p.planner.obstacle_bound << ", round " << round;
        if (kind != 5 || !connect) {  // without obstacles the root connects straight to the goal
          EXPECT_GT(r.nodes + r.connect_attempts, 50) << "the plan must do real work";
        } else {
          EXPECT_TRUE(r.solved());
        }
      }
    }
  }
}

std::string param_name(const ::testing::TestParamInfo<int>& info) {
  static const char* names[] = {"spheres", "boxes", "cylinders", "meshes", "all", "none"};
  return names[info.param];
}
INSTANTIATE_TEST_SUITE_P(Obstacles, NoAllocationKind, ::testing::Values(0, 1, 2, 3, 4, 5), param_name);


// The approach checker (approach_constraints.hpp) composed with the obstacles, free space and
// HCW: every check, and whole plans, allocate nothing.
sc::ApproachRules approach_rules() {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * 3.14159265358979323846 / 180.0, 30.0};
  a.closing_speed = {true, 0.01, 0.03};
  a.keep_out = {true, Vector3d::Zero(), 20.0};
  a.plume = {true, 20.0, 30.0 * 3.14159265358979323846 / 180.0};
  a.passive_safety = {true, 1800.0};
  return a;
}

TEST(NoAllocationApproach, ChecksAndWholePlans) {
  using Env = sbmpo::AllOf<sc::ObstacleField, sc::ApproachConstraints>;
  for (double n : {0.0, 0.00113}) {
    sc::Problem p;
    p.start = sc::paper_start_state();
    p.start.segment<3>(sc::kPos) = Vector3d(40.0, -60.0, 10.0);
    p.goal = sc::paper_goal(sc::docking_tolerance());  // docked at the port, at the contact velocity
    p.goal.tolerance.attitude_rad = 0.035;
    p.goal.tolerance.angular_velocity_radps = 0.0087;
    p.goal.position_m = Vector3d(0.0, -2.0, 0.0);
    p.goal.velocity_mps = Vector3d(0.0, 0.02, 0.0);
    sc::Obstacle target = sphere(Vector3d::Zero(), 1.4);
    target.target_body = true;
    p.obstacles = clutter(0);  // the paper's spheres, and the target's body
    for (auto& o : p.obstacles) std::get<sc::obstacles::Sphere>(o.shape).center_m += Vector3d(0.0, 0.0, 80.0);
    p.obstacles.push_back(target);
    p.approach = approach_rules();
    if (n > 0.0) {
      p.dynamics.model = sc::DynamicsChoice::Model::Hcw;
      p.dynamics.mean_motion_radps = n;
    }
    p.planner.max_iterations = 800;
    sc::ObstacleField f;
    ASSERT_FALSE(sc::make_obstacle_field(p, f));
    const sc::ApproachConstraints ap = sc::make_approach_constraints(p);
    const Env env(f, ap);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<sc::State> xs, next;
    std::vector<sc::Control> us;
    const sc::SpacecraftModel<Env> model(sc::SpacecraftParams{}, env);
    for (int k = 0; k < 2000; ++k) {
      const Vector3d r = Vector3d(0.0, -2.0, 0.0) + 45.0 * Vector3d(u(rng), u(rng), u(rng));
      xs.push_back(make_state(r, 0.3 * Vector3d(u(rng), u(rng), u(rng)),
                              Quaterniond(brute::rotation(brute::random_quaternion(rng))), Vector3d::Zero()));
      sc::Control c;
      c << u(rng), u(rng), u(rng), 0.0, 0.0, 0.0;
      us.push_back(c);
      next.push_back(model.step(xs.back(), c, 5.0));
    }
    int valid = 0;
    Counting c;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      valid += env.state_valid(xs[k]);
      valid += env.edge_valid(xs[k], us[k], next[k], 5.0);
      valid += env.edge_collision_free(xs[k], us[k], next[k], 5.0);
      valid += ap.passively_safe(xs[k].segment<3>(sc::kPos), xs[k].segment<3>(sc::kVel));
      sc::State out;
      valid += model.propagate_connection(xs[k], us[k], 5.0, out);
    }
    long na = c.stop();
    if (na) print_first_site();
    EXPECT_EQ(na, 0) << "n = " << n;
    EXPECT_GT(valid, 0);
    EXPECT_LT(valid, 5 * static_cast<int>(xs.size())) << "some checks must fail";

    // With the guided connection (it solves from the root) and without it (the search alone).
    for (bool connect : {true, false}) {
      p.planner.analytic_connection = connect;
      sc::ProblemPlanner<Env> planner;
      ASSERT_FALSE(planner.configure(p, env));
      for (int round = 0; round < 2; ++round) {
        Counting c2;
        const auto& r = planner.plan();
        na = c2.stop();
        if (na) print_first_site();
        EXPECT_EQ(na, 0) << "n = " << n << ", connection " << connect << ", round " << round;
        if (connect) {
          EXPECT_TRUE(r.solved()) << "n = " << n;
        } else {
          EXPECT_GT(r.nodes, 50) << "the search must do real work";
        }
      }
    }
  }
}

}  // namespace
