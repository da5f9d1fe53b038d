// Microbenchmarks of the generic core: implicit-grid insert and lookup, open-list push and pop,
// and one whole plan of the Table 1 unicycle scenario.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "sbmpo/sbmpo.hpp"
#include "table1_problem.hpp"

namespace {

// States spread over a 13-D box, keyed on all 13 dimensions like the spacecraft planner.
constexpr int kDims = 13;
using Vec = std::array<double, kDims>;

std::vector<Vec> random_states(std::size_t n, std::uint64_t seed) {
  sbmpo::Rng rng(seed);
  std::vector<Vec> out(n);
  for (auto& v : out)
    for (double& c : v) c = 200.0 * rng.uniform01() - 100.0;
  return out;
}

sbmpo::ImplicitGrid make_grid(std::size_t cells) {
  int index[kDims];
  double res[kDims];
  for (int j = 0; j < kDims; ++j) {
    index[j] = j;
    res[j] = 0.5;
  }
  sbmpo::ImplicitGrid g;
  if (!g.configure(kDims, index, res) || !g.reserve(cells)) std::abort();  // a benchmark without its grid
  return g;
}

// One key computation plus one probe and insert (the planner's probe/set pair) of a new cell; the grid is cleared (O(1)) when full.
void BM_GridInsert(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const auto xs = random_states(n, 1);
  auto grid = make_grid(n);
  // The grid keeps no coordinates: on a hash match it recomputes the occupant's key from its state.
  const auto key_of = [&](std::uint32_t id) noexcept { return grid.key(xs[id]); };
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == n) {
      grid.clear();
      i = 0;
    }
    const sbmpo::CellKey k = grid.key(xs[i]);
    const std::size_t slot = grid.probe(k, key_of);
    benchmark::DoNotOptimize(grid.set(slot, k, static_cast<std::uint32_t>(i), key_of));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GridInsert)->Arg(1 << 12)->Arg(1 << 20);

// One key computation plus one lookup; half the queries hit an occupied cell, half miss.
void BM_GridLookup(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const auto stored = random_states(n, 2);
  const auto misses = random_states(n, 3);
  auto grid = make_grid(n);
  const auto key_of = [&](std::uint32_t id) noexcept { return grid.key(stored[id]); };
  for (std::size_t i = 0; i < n; ++i)
    benchmark::DoNotOptimize(grid.assign(grid.key(stored[i]), static_cast<std::uint32_t>(i), key_of));
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec& x = (i & 1) ? misses[i % n] : stored[i % n];
    benchmark::DoNotOptimize(grid.find(grid.key(x), key_of));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GridLookup)->Arg(1 << 12)->Arg(1 << 20);

// Push onto a heap holding about range(0) entries, then pop the minimum (one push + one pop per
// iteration, so the size stays constant).
void BM_HeapPushPop(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  sbmpo::OpenList open;
  if (!open.reserve(n + 1)) std::abort();
  sbmpo::Rng rng(4);
  for (std::size_t i = 0; i < n; ++i)
    open.push({1000.0 * rng.uniform01(), rng.uniform01(), static_cast<std::uint32_t>(i)});
  std::vector<double> keys(4096);
  for (double& k : keys) k = 1000.0 * rng.uniform01();
  std::size_t i = 0;
  for (auto _ : state) {
    // New entries land above the current minimum, like children in A* (f never decreases much).
    const double f = open.top().f + keys[i & 4095];
    open.push({f, 0.5, static_cast<std::uint32_t>(i)});
    benchmark::DoNotOptimize(open.pop());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeapPushPop)->Arg(1 << 10)->Arg(1 << 20);

// Push alone, into an initially empty heap, until it holds range(0) entries.
void BM_HeapPush(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  sbmpo::OpenList open;
  if (!open.reserve(n)) std::abort();
  sbmpo::Rng rng(5);
  std::vector<double> keys(n);
  for (double& k : keys) k = 1000.0 * rng.uniform01();
  for (auto _ : state) {
    state.PauseTiming();
    open.clear();
    state.ResumeTiming();
    for (std::size_t i = 0; i < n; ++i) open.push({keys[i], 0.0, static_cast<std::uint32_t>(i)});
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_HeapPush)->Arg(1 << 16);

// Pop alone, from a heap of range(0) entries down to empty.
void BM_HeapPop(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  sbmpo::OpenList open;
  if (!open.reserve(n)) std::abort();
  sbmpo::Rng rng(6);
  std::vector<double> keys(n);
  for (double& k : keys) k = 1000.0 * rng.uniform01();
  for (auto _ : state) {
    state.PauseTiming();
    open.clear();
    for (std::size_t i = 0; i < n; ++i) open.push({keys[i], 0.0, static_cast<std::uint32_t>(i)});
    state.ResumeTiming();
    while (!open.empty()) benchmark::DoNotOptimize(open.pop());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_HeapPop)->Arg(1 << 16);

// One whole plan of the Table 1 scenario (planner built once, outside the loop).
void BM_PlanUnicycleTable1(benchmark::State& state) {
  const sbmpo::models::Table1Scenario sc;
  auto planner = bench::make_table1_planner(sc, 7);
  double length = 0.0;
  std::int64_t nodes = 0;
  for (auto _ : state) {
    const auto& r = planner->plan(sc.start, sc.goal);
    if (!r.solved()) state.SkipWithError("Table 1 plan not solved");
    length = r.cost;
    nodes = r.nodes;
  }
  state.counters["path_m"] = length;
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_PlanUnicycleTable1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
