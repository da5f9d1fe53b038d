//! @file single.cpp
//! sbmpo-plan SCENARIO.yaml: one scenario planned once. The outputs (--out, --summary, --plot)
//! are one output plan (io/output_plan.hpp): checked before reading, checked again against the
//! meshes once the scenario is read, the plotter checked before planning, and all of them
//! committed together at the end.

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "modes.hpp"
#include "plan_step.hpp"
#include "plot.hpp"
#include "progress.hpp"
#include "sbmpo/io/output_plan.hpp"
#include "sbmpo/io/trajectory_csv.hpp"
#include "stderr_lines.hpp"

namespace sbmpo::app {

int run_single(const SingleArgs& a) {
  const Clock::time_point start = Clock::now();
  std::string out = a.out;
  if (out.empty()) {
    if (scenario_is_stream(a.scenario))
      usage_error("the scenario '" + a.scenario +
                  "' is read from a stream: give --out F.csv (or --out - for standard output)");
    out = default_csv_path(a.scenario);
  }
  // Every output path is checked before anything is read or planned.
  io::OutputPlan plan;
  int i_out = -1, i_summary = -1, i_plot = -1;
  const auto add = [&](const char* role, const std::string& path, int& index) {
    if (path.empty()) return;
    if (const std::string err = plan.add_output(role, path, &index); !err.empty()) fail(err);
  };
  add("--out", out, i_out);
  add("--summary", a.summary, i_summary);
  add("--plot", a.plot, i_plot);
  plan.add_input("the scenario", a.scenario);
  if (const std::string clash = plan.check(); !clash.empty()) fail(clash);

  io::LoadedScenario s;
  try {
    s = io::read_scenario(a.scenario);
  } catch (const io::ScenarioError& e) {
    say(e.what());
    return kExitInvalid;
  }
  add_mesh_inputs(plan, s.meshes);  // the meshes are inputs too
  if (const std::string clash = plan.check(); !clash.empty()) fail(clash);
  if (i_plot >= 0)
    if (const std::string err = check_plotter(a.plot, false); !err.empty()) fail(err);
  if (a.seed) s.problem.planner.seed = *a.seed;
  if (!a.quiet)
    for (const std::string& n : notes_for(s)) say("sbmpo-plan: note: " + n);

  Planner planner;
  ProgressLine progress(!a.quiet && ::isatty(2));
  const PlanRun run = plan_scenario(planner, s, start, &progress);
  if (run.kind != PlanRun::Kind::Planned) {
    say(run.kind == PlanRun::Kind::OutOfMemory ? "sbmpo-plan: " + run.error : run.error);
    return kExitInvalid;
  }
  const auto& r = *run.result;
  // The human summary goes to stderr when an output is standard output.
  if (plan.any_stdout()) say(io::human_summary(run.summary));
  else std::cout << io::human_summary(run.summary) << std::endl;

  const bool write_path = run.summary.solved || a.partial;
  std::string csv_text;
  if (write_path) {
    std::ostringstream os;
    io::write_trajectory_csv(os, r);
    csv_text = os.str();
  }
  std::string err;
  if (write_path) err = plan.stage(i_out, csv_text);
  if (err.empty() && i_summary >= 0) err = plan.stage(i_summary, io::json_text(io::summary_json(run.summary)));
  if (err.empty() && write_path && i_plot >= 0) {
    std::vector<std::string> mesh_paths;
    for (const io::MeshInput& m : s.meshes) mesh_paths.push_back(m.path);
    err = draw_plot(plan, i_plot, csv_text, io::scene_json(s.problem, r, mesh_paths), s.problem.name);
  }
  if (err.empty()) err = plan.commit_all();
  if (!err.empty()) {
    plan.abort_all();
    say("sbmpo-plan: " + err);
    return kExitInvalid;
  }
  if (!write_path && !a.quiet) say("sbmpo-plan: no trajectory written (use --partial for the best partial path)");
  return run.summary.solved ? kExitSolved : kExitNoSolution;
}

}  // namespace sbmpo::app
