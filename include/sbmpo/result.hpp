#pragma once
//! @file result.hpp
//! What `Planner::plan()` returns: a status code and the trajectory, never an exception.

#include <cstdint>
#include <vector>

namespace sbmpo {

enum class Status : std::uint8_t {
  Ok = 0,             //!< set_params(): the parameters are valid and the memory is reserved
  Solved,             //!< a solution was found (see Result::optimality_proven)
  IterationLimit,     //!< max_iterations expansions without reaching the goal
  NodeLimit,          //!< the node pool (max_nodes) is full
  TimeLimit,          //!< the wall-clock budget ran out
  OpenListExhausted,  //!< every reachable cell was expanded without reaching the goal
  Cancelled,          //!< the cancel flag was raised (Planner::set_cancel_flag)
  InvalidParameters,  //!< a parameter is out of range; see Result::invalid_parameter
  InvalidStart,       //!< the start state is not valid for the model, or not finite
  OutOfMemory,        //!< set_params() could not reserve the memory the capacities ask for
};

//! Human-readable name of a status, e.g. "solved".
inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::Solved: return "solved";
    case Status::IterationLimit: return "iteration_limit";
    case Status::NodeLimit: return "node_limit";
    case Status::TimeLimit: return "time_limit";
    case Status::OpenListExhausted: return "open_list_exhausted";
    case Status::Cancelled: return "cancelled";
    case Status::InvalidParameters: return "invalid_parameters";
    case Status::InvalidStart: return "invalid_start";
    case Status::OutOfMemory: return "out_of_memory";
  }
  return "unknown";
}

//! One improvement of the incumbent solution during a plan.
struct Improvement {
  double time_s;             //!< since plan() started
  double cost;               //!< the new incumbent's cost
  std::int64_t iterations;   //!< expansions so far
};

//! The planned trajectory. `states[i]` is the state at `times_s[i]`; `controls[i]` is held over
//! [times_s[i], times_s[i+1]), so `controls.size() == states.size() - 1`. Sampled edges last
//! one planning step (or the duration the sampler chose); the last `connected_segments` edges
//! (analytic connection or warm start) may differ. Replaying the controls through the model's
//! propagate() from states[0] reproduces `states` exactly: vertices keep their continuous
//! states, never a grid-cell centre.
//!
//! When the status is not Solved, the trajectory is the best partial path: the path to the vertex
//! with the lowest heuristic value seen.
template <class State, class Control>
struct Result {
  Status status = Status::InvalidParameters;
  const char* invalid_parameter = nullptr;  //!< names the offending parameter for InvalidParameters
  std::vector<State> states;
  std::vector<Control> controls;
  std::vector<double> times_s;
  double cost = 0.0;             //!< accumulated cost of the returned trajectory
  double final_heuristic = 0.0;  //!< h of the last state (0 at an exact goal)
  std::int64_t iterations = 0;   //!< vertices expanded
  std::int64_t nodes = 0;        //!< vertices generated and stored
  std::int64_t replacements = 0; //!< grid cells whose occupant was replaced by a cheaper vertex
  std::int64_t rejected = 0;     //!< generated edges rejected by the model (invalid)
  std::int64_t pruned = 0;       //!< vertices dropped because they could not beat the incumbent
  std::int64_t connect_attempts = 0;  //!< analytic connections tried (Connector)
  int connected_segments = 0;    //!< trailing edges from the analytic connection or warm start
  double planning_time_s = 0.0;  //!< wall-clock time spent in plan()
  double first_solution_time_s = -1.0;  //!< when the first solution was found (-1: none)
  std::int64_t first_solution_iterations = -1;
  //! The incumbent's history: the first solution, then each cheaper one (capped at
  //! kMaxImprovements entries; when more occur, the last entry is the latest).
  std::vector<Improvement> improvements;
  //! True when the search ended because nothing cheaper could remain (within the heuristic's
  //! admissibility and the sampled graph), not because a limit or the improvement budget ran out.
  bool optimality_proven = false;
  //! h(start): a lower bound on every solution's cost when the heuristic is admissible.
  double cost_lower_bound = 0.0;
  bool warm_started = false;     //!< the warm-start chain was valid, reached the goal and became the first incumbent
  int warm_start_vertices = 0;   //!< vertices the warm-start chain put in the graph

  bool solved() const noexcept { return status == Status::Solved; }
};

}  // namespace sbmpo
