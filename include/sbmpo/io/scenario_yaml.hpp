#pragma once
//! @file scenario_yaml.hpp
//! The YAML scenario reader: a scenario file becomes a `spacecraft::Problem` (problem.hpp), with
//! its mesh obstacles loaded, plus what the file says beyond the problem (`closed_loop:`). The
//! format is documented in the README ("Scenario format"); yaml-cpp parses the text.
//!
//! Every unit a YAML key names (`attitude_euler_deg`, `angular_velocity_deg_s`, `half_angle_deg`,
//! `orbit_altitude_km`, ...) is converted to SI on reading; the Problem holds SI only.
//!
//! Every error is a `ScenarioError`: the file, the YAML key path (`obstacles[3].sphere.radius`)
//! and a message, formatted as the one line `FILE: KEY.PATH: MESSAGE`, or `FILE:LINE:COL:
//! MESSAGE` for syntax errors. No other exception leaves `read_scenario` or `parse_scenario`
//! (yaml-cpp's are converted; std::bad_alloc is the one exception, left to the caller to report as
//! out of memory). Checks, in order (the first failure is reported):
//!   1. the file can be read: a regular file, FIFO or stream of at most `max_scenario_bytes`;
//!   2. the YAML is well formed and holds exactly one document;
//!   3. structure: known keys (did-you-mean suggestions for the others), no repeated key,
//!      required keys present, numbers are finite numbers, vectors have the right length;
//!   4. values: positive sizes and bounds, unit quaternions, Euler angles within ±360 deg, a
//!      non-zero approach axis, a symmetric positive-definite rigid-body inertia whose
//!      eigen-decomposition succeeds, meshes that are regular files of at most
//!      `max_mesh_bytes` and parse;
//!   5. `Problem::validate()` (ranges that are finite but unusable: a mass of 1e-300 kg, a
//!      denormal grid cell, ...) and `ClosedLoopSettings::validate()`, their field mapped back to
//!      the key the file used (`start.angular_velocity_deg_s`, `dynamics.orbit_altitude_km`);
//!   6. a goal farther than the limits can reach: |dr| - tol <= |v0| T + a T^2 / 2 and
//!      |dv| - tol <= a T with T = step_s * min(max_iterations, max_nodes - 1) and
//!      a = |max_thrust| / mass.
//! Whether the start or goal lies inside an obstacle needs the obstacle environment and is left
//! to the application (src/environment.hpp).

#include <string>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "sbmpo/io/detail/obstacle_slices.hpp"
#include "sbmpo/io/detail/yaml_reader.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/loaded_scenario.hpp"

