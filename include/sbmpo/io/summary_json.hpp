#pragma once
//! @file summary_json.hpp
//! The plan summary: as JSON (nlohmann-json, keys in a fixed order, always valid UTF-8: invalid
//! bytes in user strings become U+FFFD, NaN and Inf become null), as the one paragraph printed
//! on the terminal (user strings made terminal-safe, text.hpp), and the scene JSON the plot
//! script draws (obstacles, start, goal, and the Euler angles of every waypoint computed by
//! spacecraft::euler_zyx_rad_from_quat, so the plot has no conversion of its own).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbmpo/io/text.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sbmpo::io {

using Json = nlohmann::ordered_json;

inline const char* to_string(spacecraft::Objective o) noexcept {
  switch (o) {
    case spacecraft::Objective::MinTime: return "min_time";
    case spacecraft::Objective::MinDistance: return "min_distance";
    case spacecraft::Objective::MinFuel: return "min_fuel";
    case spacecraft::Objective::MinPropellant: return "min_propellant";
  }
  return "unknown";
}

inline const char* to_string(spacecraft::DynamicsChoice::Model m) noexcept {
  switch (m) {
    case spacecraft::DynamicsChoice::Model::FreeSpace: return "free_space";
    case spacecraft::DynamicsChoice::Model::Hcw: return "hcw";
  }
  return "unknown";
}

//! What one plan reports.
struct PlanSummary {
  std::string scenario_file;
  std::string name;
  std::string status;  //!< sbmpo::to_string(Status): "solved", "iteration_limit", ...
  bool solved = false;
  spacecraft::Objective objective = spacecraft::Objective::MinTime;
  spacecraft::DynamicsChoice dynamics;
  double cost = 0.0;  //!< in the objective's unit (s, m or m/s)
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  double planning_time_s = 0.0;
  std::uint64_t seed = 0;
  std::size_t waypoints = 0;
  spacecraft::TrajectoryMetrics metrics;  //!< spacecraft::measure of the (partial) path
  // The search, as the anytime schedule ran it (sbmpo::Result):
  double first_solution_time_s = -1.0;  //!< since plan() started, s (-1: none)
  std::vector<Improvement> improvements;  //!< the incumbent's history: first solution, then each cheaper one
  double cost_lower_bound = 0.0;  //!< h(start), in the cost's unit
  bool optimality_proven = false;  //!< nothing cheaper could remain (within the heuristic's bound)
  bool analytic_connection = true;  //!< planner.analytic_connection
  std::int64_t connect_attempts = 0;
  int connected_segments = 0;  //!< trailing edges of the plan from the analytic connection
  //! planner.goal_check_on_generation: true stops at the first goal vertex generated (faster, not
  //! A*'s optimality), false at the first one selected for expansion (A*, the paper).
  bool goal_check_on_generation = false;
  //! planner.fuel_time_weight_mps2: the price on time, (m/s) per s, in the fuel objectives' cost
  double fuel_time_weight_mps2 = 0.0;
  //! The scenario has an `approach` block: the worst margin of each rule over the (partial)
  //! path, exact definitions (ApproachConstraints::margins_along); NaN (null) for a rule that is
  //! off or that no point of the path falls under.
  bool approach = false;
  spacecraft::ApproachMargins approach_margins;
  //! planner.obstacle_bound: what its field did (grid, time, memory; guidance/obstacle_bound.hpp).
  bool obstacle_bound = false;
  spacecraft::ObstacleBoundStats obstacle_bound_stats;
};

namespace detail::summary {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
inline Json vec(const Eigen::Vector3d& v) { return Json::array({v[0], v[1], v[2]}); }
inline Json quat(const Eigen::Vector4d& q) { return Json::array({q[0], q[1], q[2], q[3]}); }
inline std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
}  // namespace detail::summary

