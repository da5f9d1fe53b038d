#pragma once
//! @file run.hpp
//! The one call from the CLI into the planner: `run_plan(scenario, progress)`. Everything the
//! CLI knows about sbmpo::Planner and the spacecraft headers is behind this function, so the
//! lead's facade (include/sbmpo/spacecraft/rendezvous.hpp) can replace its body alone.

#include <cstdint>
#include <functional>
#include <string>

#include "output.hpp"
#include "scenario.hpp"

namespace sbmpo::cli {

//! A snapshot of the search, passed to the progress callback.
struct ProgressInfo {
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  double best_heuristic = 0.0;  //!< lowest h seen so far, in the objective's units
  double elapsed_s = 0.0;
};
using ProgressFn = std::function<void(const ProgressInfo&)>;

struct PlanOutcome {
  bool solved = false;
  //! The planner's status name (sbmpo::to_string): solved, iteration_limit, node_limit,
  //! time_limit, open_list_exhausted, invalid_parameters, invalid_start.
  std::string status;
  //! True when the planner rejected the input (invalid_start, invalid_parameters): the CLI
  //! reports `error_key_path: error_message` and exits 2.
  bool invalid_input = false;
  std::string error_key_path;
  std::string error_message;
  Trajectory trajectory;  //!< the solution, or the best partial path
  double cost = 0.0;      //!< in the objective's units (s, m or m/s)
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  double planning_time_s = 0.0;
};

//! Parse options with the FCL start/goal-against-mesh check wired in.
ParseOptions parse_options();

//! Plan `scenario`. Thread-safe: each call builds its own planner. Never throws on a valid
//! Scenario except std::bad_alloc (the node pool is sized by planner.max_nodes).
PlanOutcome run_plan(const Scenario& scenario, const ProgressFn& progress = {});

//! Replay the controls of `t` from its first state through the same spacecraft model the
//! planner uses, and return the largest position (m) and velocity (m/s) deviation from the
//! stored states. Used by the round-trip tests.
void replay_deviation(const Scenario& scenario, const Trajectory& t, double* max_position_m,
                      double* max_velocity_mps);

}  // namespace sbmpo::cli
