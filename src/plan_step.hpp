#pragma once
//! @file plan_step.hpp
//! The step every mode shares: one loaded scenario through a (reused) planner, with the
//! environment built, the load time charged to the budget, and every way it can fail turned
//! into a kind and one line. Also the helpers the modes share about paths and inputs.

#include <chrono>
#include <string>
#include <vector>

#include "environment.hpp"
#include "sbmpo/io/output_plan.hpp"
#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/spacecraft/problem_planner.hpp"

namespace sbmpo::app {

class ProgressLine;

using Clock = std::chrono::steady_clock;
using Planner = spacecraft::ProblemPlanner<Environment>;

//! One scenario through the planner.
struct PlanRun {
  enum class Kind { Planned, Invalid, OutOfMemory } kind = Kind::Planned;
  std::string error;  //!< Invalid / OutOfMemory: the one-line message
  io::PlanSummary summary;
  const Planner::ResultType* result = nullptr;  //!< Planned: owned by the planner
};

//! Configure `planner` for `s` (reused across scenarios) and plan. `load_start`: when reading
//! began (the time since comes off the budget).
PlanRun plan_scenario(Planner& planner, io::LoadedScenario& s, Clock::time_point load_start, ProgressLine* progress);

//! The default --out of a scenario: its path with ".csv" for the extension.
std::string default_csv_path(const std::string& scenario);

//! True when the scenario is a stream (standard input, a FIFO, a device): no default output.
bool scenario_is_stream(const std::string& path);

//! What the library's facade does not fly yet, said once per scenario (not an error).
std::vector<std::string> notes_for(const io::LoadedScenario& s);

//! Add every mesh of `s` to `plan` as an input.
void add_mesh_inputs(io::OutputPlan& plan, const std::vector<io::MeshInput>& meshes);

//! The files a scenario names (its meshes) without planning it: read `path` (capped; a
//! stream's text is kept in `text` for the later read, a regular file's is dropped) and list
//! its meshes (scenario_inputs.hpp). Unreadable scenarios name nothing.
std::vector<io::MeshInput> prescan_meshes(const std::string& path, std::string* text);

}  // namespace sbmpo::app
