//! @file plan_hashes.cpp
//! Prints one line per plan: its name, status, cost (as the exact bits), and a 64-bit FNV-1a hash
//! of every state, control and time. CI builds this program twice, with the default flags and
//! with -march=native, and requires the two outputs to be identical: the floating-point
//! contract (sbmpo/config.hpp, -ffp-contract=off on the exported target) holds.
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace {

std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 0x100000001B3ull;
  }
  return h;
}

template <class R>
void print(const char* name, const R& r) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const auto& x : r.states) h = fnv(h, x.data(), sizeof(double) * static_cast<std::size_t>(x.size()));
  for (const auto& u : r.controls) h = fnv(h, u.data(), sizeof(double) * static_cast<std::size_t>(u.size()));
  for (double t : r.times_s) h = fnv(h, &t, sizeof t);
  std::uint64_t cost_bits = 0;
  std::memcpy(&cost_bits, &r.cost, sizeof cost_bits);
  std::printf("%-28s %-16s cost=%016" PRIx64 " nodes=%lld hash=%016" PRIx64 "\n", name,
              sbmpo::to_string(r.status), cost_bits, static_cast<long long>(r.nodes), h);
}

}  // namespace

int main() {
  namespace sc = sbmpo::spacecraft;
  using namespace sbmpo::models;
  {
    const Table1Scenario t1;
    using Sampler = sbmpo::UniformBoxSampler<Unicycle::Control>;
    sbmpo::Planner<Unicycle::State, Unicycle::Control, Unicycle, PlanarDistanceHeuristic,
                   PlanarDiscGoal, PlanarPathLength, Sampler>
        planner(t1.model,
                PlanarDistanceHeuristic{t1.goal.goal_x_m, t1.goal.goal_y_m, t1.goal.goal_radius_m},
                PlanarPathLength{},
                Sampler(Unicycle::Control(0.0, -t1.w_max_radps),
                        Unicycle::Control(t1.v_max_mps, t1.w_max_radps)),
                t1.params());
    print("table1_unicycle", planner.plan(t1.start, t1.goal));
  }
  const struct {
    const char* name;
    sc::Objective objective;
    bool connect;
    int guided;
  } cases[] = {
      {"a_min_distance_connect", sc::Objective::MinDistance, true, 0},
      {"a_min_distance_search", sc::Objective::MinDistance, false, 6},
      {"a_min_time_connect", sc::Objective::MinTime, true, 0},
      {"a_min_time_search", sc::Objective::MinTime, false, 6},
      {"a_min_fuel_search", sc::Objective::MinFuel, false, 6},
  };
  for (const auto& c : cases) {
    sc::RendezvousSettings s;
    s.objective = c.objective;
    s.analytic_connection = c.connect;
    s.guided_samples = c.guided;
    s.samples_per_expansion = 12;
    s.corner_samples = 4;
    s.heuristic_weight = 2.0;
    s.max_iterations = 20000;
    s.time_budget_s = 0.0;  // stop by limits only: the plan must not depend on the clock
    sc::RendezvousPlanner<> planner;
    if (planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s) !=
        sbmpo::Status::Ok)
      return 1;
    print(c.name, planner.plan(sc::paper_start_state()));
  }
  return 0;
}