//! The summary as a JSON object (README: "JSON summary").
inline Json summary_json(const PlanSummary& s) {
  namespace d = detail::summary;
  const auto& m = s.metrics;
  Json dyn = Json::object();
  dyn["model"] = to_string(s.dynamics.model);
  if (s.dynamics.model == spacecraft::DynamicsChoice::Model::Hcw) {
    dyn["mean_motion_rad_s"] = s.dynamics.mean_motion_radps;
    dyn["gravity_gradient"] = s.dynamics.gravity_gradient;
  }
  Json j = Json::object();
  j["scenario"] = valid_utf8(s.scenario_file);
  j["name"] = valid_utf8(s.name);
  j["status"] = s.status;
  j["solved"] = s.solved;
  j["objective"] = to_string(s.objective);
  j["dynamics"] = dyn;
  j["cost"] = s.cost;
  j["path_length_m"] = m.path_length_m;
  j["duration_s"] = m.duration_s;
  j["delta_v_mps"] = m.delta_v_mps;
  j["propellant_delta_v_mps"] = m.delta_v_l1_mps;  // six body-axis thrusters (L1)
  if (s.objective == spacecraft::Objective::MinFuel || s.objective == spacecraft::Objective::MinPropellant)
    j["fuel_time_weight_mps2"] = s.fuel_time_weight_mps2;  // the price on time in the cost
  j["final_error"] = Json{{"position_m", m.final_errors.position_m},
                          {"velocity_mps", m.final_errors.velocity_mps},
                          {"attitude_deg", m.final_errors.attitude_rad * d::kRadToDeg},
                          {"angular_velocity_deg_s", m.final_errors.angular_velocity_radps * d::kRadToDeg}};
  if (s.approach) {
    const auto& a = s.approach_margins;
    j["approach_margins"] = Json{{"cone_angle_deg", a.cone_deg},
                                 {"closing_speed_mps", a.closing_speed_mps},
                                 {"keep_out_clearance_m", a.keep_out_m},
                                 {"plume_angle_deg", a.plume_deg},
                                 {"passive_safety_miss_m", a.passive_safety_m}};
  }
  j["waypoints"] = s.waypoints;
  j["iterations"] = s.iterations;
  j["nodes"] = s.nodes;
  j["planning_time_s"] = s.planning_time_s;
  j["seed"] = s.seed;
  Json hist = Json::array();
  for (const Improvement& im : s.improvements)
    hist.push_back(Json{{"time_s", im.time_s}, {"cost", im.cost}, {"iterations", im.iterations}});
  j["search"] = Json{{"first_solution_time_s", s.first_solution_time_s},
                     {"cost_lower_bound", s.cost_lower_bound},
                     {"improvements", hist},
                     {"optimality_proven", s.optimality_proven},
                     {"analytic_connection", s.analytic_connection},
                     {"connect_attempts", s.connect_attempts},
                     {"connected_segments", s.connected_segments},
                     {"goal_check", s.goal_check_on_generation ? "on_generation" : "on_selection"}};
  if (s.obstacle_bound) {
    const spacecraft::ObstacleBoundStats& b = s.obstacle_bound_stats;
    j["obstacle_bound"] = Json{{"ready", b.ready},
                               {"cells", Json::array({b.nx, b.ny, b.nz})},
                               {"cell_m", b.cell_m},
                               {"blocked_cells", b.blocked_cells},
                               {"reached_cells", b.reached_cells},
                               {"compute_time_s", b.compute_time_s},
                               {"computations", b.computations},
                               {"memory_bytes", b.memory_bytes}};
  }
  return j;
}

//! Dump `j` as text: two-space indent, a final newline, invalid UTF-8 replaced (never throws
//! on user strings).
inline std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

inline void write_summary_json(std::ostream& os, const PlanSummary& s) { os << json_text(summary_json(s)); }

//! The one-paragraph summary printed on the terminal; user strings are terminal-safe.
inline std::string human_summary(const PlanSummary& s) {
  namespace d = detail::summary;
  const auto& m = s.metrics;
  std::string o = terminal_safe(s.name) + ": ";
  if (s.solved)
    o += std::string("solved (") + to_string(s.objective) + ")";
  else
    o += "no solution within the limits (" + s.status + "); the best partial path";
  o += " is " + d::fixed(m.path_length_m, 2) + " m long and lasts " + d::fixed(m.duration_s, 1) +
       " s with a delta-v of " + d::fixed(m.delta_v_mps, 4) + " m/s over " + std::to_string(s.waypoints) +
       " waypoints. Final errors against the goal: position " + d::fixed(m.final_errors.position_m, 3) +
       " m, velocity " + d::fixed(m.final_errors.velocity_mps, 4) + " m/s, attitude " +
       d::fixed(m.final_errors.attitude_rad * d::kRadToDeg, 2) + " deg, angular rate " +
       d::fixed(m.final_errors.angular_velocity_radps * d::kRadToDeg, 3) + " deg/s. The search expanded " +
       std::to_string(s.iterations) + " vertices and stored " + std::to_string(s.nodes) + " nodes in " +
       d::fixed(s.planning_time_s, 3) + " s (seed " + std::to_string(s.seed) + ").";
  if (s.first_solution_time_s >= 0.0 && !s.improvements.empty())
    o += " First solution after " + d::fixed(s.first_solution_time_s, 3) + " s (cost " +
         d::fixed(s.improvements.front().cost, 2) + "), " + std::to_string(s.improvements.size() - 1) +
         " improvement(s)" + (s.optimality_proven ? ", optimal within the heuristic's bound." : ".");
  if (s.dynamics.model != spacecraft::DynamicsChoice::Model::FreeSpace)
    o += std::string(" Dynamics: ") + to_string(s.dynamics.model) + ".";
  if (s.approach) {
    const auto& a = s.approach_margins;
    const auto f = [](double v, int digits) { return std::isfinite(v) ? d::fixed(v, digits) : std::string("n/a"); };
    o += " Approach margins (>= 0 holds): cone " + f(a.cone_deg, 3) + " deg, closing speed " +
         f(a.closing_speed_mps, 4) + " m/s, keep-out " + f(a.keep_out_m, 3) + " m, plume " + f(a.plume_deg, 2) +
         " deg, passive safety " + f(a.passive_safety_m, 3) + " m.";
  }
  return o;
}