namespace sbmpo::io {

//! Parse and validate scenario text. `file` names it in messages (and gives the default name);
//! `directory` resolves relative mesh paths. Throws ScenarioError (see the file comment).
inline LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& file,
                                     const std::string& directory, const ReadOptions& options = {}) {
  namespace y = detail::yaml;
  namespace ob = detail::obstacles;
  YAML::Node root;
  int documents = 0;
  // A long obstacle list is read in chunks, not as one tree (detail/obstacle_slices.hpp).
  ob::Slices slices;
  if (options.stream_obstacles) slices = ob::slice(yaml_text);
  try {
    root = YAML::Load(slices.found ? slices.rest : yaml_text);  // the first document
    if (slices.found) {
      const YAML::Node& cr = root;
      if (!cr.IsMap() || !cr["obstacles"] || !cr["obstacles"].IsNull()) {
        slices = ob::Slices{};  // not what the slicing expected: the whole document, as before
        root = YAML::Load(yaml_text);
      }
    }
    documents = y::count_documents(yaml_text, 2);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp says only "bad file" (issue 18)
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int col = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ScenarioError(file, "", "YAML syntax error: nesting deeper than " + std::to_string(e.depth()) +
                                      " levels (the parser's limit; a scenario nests a few)", line, col);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int col = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ScenarioError(file, "", "YAML syntax error: " + e.msg, line, col);
  }
  const y::Reader rd(file);
  if (documents > 1)
    rd.fail("(top level)", "the file holds more than one YAML document (separated by '---'); a scenario is exactly one");
  try {
    LoadedScenario out;
    out.file = file;
    out.directory = directory;
    spacecraft::Problem& pr = out.problem;
    pr.planner.time_budget_s = options.default_time_budget_s;
    y::Aliases aliases;
    const y::Item top{root, ""};
    if (!root.IsMap())
      rd.fail("(top level)", std::string("expected a mapping with at least start and goal, got ") + y::type_name(root));
    rd.expect_map(top, {"name", "spacecraft", "start", "goal", "dynamics", "obstacles", "approach",
                        "planner", "closed_loop"});
    if (const y::Item n = rd.child(top, "name"); y::Reader::present(n)) pr.name = rd.string(n);
    if (pr.name.empty()) pr.name = y::stem_of(file);
    y::read_spacecraft(rd, rd.child(top, "spacecraft"), pr.spacecraft);
    y::read_state(rd, rd.require(top, "start"), false, pr.start, aliases);
    const y::Item goal = rd.require(top, "goal");
    spacecraft::State g;
    y::read_state(rd, goal, true, g, aliases);
    pr.goal.position_m = g.segment<3>(spacecraft::kPos);
    pr.goal.velocity_mps = g.segment<3>(spacecraft::kVel);
    pr.goal.attitude = g.segment<4>(spacecraft::kQuat);
    pr.goal.angular_velocity_radps = g.segment<3>(spacecraft::kOmega);
    pr.goal.tolerance = spacecraft::standard_tolerance();
    y::read_tolerance(rd, rd.child(goal, "tolerance"), pr.goal.tolerance);
    y::read_dynamics(rd, rd.child(top, "dynamics"), pr.dynamics, aliases);
    y::MeshCache cache;
    if (slices.found) {
      const std::string obs_path = rd.child(top, "obstacles").path;
      pr.obstacles.reserve(slices.item_starts.size());
      ob::read_chunks(yaml_text, slices, [&](const YAML::Node& item, std::size_t i) {
        pr.obstacles.push_back(
            y::read_obstacle(rd, y::Item{item, y::index_path(obs_path, i)}, directory, options, out, cache, aliases));
      });
    } else if (const y::Item obs = rd.child(top, "obstacles"); y::Reader::present(obs) && !obs.node.IsNull()) {
      if (!obs.node.IsSequence())
        rd.fail(obs.path, std::string("expected a list of obstacles, got ") + y::type_name(obs.node));
      for (std::size_t i = 0; i < obs.node.size(); ++i)
        pr.obstacles.push_back(y::read_obstacle(rd, y::Item{obs.node[i], y::index_path(obs.path, i)},
                                                directory, options, out, cache, aliases));
    }
    y::read_approach(rd, rd.child(top, "approach"), pr.approach);
    y::read_planner(rd, rd.child(top, "planner"), pr.planner, aliases);
    if (const y::Item c = rd.child(top, "closed_loop"); y::Reader::present(c))
      out.closed_loop = y::read_closed_loop(rd, c);
    if (const spacecraft::ProblemError e = pr.validate()) {
      const auto alias = aliases.find(e.field);
      rd.fail(alias != aliases.end() ? alias->second : e.field, e.message);
    }
    y::check_reach(rd, pr);
    return out;
  } catch (const YAML::Exception& e) {
    // Every access is checked first, so this should not happen; never let it escape untyped.
    throw ScenarioError(file, "", "invalid scenario: " + e.msg);
  } catch (const ob::Fallback&) {
    ReadOptions whole = options;  // a chunk did not load alone: the whole document, as before
    whole.stream_obstacles = false;
    return parse_scenario(yaml_text, file, directory, whole);
  }
}

//! Read (capped, see file_read.hpp), parse and validate the scenario at `path` ("-": standard
//! input; mesh paths are then relative to the working directory). Throws ScenarioError.
inline LoadedScenario read_scenario(const std::string& path, const ReadOptions& options = {}) {
  std::string text;
  FileId id;
  const std::string err = read_capped(path, options.max_scenario_bytes, InputKind::Stream, text, &id);
  if (!err.empty()) {
    const bool too_large = err.rfind("it is larger", 0) == 0;
    throw ScenarioError(path, "", (too_large ? "cannot read scenario file: " : "cannot open scenario file: ") + err);
  }
  const auto slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  if (slash == 0) dir = "/";
  if (path == "-") dir = ".";
  LoadedScenario s = parse_scenario(text, path, dir, options);
  s.id = id;
  return s;
}

}  // namespace sbmpo::io
