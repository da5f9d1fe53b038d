#pragma once
//! @file result.hpp
//! What `Planner::plan()` returns: a status code and the trajectory, never an exception.

#include <cstdint>
#include <vector>

namespace sbmpo {

enum class Status : std::uint8_t {
  Solved = 0,         //!< a vertex inside the goal was selected (or generated, if enabled)
  IterationLimit,     //!< max_iterations expansions without reaching the goal
  NodeLimit,          //!< the node pool (max_nodes) is full
  TimeLimit,          //!< the wall-clock budget ran out
  OpenListExhausted,  //!< every reachable cell was expanded without reaching the goal
  InvalidParameters,  //!< a parameter is out of range; see Result::invalid_parameter
  InvalidStart,       //!< the start state is not valid for the model, or not finite
};

//! Human-readable name of a status, e.g. "solved".
inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Solved: return "solved";
    case Status::IterationLimit: return "iteration_limit";
    case Status::NodeLimit: return "node_limit";
    case Status::TimeLimit: return "time_limit";
    case Status::OpenListExhausted: return "open_list_exhausted";
    case Status::InvalidParameters: return "invalid_parameters";
    case Status::InvalidStart: return "invalid_start";
  }
  return "unknown";
}

//! The planned trajectory. `states[i]` is the state at `times_s[i]`; `controls[i]` is held over
//! [times_s[i], times_s[i+1]), so `controls.size() == states.size() - 1`. Sampled edges last
//! one planning step; the last `connected_segments` edges (analytic connection) may differ. Replaying the controls
//! through the model's propagate() from states[0] reproduces `states` exactly: vertices keep their
//! continuous states, never a grid-cell centre.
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
  double cost = 0.0;             //!< accumulated cost g of the last vertex
  double final_heuristic = 0.0;  //!< h of the last vertex (0 at an exact goal)
  std::int64_t iterations = 0;   //!< vertices expanded
  std::int64_t nodes = 0;        //!< vertices generated and stored
  std::int64_t replacements = 0; //!< grid cells whose occupant was replaced by a cheaper vertex
  std::int64_t rejected = 0;     //!< generated edges rejected by the model (invalid)
  std::int64_t connect_attempts = 0;  //!< analytic connections tried (Connector)
  int connected_segments = 0;    //!< trailing edges that came from the analytic connection
  double planning_time_s = 0.0;  //!< wall-clock time spent in plan()

  bool solved() const noexcept { return status == Status::Solved; }
};

}  // namespace sbmpo