//! The scene for scripts/plot_trajectory.py: obstacles (SI, quaternions w, x, y, z), start, goal,
//! the spacecraft's size, and `euler_zyx_deg`: yaw, pitch, roll of every waypoint of `t` (any
//! type with `states`, such as sbmpo::Result).
template <class Trajectory>
Json scene_json(const spacecraft::Problem& p, const Trajectory& t, const std::vector<std::string>& mesh_paths) {
  namespace d = detail::summary;
  namespace sc = spacecraft;
  Json j = Json::object();
  j["name"] = valid_utf8(p.name);
  j["spacecraft_size_m"] = d::vec(p.spacecraft.size_m);
  j["start"] = Json{{"position", d::vec(p.start.segment<3>(sc::kPos))}, {"quaternion", d::quat(p.start.segment<4>(sc::kQuat))}};
  j["goal"] = Json{{"position", d::vec(p.goal.position_m)},
                   {"quaternion", d::quat(p.goal.attitude)},
                   {"tolerance_m", p.goal.tolerance.position_m}};
  Json obs = Json::array();
  std::size_t mesh_index = 0;
  for (const sc::Obstacle& o : p.obstacles) {
    Json e = Json::object();
    e["kind"] = o.kind_name();
    e["target"] = o.target_body;
    if (const auto* s = std::get_if<sc::obstacles::Sphere>(&o.shape)) {
      e["center"] = d::vec(s->center_m);
      e["quaternion"] = d::quat(sc::quat_identity());
      e["radius"] = s->radius_m;
    } else if (const auto* b = std::get_if<sc::obstacles::Box>(&o.shape)) {
      e["center"] = d::vec(b->center_m);
      e["quaternion"] = d::quat(b->attitude);
      e["size"] = d::vec(b->size_m);
    } else if (const auto* c = std::get_if<sc::obstacles::Cylinder>(&o.shape)) {
      e["center"] = d::vec(c->center_m);
      e["quaternion"] = d::quat(c->attitude);
      e["radius"] = c->radius_m;
      e["length"] = c->length_m;
    } else if (const auto* m = std::get_if<sc::obstacles::Mesh>(&o.shape)) {
      e["center"] = d::vec(m->position_m);
      e["quaternion"] = d::quat(m->attitude);
      e["file"] = valid_utf8(mesh_index < mesh_paths.size() ? mesh_paths[mesh_index] : m->file);
      e["scale"] = m->scale;
      ++mesh_index;
    }
    obs.push_back(e);
  }
  j["obstacles"] = obs;
  if (p.approach.enabled) {
    const sc::ApproachRules& a = p.approach;
    Json ap = Json::object();
    ap["port"] = Json{{"position", d::vec(a.port_position_m)}, {"axis", d::vec(a.port_axis)}};
    if (a.cone.enabled)
      ap["cone"] = Json{{"half_angle_deg", a.cone.half_angle_rad * d::kRadToDeg}, {"range_m", a.cone.range_m}};
    if (a.keep_out.enabled)
      ap["keep_out_sphere"] = Json{{"center", d::vec(a.keep_out.center_m)}, {"radius_m", a.keep_out.radius_m}};
    j["approach"] = ap;
  }
  Json eul = Json::array();
  for (const auto& x : t.states) {
    const Eigen::Vector3d e = sc::euler_zyx_rad_from_quat(x.template segment<4>(sc::kQuat)) * d::kRadToDeg;
    eul.push_back(d::vec(e));
  }
  j["euler_zyx_deg"] = eul;
  return j;
}

}  // namespace sbmpo::io
