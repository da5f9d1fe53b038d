//! @file plan_step.cpp
//! See plan_step.hpp.

#include "plan_step.hpp"

#include <algorithm>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>

#include "progress.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/scenario_inputs.hpp"

namespace sbmpo::app {

namespace sc = sbmpo::spacecraft;

namespace {

//! Load-time budget: what loading took comes off planner.time_budget_s (0 stays "none").
void charge_load_time(sc::Problem& p, Clock::time_point start) {
  if (!(p.planner.time_budget_s > 0.0)) return;
  const double used = std::chrono::duration<double>(Clock::now() - start).count();
  p.planner.time_budget_s = std::max(p.planner.time_budget_s - used, 1e-6);
}

void fill_summary(const io::LoadedScenario& s, const Planner& planner, const Planner::ResultType& r,
                  io::PlanSummary& sum) {
  sum.scenario_file = s.file;
  sum.name = s.problem.name;
  sum.status = sbmpo::to_string(r.status);
  sum.solved = r.solved();
  sum.objective = s.problem.planner.objective;
  sum.fuel_time_weight_mps2 = s.problem.planner.fuel_time_weight_mps2;
  sum.dynamics = s.problem.dynamics;
  sum.cost = r.cost;
  sum.iterations = r.iterations;
  sum.nodes = r.nodes;
  sum.planning_time_s = r.planning_time_s;
  sum.seed = s.problem.planner.seed;
  sum.waypoints = r.states.size();
  sum.metrics = planner.metrics(r);
  sum.first_solution_time_s = r.first_solution_time_s;
  sum.improvements = r.improvements;
  sum.optimality_proven = r.optimality_proven;
  sum.cost_lower_bound = r.cost_lower_bound;
  sum.analytic_connection = s.problem.planner.analytic_connection;
  sum.connect_attempts = r.connect_attempts;
  sum.connected_segments = r.connected_segments;
  sum.goal_check_on_generation = s.problem.planner.goal_check_on_generation;
  if (const sc::ObstacleBoundStats* b = planner.obstacle_bound_stats()) {
    sum.obstacle_bound = true;
    sum.obstacle_bound_stats = *b;
  }
  if (s.problem.approach.enabled) {
    sc::ApproachCheckOptions exact;  // the definitions' limits, no planner margin
    exact.cone_margin_rad = exact.speed_margin_mps = exact.distance_margin_m = exact.plume_margin_rad = 0.0;
    sum.approach = true;
    sum.approach_margins = sc::make_approach_constraints(s.problem, exact).margins_along(r.states, r.controls, r.times_s);
  }
}

}  // namespace

PlanRun plan_scenario(Planner& planner, io::LoadedScenario& s, Clock::time_point load_start, ProgressLine* progress) {
  PlanRun run;
  try {
    check_endpoints(s);
  } catch (const io::ScenarioError& e) {
    run.kind = PlanRun::Kind::Invalid;
    run.error = e.what();
    return run;
  }
  try {
    Environment env;
    if (const sc::ProblemError e = build_environment(s.problem, env)) {
      run.kind = PlanRun::Kind::Invalid;
      run.error = io::ScenarioError::format(s.file, e.field, e.message);
      return run;
    }
    // Reading the scenario and meshes and building the environment come off the budget.
    charge_load_time(s.problem, load_start);
    if (const sc::ProblemError e = planner.configure(s.problem, std::move(env))) {
      if (planner.last_status() == sbmpo::Status::OutOfMemory) throw std::bad_alloc();
      run.kind = PlanRun::Kind::Invalid;
      run.error = io::ScenarioError::format(s.file, e.field, e.message);
      return run;
    }
  } catch (const std::bad_alloc&) {
    run.kind = PlanRun::Kind::OutOfMemory;
    run.error = s.file + ": planner.max_nodes: out of memory allocating the planner for " +
                std::to_string(s.problem.planner.max_nodes) + " nodes; lower planner.max_nodes";
    return run;
  }
  if (progress != nullptr) progress->attach(planner);
  const auto& r = planner.plan();
  if (progress != nullptr) progress->finish();
  run.result = &r;
  if (r.status == sbmpo::Status::InvalidStart) {
    run.kind = PlanRun::Kind::Invalid;
    run.error = io::ScenarioError::format(
        s.file, "start", "the start state is not valid: the chaser's box at the start attitude is within clearance_m (" +
                             io::detail::yaml::num(s.problem.planner.clearance_m) + " m) of an obstacle");
    return run;
  }
  if (r.status == sbmpo::Status::InvalidParameters) {
    run.kind = PlanRun::Kind::Invalid;
    run.error = io::ScenarioError::format(s.file, "planner", std::string("the planner rejects parameter '") +
                                                                 (r.invalid_parameter ? r.invalid_parameter : "?") + "'");
    return run;
  }
  fill_summary(s, planner, r, run.summary);
  return run;
}

std::string default_csv_path(const std::string& scenario) {
  const auto slash = scenario.find_last_of('/');
  const auto dot = scenario.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash + 1))
    return scenario.substr(0, dot) + ".csv";
  return scenario + ".csv";
}

bool scenario_is_stream(const std::string& path) {
  if (path == "-" || path == "/dev/stdin" || path == "/proc/self/fd/0" || path == "/dev/fd/0") return true;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

std::vector<std::string> notes_for(const io::LoadedScenario& s) {
  std::vector<std::string> notes;
  if (s.closed_loop)
    notes.push_back(s.file +
                    ": closed_loop: this plans once; 'sbmpo-plan SCENARIO.yaml --closed-loop --out DIR' runs the campaign");
  return notes;
}

void add_mesh_inputs(io::OutputPlan& plan, const std::vector<io::MeshInput>& meshes) {
  for (const io::MeshInput& m : meshes) plan.add_input(io::RunFile{"the mesh", m.path, m.key_path}, m.id);
}

std::vector<io::MeshInput> prescan_meshes(const std::string& path, std::string* text) {
  std::string bytes;
  const io::ReadOptions defaults;
  if (!io::read_capped(path, defaults.max_scenario_bytes, io::InputKind::Stream, bytes).empty()) return {};
  const auto slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  if (slash == 0) dir = "/";
  if (path == "-") dir = ".";
  std::vector<io::MeshInput> meshes = io::scenario_mesh_inputs(bytes, dir);
  if (text != nullptr && scenario_is_stream(path)) *text = std::move(bytes);
  return meshes;
}

}  // namespace sbmpo::app
