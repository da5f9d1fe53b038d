#pragma once
//! @file params.hpp
//! Planner parameters. Capacities are fixed here, before planning: the planner allocates all of
//! its search memory from them once, in its constructor (or `reserve()`), and never in `plan()`.

#include <cstdint>

namespace sbmpo {

//! Largest number of state dimensions the implicit grid can key on.
inline constexpr int kMaxGridDims = 16;
//! Largest number of segments an analytic connection (Connector) may return.
inline constexpr int kMaxConnectSegments = 512;

struct Params {
  double step_s = 1.0;              //!< planning step: each edge holds one control for step_s seconds
  int samples_per_expansion = 16;   //!< controls sampled per expanded vertex (steps 2-5)
  std::uint64_t seed = 1;           //!< sampler seed; the same seed gives a bit-identical plan

  int max_iterations = 100000;      //!< vertices expanded at most (stop: IterationLimit)
  int max_nodes = 1000000;          //!< vertices stored at most; also the memory capacity (stop: NodeLimit)
  double time_budget_s = 0.0;       //!< wall-clock budget for plan(); <= 0 means none (stop: TimeLimit)

  double heuristic_weight = 1.0;    //!< f = g + w h. w > 1 is weighted A*: faster, cost within w x optimum
  bool goal_check_on_generation = false;  //!< also stop when a generated (not yet expanded) vertex is in the goal

  //! Analytic expansion: try the Connector on every connect_every-th selected vertex
  //! (0 = never). Only used when the planner has a Connector other than NoConnector.
  int connect_every = 1;
  //! After the first successful connection, keep expanding up to this many vertices for a
  //! cheaper one (stopping early once the open list's best f reaches the connection's cost).
  //! 0 = accept the first connection at once (Hybrid A* style).
  int connect_patience = 0;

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
