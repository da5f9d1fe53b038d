// Microbenchmarks of the obstacle checks and of whole rendezvous plans: one edge check of the
// box spacecraft against 1, 7 and 50 spheres (FclEnvironment::edge_valid), and one plan of each
// shipped scenario through the RendezvousPlanner facade.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "rendezvous_problem.hpp"

namespace {

// Edges of one 4 s step along the paper's approach corridor, at up to 0.5 m/s, tumbling.
std::vector<std::pair<bench::sc::State, bench::sc::State>> corridor_edges(std::size_t n) {
  using namespace bench;
  const sc::SpacecraftModel<> model;
  sbmpo::Rng rng(11);
  const Eigen::Vector3d from = paper_start().segment<3>(sc::kPos);
  std::vector<std::pair<sc::State, sc::State>> out;
  while (out.size() < n) {
    sc::State x = sc::State::Zero();
    x.segment<3>(sc::kPos) = rng.uniform01() * from + Eigen::Vector3d(rng.uniform01(), rng.uniform01(), rng.uniform01()) * 10.0;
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

void BM_EdgeCheckSpheres(benchmark::State& state) {
  using namespace bench;
  Rendezvous s = scenario_b();
  s.spheres = corridor_spheres(static_cast<int>(state.range(0)), 5, paper_start().segment<3>(sc::kPos),
                               Eigen::Vector3d::Zero(), 15.0, 3.0, 8.0);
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
