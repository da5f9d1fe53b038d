#pragma once
//! @file output.hpp
//! What sbmpo-plan writes: the trajectory CSV, the JSON summary, the human summary, the scene
//! file for the plot script, and the atomic file writing they all go through.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace sbmpo::cli {

using StateVec = Eigen::Matrix<double, 13, 1>;   //!< layout of include/sbmpo/spacecraft/state.hpp
using ControlVec = Eigen::Matrix<double, 6, 1>;  //!< thrust_B [N], torque_B [N m]

//! A planned trajectory: states[i] at times_s[i], controls[i] held over [t_i, t_(i+1)).
//! controls.size() == states.size() - 1 (the CSV writes a zero control on the last row).
struct Trajectory {
  std::vector<double> times_s;
  std::vector<StateVec> states;
  std::vector<ControlVec> controls;
};

//! Figures of merit of a trajectory against the scenario's goal.
struct TrajectoryMetrics {
  double path_length_m = 0.0;     //!< sum of |r_(i+1) - r_i|
  double duration_s = 0.0;        //!< t_last - t_0
  double delta_v_mps = 0.0;       //!< sum of |u_i| / mass * dt_i (thrust only)
  double position_error_m = 0.0;  //!< |r_last - r_goal|
  double velocity_error_mps = 0.0;
  double attitude_error_deg = 0.0;  //!< rotation angle between q_last and q_goal
  double angular_velocity_error_deg_s = 0.0;
};

TrajectoryMetrics compute_metrics(const Trajectory& t, const Scenario& s);

//! What the summaries report besides the metrics.
struct SummaryInfo {
  std::string scenario_file;
  std::string name;
  std::string status;  //!< "solved", "iteration_limit", ...
  bool solved = false;
  std::string objective;
  double cost = 0.0;
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  double planning_time_s = 0.0;
  std::uint64_t seed = 0;
  std::size_t waypoints = 0;
  TrajectoryMetrics metrics;
};

//! The CSV header, exactly as the issue fixes it.
extern const char* const kTrajectoryHeader;

//! Write the trajectory CSV: the header, then one row per state with its control (zero on the
//! last row), every number with 17 significant digits so that a replay reproduces it exactly.
void write_trajectory_csv(std::ostream& os, const Trajectory& t);

//! Write the JSON summary (one object; see README for the fields).
void write_summary_json(std::ostream& os, const SummaryInfo& info);

//! The one-paragraph human summary printed on stdout.
std::string human_summary(const SummaryInfo& info);

//! Write the obstacles, start, goal and spacecraft as JSON for scripts/plot_trajectory.py.
void write_scene_json(std::ostream& os, const Scenario& s);

//! JSON string literal of `s`, quotes included, with control characters escaped.
std::string json_string(const std::string& s);

//! Round-trip text of a double: %.17g, and null for NaN/Inf (JSON has no such numbers).
std::string json_number(double v);

//! An output that could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Write `path` atomically: `fill` writes the content to a stream, which goes to a temporary
//! `path.tmp.XXXXXX` in the same directory; it is fsync'ed and renamed over `path`. On any
//! failure the temporary is removed, `path` is left untouched, and OutputError is thrown.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

//! Create an empty temporary `base.tmp.XXXXXX` beside `base` and return its name (for outputs
//! written by another program, such as the plot). Throws OutputError.
std::string make_temp_beside(const std::string& base);

//! fsync and rename `tmp` over `path`; removes `tmp` and throws OutputError on failure.
void commit_temp(const std::string& tmp, const std::string& path);

//! Remove `path` if it exists (a stale output of an earlier run). Returns false and sets
//! `error` when it exists and cannot be removed.
bool remove_stale(const std::string& path, std::string* error = nullptr);

}  // namespace sbmpo::cli
