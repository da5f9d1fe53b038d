#pragma once
//! @file params.hpp
//! Planner parameters. Capacities are fixed here, before planning: `Planner::set_params()`
//! reserves all of the search memory from them, and `plan()` never allocates. Reserved memory
//! that a plan does not reach is never touched, so what a plan costs in resident memory grows
//! with the nodes it stores, not with `max_nodes` (see `Planner::prefault()` for the opposite).

#include <cstdint>

#include "sbmpo/config.hpp"

namespace sbmpo {

//! Largest number of state dimensions the implicit grid can key on.
inline constexpr int kMaxGridDims = 16;
//! Largest number of segments an analytic connection (Connector) or a warm start may hold.
inline constexpr int kMaxConnectSegments = 512;
//! Improvements of the incumbent recorded in Result::improvements (the first ones, then the last).
inline constexpr int kMaxImprovements = 64;

struct Params {
  double step_s = 1.0;              //!< planning step: each edge holds one control for step_s seconds
  int samples_per_expansion = 16;   //!< controls sampled per expanded vertex (steps 2-5)
  std::uint64_t seed = 1;           //!< sampler seed; the same seed gives a bit-identical plan

  int max_iterations = 100000;      //!< vertices expanded at most (stop: IterationLimit)
  int max_nodes = 1000000;          //!< vertices stored at most; also the memory capacity (stop: NodeLimit)
  //! Wall-clock budget for plan(), s; <= 0 means none (stop: TimeLimit). Checked before every
  //! expansion, so a plan overruns it by at most one expansion.
  double time_budget_s = 0.0;

  //! f = g + w h for the first solution. w > 1 is weighted A*: faster, and the first solution
  //! costs at most w times the optimum over the sampled graph (for an admissible heuristic).
  double heuristic_weight = 1.0;
  //! Anytime schedule (anytime repairing A*): after each improvement the weight moves halfway
  //! to final_weight (w <- final + (w - final) / 2) and the open list is re-keyed. Values above
  //! heuristic_weight are treated as heuristic_weight (no schedule).
  double final_weight = 1.0;
  //! Stop when a generated (not yet selected) vertex is in the goal. false: only a selected
  //! vertex counts, as in A* and step 1 of the paper: with an admissible heuristic and w = 1 the
  //! solution is then optimal over the sampled graph; generation-time checking finds it sooner
  //! but may return a costlier one first.
  bool goal_check_on_generation = false;

  //! Anytime improvement after the first solution, in expansions: keep searching for cheaper
  //! solutions for up to this many more expansions (0: return the first solution). The search
  //! also stops early once no cheaper solution can remain (an exhausted open list, or w = 1 and
  //! the best f reaching the incumbent's cost).
  int improve_iterations = 0;
  //! Stop improving once the incumbent costs at most (1 + improve_gap) times h(start): for an
  //! admissible heuristic h(start) is a lower bound on every solution's cost
  //! (Result::cost_lower_bound), so the incumbent is then within that factor of the optimum.
  //! 0: no such stop.
  double improve_gap = 0.0;
  //! After each improvement, start the search over from the root with the lower weight (the
  //! incumbent prunes it), instead of re-keying the open list and going on: restarting
  //! weighted A* (Richter, Thayer and Ruml, ICAPS 2010), which finds better solutions sooner on
  //! large graphs because the cells the greedy first search filled are freed.
  bool restart_on_improvement = true;
  //! Keep improving until time_budget_s instead of for improve_iterations (the result then
  //! depends on the machine's speed; the default, false, keeps plans a function of the seed).
  bool improve_until_time_budget = false;

  //! Analytic expansion: try the Connector on every connect_every-th selected vertex
  //! (0 = never). Only used when the planner has a Connector other than NoConnector.
  int connect_every = 1;

  //! The implicit grid: number of keyed state dimensions, their indices and their resolutions
  //! (cell size in the units of that state component).
  int grid_dims = 0;
  int grid_index[kMaxGridDims] = {};
  double grid_resolution[kMaxGridDims] = {};

  //! Set up grid dimension `slot` to key on state component `state_index` with cell size `res`.
  Params& grid(int slot, int state_index, double res) noexcept {
    if (slot >= 0 && slot < kMaxGridDims) {
      grid_index[slot] = state_index;
      grid_resolution[slot] = res;
      if (slot + 1 > grid_dims) grid_dims = slot + 1;
    }
    return *this;
  }
};

}  // namespace sbmpo
