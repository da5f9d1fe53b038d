// Microbenchmarks of the obstacle checks (ObstacleField, include/sbmpo/spacecraft/constraints/),
// with FCL as the reference for the cost of one contact test, and whole rendezvous plans:
//  - BM_EdgeCheckSpheres/N: one 4 s edge along the paper's approach corridor against N spheres;
//  - BM_EdgeCheckKind/k: the same edges against 7 obstacles of kind k (0 sphere, 1 box,
//    2 cylinder, 3 mesh of 1 800 triangles);
//  - BM_WorstCaseEdge/k: an edge that slides along a large obstacle of kind k just outside the
//    margin, so that its check runs into the work cap (ObstacleFieldOptions::max_work_per_query)
//    and is rejected: the worst-case time of one edge check (the counter says it hit the cap);
//  - BM_PoseField/k and BM_PoseFcl/k: one pose against one obstacle, the field's certificate
//    against fcl::collide on the same geometry;
//  - BM_PlanScenarioA/B: one plan of each shipped scenario through the RendezvousPlanner facade.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "rendezvous_problem.hpp"
#include "sbmpo/spacecraft/constraints/fcl_reference.hpp"

namespace {

namespace ob = bench::sc::obstacles;
using Eigen::Vector3d;
using Eigen::Vector4d;

// Edges of one 4 s step along the paper's approach corridor, at up to 0.5 m/s, tumbling.
std::vector<std::pair<bench::sc::State, bench::sc::State>> corridor_edges(std::size_t n) {
  using namespace bench;
  const sc::SpacecraftModel<> model;
  sbmpo::Rng rng(11);
  const Vector3d from = paper_start().segment<3>(sc::kPos);
  std::vector<std::pair<sc::State, sc::State>> out;
  while (out.size() < n) {
    sc::State x = sc::State::Zero();
    x.segment<3>(sc::kPos) = rng.uniform01() * from + Vector3d(rng.uniform01(), rng.uniform01(), rng.uniform01()) * 10.0;
    x.segment<3>(sc::kVel) = -0.5 * rng.uniform01() * from.normalized();
    x.segment<4>(sc::kQuat) = sc::quat_normalized(
        sc::Quat(rng.uniform01(), rng.uniform01() - 0.5, rng.uniform01() - 0.5, rng.uniform01() - 0.5));
    x.segment<3>(sc::kOmega) << 0.01, -0.02, 0.005;
    sc::Control u;
    u << 1.0, -0.3, 0.2, 0.05, 0.0, -0.05;
    out.emplace_back(x, model.step(x, u, 4.0, 1));
  }
  return out;
}

std::shared_ptr<bench::sc::TriangleMesh> uv_sphere(int n) {
  auto m = std::make_shared<bench::sc::TriangleMesh>();
  const double pi = 3.14159265358979323846;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j)
      m->vertices.emplace_back(std::sin(pi * i / n) * std::cos(pi * j / n), std::sin(pi * i / n) * std::sin(pi * j / n),
                               std::cos(pi * i / n));
  const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(i * 2 * n + (j % (2 * n))); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      m->triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m->triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// An obstacle of kind `kind` with "radius" r at c.
bench::sc::Obstacle obstacle(int kind, const Vector3d& c, double r) {
  static const auto ball = uv_sphere(30);  // 1 800 triangles
  const Vector4d q(0.9238795, 0.0, 0.3826834, 0.0);
  switch (kind) {
    case 0: return {ob::Sphere{c, r}, false};
    case 1: return {ob::Box{c, Vector3d(1.6 * r, 1.2 * r, 1.4 * r), q}, false};
    case 2: return {ob::Cylinder{c, r, 1.5 * r, q}, false};
    default: {
      ob::Mesh m;
      m.triangles = ball;
      m.position_m = c;
      m.attitude = q;
      m.scale = r;
      return {m, false};
    }
  }
}

bench::Env field_of(const std::vector<bench::sc::Obstacle>& obs, double margin = 0.5) {
  bench::sc::ObstacleFieldOptions o;
  o.clearance_margin_m = margin;
  o.imminent_collision = true;
  bench::Env f;
  (void)f.build(obs, o);
  return f;
}

void BM_EdgeCheckSpheres(benchmark::State& state) {
  using namespace bench;
  Rendezvous s = scenario_b();
  s.spheres = corridor_spheres(static_cast<int>(state.range(0)), 5, paper_start().segment<3>(sc::kPos),
                               Vector3d::Zero(), 15.0, 3.0, 8.0);
  const Env env = environment_for(s);
  const auto edges = corridor_edges(1024);
  std::size_t i = 0;
  std::int64_t valid = 0;
  for (auto _ : state) {
    const auto& e = edges[i & 1023];
    const bool ok = env.edge_valid(e.first, e.second, 4.0);
    valid += ok ? 1 : 0;
    benchmark::DoNotOptimize(ok);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["valid_frac"] =
      benchmark::Counter(static_cast<double>(valid) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_EdgeCheckSpheres)->Arg(1)->Arg(7)->Arg(50);

void BM_EdgeCheckKind(benchmark::State& state) {
  using namespace bench;
  const int kind = static_cast<int>(state.range(0));
  std::vector<sc::Obstacle> obs;
  for (const auto& b : sc::paper_clutter(1)) obs.push_back(obstacle(kind, b.center_m, b.radius_m));
  const Env env = field_of(obs);
  const auto edges = corridor_edges(1024);
  std::size_t i = 0;
  std::int64_t valid = 0;
  for (auto _ : state) {
    const auto& e = edges[i & 1023];
    const bool ok = env.edge_valid(e.first, e.second, 4.0);
    valid += ok ? 1 : 0;
    benchmark::DoNotOptimize(ok);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["valid_frac"] =
      benchmark::Counter(static_cast<double>(valid) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_EdgeCheckKind)->DenseRange(0, 3);

// Slide along a large obstacle 2 cm outside the margin (200 m past boxes, cylinders and a mesh
// plane, 2000 m past a sphere of 10^6 m): 10^4-10^5 certified poses would be needed, the cap
// stops the check. The time is the worst case of one edge check.
void BM_WorstCaseEdge(benchmark::State& state) {
  using namespace bench;
  const int kind = static_cast<int>(state.range(0));
  const double R = 1000.0, margin = 0.5, y = 0.5 + margin + 0.02;
  sc::Obstacle o;
  if (kind == 0) o = {ob::Sphere{Vector3d(0, -1000 * R, 0), 1000 * R}, false};  // nearly flat: a long graze
  if (kind == 1) o = {ob::Box{Vector3d(0, -R, 0), Vector3d(4 * R, 2 * R, 4 * R), Vector4d(1, 0, 0, 0)}, false};
  if (kind == 2) o = {ob::Cylinder{Vector3d(0, -R, 0), R, 4 * R, Vector4d(0.7071068, 0, 0.7071068, 0)}, false};
  if (kind == 3) {
    auto tri = std::make_shared<sc::TriangleMesh>();  // a 4 km square (two triangles) at y = 0
    tri->vertices = {Vector3d(-2 * R, 0, -2 * R), Vector3d(2 * R, 0, -2 * R), Vector3d(2 * R, 0, 2 * R), Vector3d(-2 * R, 0, 2 * R)};
    tri->triangles = {{0u, 1u, 2u}, {0u, 2u, 3u}};
    ob::Mesh m;
    m.triangles = tri;
    o = {m, false};
  }
  const Env env = field_of({o}, margin);
  sc::State a = sc::State::Zero(), b = sc::State::Zero();
  a[sc::kQuat] = b[sc::kQuat] = 1.0;
  const double half_len = kind == 0 ? 1000.0 : 100.0;
  a.segment<3>(sc::kPos) << -half_len, y, 0.0;
  b.segment<3>(sc::kPos) << half_len, y, 0.0;
  a[sc::kVel] = b[sc::kVel] = 2.0 * half_len / 5.0;
  env.reset_stats();
  std::int64_t valid = 0;
  for (auto _ : state) {
    const bool ok = env.edge_valid(a, b, 5.0);
    valid += ok ? 1 : 0;
    benchmark::DoNotOptimize(ok);
  }
  state.counters["valid_frac"] = benchmark::Counter(static_cast<double>(valid) / static_cast<double>(state.iterations()));
  state.counters["cap_hits_frac"] = benchmark::Counter(static_cast<double>(env.stats().work_limit_rejections) /
                                                       static_cast<double>(state.iterations()));
}
BENCHMARK(BM_WorstCaseEdge)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// One pose near one obstacle: the field's clearance certificate and FCL's collide.
std::vector<bench::sc::State> near_poses(std::size_t n) {
  sbmpo::Rng rng(3);
  std::vector<bench::sc::State> out;
  for (std::size_t i = 0; i < n; ++i) {
    bench::sc::State x = bench::sc::State::Zero();
    x.segment<3>(0) = 3.0 * Vector3d(rng.uniform01() - 0.5, rng.uniform01() - 0.5, rng.uniform01() - 0.5);
    x.segment<4>(6) = bench::sc::quat_normalized(
        bench::sc::Quat(rng.uniform01(), rng.uniform01() - 0.5, rng.uniform01() - 0.5, rng.uniform01() - 0.5));
    out.push_back(x);
  }
  return out;
}

void BM_PoseField(benchmark::State& state) {
  const bench::Env env = field_of({obstacle(static_cast<int>(state.range(0)), Vector3d::Zero(), 0.8)}, 0.0);
  const auto xs = near_poses(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(env.clearance(xs[i++ & 1023], 0));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoseField)->DenseRange(0, 3);

void BM_PoseFcl(benchmark::State& state) {
  namespace fr = bench::sc::fcl_reference;
  const fr::FclObstacle ref = fr::make(obstacle(static_cast<int>(state.range(0)), Vector3d::Zero(), 0.8).shape);
  const auto xs = near_poses(1024);
  std::vector<bench::sc::geometry::Pose> poses;
  for (const auto& x : xs)
    poses.push_back({x.segment<3>(0), Eigen::Quaterniond(x[6], x[7], x[8], x[9]).toRotationMatrix()});
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fr::collide(ref, Vector3d::Ones(), poses[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoseFcl)->DenseRange(0, 3);

void run_plan(benchmark::State& state, const bench::Rendezvous& s) {
  bench::SbmpoRendezvous planner(s);
  if (!planner.ok()) {
    state.SkipWithError("invalid settings");
    return;
  }
  bench::SbmpoRun r;
  for (auto _ : state) {
    r = planner.plan();
    if (!r.solved) state.SkipWithError("not solved");
  }
  state.counters["cost"] = r.cost;
  state.counters["path_m"] = r.path_length_m;
  state.counters["nodes"] = static_cast<double>(r.nodes);
}

void BM_PlanScenarioA(benchmark::State& state) { run_plan(state, bench::scenario_a()); }
BENCHMARK(BM_PlanScenarioA)->Unit(benchmark::kMillisecond);

void BM_PlanScenarioB(benchmark::State& state) { run_plan(state, bench::scenario_b()); }
BENCHMARK(BM_PlanScenarioB)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
