// Microbenchmarks of the spacecraft pieces: one RK4 step of eq. (2), each heuristic, and the
// node-generation throughput of the planner's inner loop (sample + propagate + grid lookup +
// heap push), reported as items/s.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "sbmpo/sbmpo.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace {

namespace sc = sbmpo::spacecraft;

// Tumbling states near the paper's start: positions within 200 m, speeds up to 0.5 m/s, random
// attitudes, rates up to 0.05 rad/s.
std::vector<sc::State> sample_states(std::size_t n, std::uint64_t seed) {
  sbmpo::Rng rng(seed);
  auto u = [&](double a) { return a * (2.0 * rng.uniform01() - 1.0); };
  std::vector<sc::State> out(n);
  for (auto& x : out) {
    for (int i = 0; i < 3; ++i) x[sc::kPos + i] = u(200.0);
    for (int i = 0; i < 3; ++i) x[sc::kVel + i] = u(0.3);
    sc::Quat q(u(1.0), u(1.0), u(1.0), u(1.0));
    x.segment<4>(sc::kQuat) = sc::quat_normalized(q);
    for (int i = 0; i < 3; ++i) x[sc::kOmega + i] = u(0.03);
  }
  return out;
}

sc::Control full_control() {
  sc::Control c;
  c << 1.0, -1.0, 0.5, 0.055, -0.02, 0.03;
  return c;
}

void BM_Rk4Step(benchmark::State& state) {
  const sc::SpacecraftModel<> model;
  const auto xs = sample_states(1024, 1);
  const sc::Control u = full_control();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.step(xs[i & 1023], u, 2.0, 1));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Rk4Step);

template <class H>
void run_heuristic(benchmark::State& state, const H& h) {
  const auto xs = sample_states(1024, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(h(xs[i & 1023]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_HeuristicMinTimePerAxis(benchmark::State& state) {
  run_heuristic(state, sc::MinTimeHeuristic(sc::SpacecraftParams{}, sc::GoalRegion{}));
}
BENCHMARK(BM_HeuristicMinTimePerAxis);

void BM_HeuristicMinTimeGeodesic(benchmark::State& state) {
  sc::MinTimeOptions o;
  o.attitude = sc::AttitudeBound::Geodesic;
  run_heuristic(state, sc::MinTimeHeuristic(sc::SpacecraftParams{}, sc::GoalRegion{}, o));
}
BENCHMARK(BM_HeuristicMinTimeGeodesic);

void BM_HeuristicMinTimeTranslationOnly(benchmark::State& state) {
  sc::MinTimeOptions o;
  o.attitude = sc::AttitudeBound::None;
  run_heuristic(state, sc::MinTimeHeuristic(sc::SpacecraftParams{}, sc::GoalRegion{}, o));
}
BENCHMARK(BM_HeuristicMinTimeTranslationOnly);

void BM_HeuristicMinDistance(benchmark::State& state) {
  run_heuristic(state, sc::MinDistanceHeuristic(sc::SpacecraftParams{}, sc::GoalRegion{}));
}
BENCHMARK(BM_HeuristicMinDistance);

void BM_HeuristicMinFuel(benchmark::State& state) {
  run_heuristic(state, sc::MinFuelL2Heuristic(sc::GoalRegion{}));
}
BENCHMARK(BM_HeuristicMinFuel);

// The planner's steps 2-4 for one child, without obstacles: sample a control (the facade's
// corners+uniform sampler), integrate one 4 s RK4 step, compute the edge cost and heuristic,
// look the cell up in the 13-D implicit grid, store it and push it on the open list. The grid
// and heap are cleared in O(1) when full. Target: >= 3 million items/s per core.
// range(0) is the capacity (nodes stored before the O(1) clear): 2^14 keeps grid, heap and pool
// in cache; 2^20 is a realistic search size, where the random grid probes miss the cache.
void BM_NodeGeneration(benchmark::State& state) {
  const std::size_t kCap = static_cast<std::size_t>(state.range(0));
  const sc::SpacecraftParams craft;
  const sc::SpacecraftModel<> model(craft);
  sc::RendezvousSampler sampler(craft, sc::SamplerOptions{});
  sampler.reset(1);
  const sc::MinTimeHeuristic h(craft, sc::GoalRegion{});
  const sbmpo::ElapsedTimeCost cost;
  int index[13];
  double res[13];
  for (int j = 0; j < 13; ++j) index[j] = j;
  for (int j = 0; j < 3; ++j) res[j] = 2.0, res[3 + j] = 0.1, res[10 + j] = 0.035;
  for (int j = 6; j < 10; ++j) res[j] = 0.17;
  sbmpo::ImplicitGrid grid;
  sbmpo::OpenList open;
  if (!grid.configure(13, index, res) || !grid.reserve(kCap) || !open.reserve(kCap)) std::abort();
  const auto parents = sample_states(4096, 3);
  std::vector<sc::State> pool(kCap);  // the stored children, as the planner's node pool
  const auto key_of = [&](std::uint32_t id) noexcept { return grid.key(pool[id]); };
  sc::Control u;
  sc::State next;
  std::uint32_t count = 0;
  std::int64_t dropped = 0;
  for (auto _ : state) {
    if (count == kCap) {
      grid.clear();
      open.clear();
      count = 0;
    }
    const sc::State& x = parents[count & 4095u];
    double dt = 4.0;
    sampler(x, count, static_cast<int>(count % 24), 24, u, dt);
    if (!model.propagate(x, u, 4.0, next)) continue;
    const double g = cost(x, u, next, 4.0);
    const sbmpo::CellKey key = grid.key(next);
    const std::size_t slot = grid.probe(key, key_of);
    if (grid.occupant(slot) != sbmpo::ImplicitGrid::kNone) ++dropped;
    pool[count] = next;
    benchmark::DoNotOptimize(grid.set(slot, key, count, key_of));
    const double hv = h(next);
    open.push({g + hv, hv, count});
    ++count;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["occupied_frac"] =
      benchmark::Counter(static_cast<double>(dropped) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_NodeGeneration)->Arg(1 << 14)->Arg(1 << 20);

}  // namespace

BENCHMARK_MAIN();
