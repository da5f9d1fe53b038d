//! @file campaign.cpp
//! sbmpo-plan SCENARIO.yaml --closed-loop --out DIR: the closed-loop Monte Carlo campaign.
//! Outputs: DIR/NAME.closed_loop.json, DIR/NAME.runs.csv, DIR/NAME.closed_loop.png and the
//! folder DIR/NAME of run-NNN.csv files. All of them are one output plan, checked before the
//! nominal plan (the three files like any output, every run file's place in DIR/NAME by
//! io/campaign_folder.hpp, the plotter), written to temporaries (the run files into a
//! temporary folder beside DIR/NAME) and committed together at the end: an interrupted or
//! failed rerun leaves the old campaign exactly as it was. The runs are streamed: runs.csv rows
//! are written as they finish, each run's trajectory leaves memory once its file is written,
//! and only the first kPlotPaths runs keep a subsampled path for the plot.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "modes.hpp"
#include "ordered_rows.hpp"
#include "plan_step.hpp"
#include "plot.hpp"
#include "campaign_setup.hpp"
#include "progress.hpp"
#include "sbmpo/io/campaign_csv.hpp"
#include "sbmpo/io/campaign_folder.hpp"
#include "sbmpo/io/campaign_json.hpp"
#include "sbmpo/io/closed_loop_truth.hpp"
#include "sbmpo/io/output_plan.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "stderr_lines.hpp"

namespace sbmpo::app {

namespace sc = sbmpo::spacecraft;

namespace {

constexpr std::size_t kPlotPaths = 200;  //!< runs whose paths the plot draws (the first ones)

//! A file-name-safe form of the scenario's name: [A-Za-z0-9._-], others '_', never empty or a dot name.
std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    s += ok ? c : '_';
    if (s.size() >= 100) break;
  }
  if (s.empty() || s[0] == '.') s = "scenario" + s;
  return s;
}

//! One finished run on its way to runs.csv and the summary.
struct RunRow {
  std::string line;
  bool success = false;
};

//! The --out folder: created when missing, and removed again (if still empty) when the
//! campaign fails before writing anything.
struct OutDir {
  std::string path;
  bool created = false;
  std::string ensure() {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? "" : "--out: '" + path + "' exists and is not a directory";
    if (::mkdir(path.c_str(), 0777) != 0)
      return "--out: cannot create the directory '" + path + "': " + std::string(std::strerror(errno));
    created = true;
    return "";
  }
  int fail_with(const std::string& msg, int code = kExitInvalid) {
    if (created) ::rmdir(path.c_str());
    created = false;
    if (!msg.empty()) say(msg);
    return code;
  }
};

}  // namespace

int run_closed_loop(const ClosedLoopArgs& a) {
  const Clock::time_point start = Clock::now();
  if (a.out_dir.empty()) usage_error("--closed-loop needs --out DIR (the folder of the campaign's outputs)");
  if (a.out_dir == "-") usage_error("--closed-loop writes several files: --out must be a directory, not '-'");
  io::LoadedScenario s;
  try {
    s = io::read_scenario(a.scenario);
  } catch (const io::ScenarioError& e) {
    say(e.what());
    return kExitInvalid;
  }
  if (!s.closed_loop) {
    say(s.file + ": closed_loop: missing: --closed-loop needs a closed_loop block in the scenario "
                 "(runs, seed, replan_every_s, dispersions)");
    return kExitInvalid;
  }
  io::ClosedLoopSettings cl = *s.closed_loop;
  if (a.run_index && *a.run_index >= cl.runs) {
    say(s.file + ": closed_loop.runs: --run " + std::to_string(*a.run_index) + " is beyond the campaign's " +
        std::to_string(cl.runs) + " runs (0 .. " + std::to_string(cl.runs - 1) + ")");
    return kExitInvalid;
  }
  // --seed is the campaign's seed (every run's dispersions) and the planner's; both recorded.
  if (a.seed) {
    cl.seed = *a.seed;
    s.problem.planner.seed = *a.seed;
  }
  // The truth the runs fly in (closed_loop.truth, .thrusters, the navigation's correlation and
  // bias; today's models with the defaults), checked before anything is written or planned.
  std::string truth_key, truth_error;
  const io::TruthModels models = io::truth_models(cl, s.problem, library_dispersions(cl.dispersions), truth_key, truth_error);
  if (!truth_key.empty()) {
    say(io::ScenarioError::format(s.file, truth_key, truth_error));
    return kExitInvalid;
  }
  std::vector<int> mine;
  if (a.run_index) mine.push_back(*a.run_index);
  else
    for (int k = a.shard_k; k < cl.runs; k += a.shard_n) mine.push_back(k);
  if (mine.empty()) {
    say("sbmpo-plan: --shard " + std::to_string(a.shard_k) + "/" + std::to_string(a.shard_n) + " holds no run of the " +
        std::to_string(cl.runs) + "; nothing flown, nothing written");
    return kExitNoSolution;
  }

  // The output plan, checked before anything is planned.
  OutDir out_dir{a.out_dir};
  if (const std::string e = out_dir.ensure(); !e.empty()) return out_dir.fail_with("sbmpo-plan: " + e);
  const std::string stem = file_stem(s.problem.name);
  const std::string base = a.out_dir + "/" + stem;
  io::OutputPlan plan;
  int i_json = -1, i_runs = -1, i_png = -1;
  for (const auto& [suffix, index] : {std::pair<const char*, int*>{".closed_loop.json", &i_json},
                                      {".runs.csv", &i_runs}, {".closed_loop.png", &i_png}})
    if (const std::string err = plan.add_output("--out", base + suffix, index); !err.empty())
      return out_dir.fail_with("sbmpo-plan: " + err);
  plan.add_input("the scenario", a.scenario);
  add_mesh_inputs(plan, s.meshes);
  if (const std::string clash = plan.check(); !clash.empty()) return out_dir.fail_with("sbmpo-plan: " + clash);
  io::CampaignFolder folder;
  if (const std::string err = folder.prepare(a.out_dir, stem, plan.inputs()); !err.empty())
    return out_dir.fail_with("sbmpo-plan: " + err);
  if (const std::string err = check_plotter(base + ".closed_loop.png", true); !err.empty())
    return out_dir.fail_with("sbmpo-plan: " + err);

  apply_campaign_budget(s.problem, cl);
  // The nominal plan, from the undispersed start.
  const sc::Problem problem = s.problem;  // before plan_scenario charges the load time
  s.problem = nominal_problem_of(problem, cl);
  Planner nominal_planner;
  ProgressLine progress(!a.quiet && ::isatty(2));
  const PlanRun nominal_run = plan_scenario(nominal_planner, s, start, &progress);
  if (nominal_run.kind != PlanRun::Kind::Planned)
    return out_dir.fail_with(nominal_run.kind == PlanRun::Kind::OutOfMemory ? "sbmpo-plan: " + nominal_run.error
                                                                            : nominal_run.error);
  if (!nominal_run.summary.solved)
    return out_dir.fail_with(s.file + ": no nominal plan within the limits (" + nominal_run.summary.status +
                                 "): the campaign needs a plan to fly",
                             kExitNoSolution);
  const Planner::ResultType nominal = *nominal_run.result;  // a copy: workers share it

  // The truth checker, the certifying checker and the replanners (campaign_setup.hpp).
  Environment truth_env;
  if (const sc::ProblemError e = build_environment(truth_problem_of(problem), truth_env))
    return out_dir.fail_with(io::ScenarioError::format(s.file, e.field, e.message));
  Environment certify_env;
  if (const sc::ProblemError e = build_environment(certify_problem_of(problem, cl), certify_env))
    return out_dir.fail_with(io::ScenarioError::format(s.file, e.field, e.message));
  const sc::Problem replan_problem = replan_problem_of(problem, cl);
  const sc::ClosedLoopOptions opt = closed_loop_options(problem, cl, a.open_loop);

  // Temporaries, created while one thread runs: the runs folder and runs.csv.
  if (std::string err = folder.create(); !err.empty()) return out_dir.fail_with("sbmpo-plan: " + err);
  if (std::string err = plan.open_stream(i_runs); !err.empty()) return out_dir.fail_with("sbmpo-plan: " + err);
  io::OutputWriter& runs_writer = plan.writer(i_runs);
  std::string first_error;                                     // workers' errors (error_mutex)
  std::string write_error = runs_writer.write(io::kRunsHeader);  // runs.csv's (the rows' lock)
  std::uint64_t runs_digest = io::fnv1a64(io::kRunsHeader);
  int succeeded = 0;
  const bool show = !a.quiet && ::isatty(2);
  OrderedRows<RunRow> rows(mine.size(), [&](RunRow& r, std::size_t done) {
    if (write_error.empty()) write_error = runs_writer.write(r.line);
    runs_digest = io::fnv1a64(r.line, runs_digest);
    succeeded += r.success ? 1 : 0;
    counter_line(show, "sbmpo-plan closed loop: " + std::to_string(done) + "/" + std::to_string(mine.size()) +
                           " runs, " + std::to_string(succeeded) + " succeeded");
  });

  struct Kept {
    sc::RunOutcome outcome;                  //!< without its trajectory
    std::vector<Eigen::Vector3d> positions;  //!< subsampled truth positions (first kPlotPaths runs)
  };
  std::vector<Kept> kept(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  const int width = cl.runs > 1000 ? static_cast<int>(std::to_string(cl.runs - 1).size()) : 3;
  auto worker = [&]() {
    Planner planner;
    Environment env;
    std::string setup_error;
    if (const sc::ProblemError e = build_environment(replan_problem, env))
      setup_error = io::ScenarioError::format(s.file, e.field, e.message);
    else if (const sc::ProblemError e2 = planner.configure(replan_problem, std::move(env)))
      setup_error = io::ScenarioError::format(s.file, e2.field, e2.message);
    const auto fly = [&](auto& facade, const auto& dynamics) {
      using Dyn = std::decay_t<decltype(dynamics)>;
      sc::Replanner<Environment, Dyn> rp(facade);
      sc::sim::TruthPlant<Dyn> plant(models.truth, problem.spacecraft, problem.planner.model, dynamics, opt.refinement);
      sc::sim::ThrusterActuator actuator(models.thrusters, problem.spacecraft, opt.dispersions.actuator());
      sc::sim::GaussMarkovNavigation navigation(models.navigation);
      for (;;) {
        const std::size_t slot = next.fetch_add(1);
        if (slot >= mine.size()) return;
        const int k = mine[slot];
        sc::RunOutcome r = sc::simulate_run(rp, nominal, problem.start, problem.spacecraft, problem.goal, truth_env, opt,
                                            sc::run_seed(cl.seed, static_cast<std::uint64_t>(k)), k, plant, actuator,
                                            navigation, &certify_env, &truth_env);
        Kept& out = kept[slot];
        if (slot < kPlotPaths) {
          const std::size_t stride = std::max<std::size_t>(1, r.states.size() / 400);
          for (std::size_t i = 0; i < r.states.size(); i += stride) out.positions.push_back(r.states[i].segment<3>(sc::kPos));
          if (!r.states.empty()) out.positions.push_back(r.states.back().segment<3>(sc::kPos));
        }
        const std::string text = io::run_csv_text(r);
        char num[32];
        std::snprintf(num, sizeof num, "%0*d", width, k);
        if (std::string err = folder.write(std::string("run-") + num + ".csv", text); !err.empty()) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (first_error.empty()) first_error = err;
        }
        // Give the trajectory's memory back (`= {}` would keep the capacity): memory must not
        // grow with the runs.
        std::vector<sc::State>().swap(r.states);
        std::vector<double>().swap(r.times_s);
        std::vector<sc::Control>().swap(r.applied);
        std::vector<sc::Control>().swap(r.commanded);
        std::vector<sc::State>().swap(r.estimates);
        std::vector<sc::FlightMode>().swap(r.modes);
        rows.put(slot, RunRow{io::runs_csv_row(r, io::fnv1a64(text)), r.success});
        out.outcome = std::move(r);
      }
    };
    if (!setup_error.empty()) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (first_error.empty()) first_error = setup_error;
      return;
    }
    if (problem.dynamics.model == sc::DynamicsChoice::Model::Hcw)
      fly(*planner.hcw(), sc::Hcw(problem.dynamics.mean_motion_radps, problem.dynamics.gravity_gradient));
    else
      fly(*planner.free_space(), sc::FreeSpace{});
  };
  const int n_threads = std::max(1, std::min<int>(a.jobs, static_cast<int>(mine.size())));
  run_on_threads(n_threads, worker);
  clear_counter_line(show);
  if (first_error.empty()) first_error = write_error;
  if (!first_error.empty()) {
    plan.abort_all();
    folder.discard();
    return out_dir.fail_with(first_error.rfind(s.file, 0) == 0 ? first_error : "sbmpo-plan: " + first_error);
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<sc::RunOutcome> outcomes;
  outcomes.reserve(kept.size());
  for (Kept& k : kept) outcomes.push_back(std::move(k.outcome));
  const sc::CampaignSummary sum = sc::summarize(outcomes);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;

  io::CampaignInfo info;
  info.scenario_file = s.file;
  info.name = s.problem.name;
  info.mode = a.open_loop ? "open_loop" : "closed_loop";
  info.dynamics = nominal_planner.dynamics_name();
  info.campaign_runs = cl.runs;
  info.seed = cl.seed;
  info.planner_seed = problem.planner.seed;
  info.run_index = a.run_index ? *a.run_index : -1;
  info.shard_k = a.shard_k;
  info.shard_n = a.shard_n;
  info.nominal_delta_v_mps = nominal_run.summary.metrics.delta_v_mps;
  info.nominal_plan_latency_s = nominal.planning_time_s;
  info.wall_time_s = wall_s;
  info.jobs = n_threads;
  info.runs_csv_digest = runs_digest;
  info.tolerance = problem.goal.tolerance;
  io::Json j = io::campaign_json(info, cl, sum, a.open_loop);
  j["truth"] = io::truth_json(models, problem);
  j["thrusters"] = io::thrusters_json(models);

  // The plot's data: the scene (obstacles, start, goal), every run's verdict and final errors,
  // the first kPlotPaths runs' subsampled paths.
  std::vector<std::string> mesh_paths;
  for (const io::MeshInput& m : s.meshes) mesh_paths.push_back(m.path);
  io::Json plot_data;
  plot_data["scene"] = io::scene_json(problem, nominal, mesh_paths);
  plot_data["summary"] = j;
  io::Json runs_j = io::Json::array();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    io::Json p = io::Json::array();
    for (const Eigen::Vector3d& v : kept[i].positions) p.push_back({v[0], v[1], v[2]});
    const sc::RunOutcome& r = outcomes[i];
    io::Json fb = io::Json::array();  // where fallbacks were entered, for the plot
    for (const sc::FallbackEvent& e : r.fallback_events)
      fb.push_back({{"t_s", e.time_s},
                    {"mode", sc::to_string(e.mode)},
                    {"position", {e.position_m[0], e.position_m[1], e.position_m[2]}}});
    runs_j.push_back({{"run", r.index},
                      {"fallbacks", fb},
                      {"success", r.success},
                      {"delta_v_mps", r.delta_v_mps},
                      {"propellant_delta_v_mps", r.propellant_delta_v_mps},
                      {"final_position_m", r.final_errors.position_m},
                      {"final_velocity_mps", r.final_errors.velocity_mps},
                      {"final_attitude_deg", r.final_errors.attitude_rad * kDeg},
                      {"final_angular_velocity_deg_s", r.final_errors.angular_velocity_radps * kDeg},
                      {"path", p}});
  }
  plot_data["runs"] = std::move(runs_j);
  io::Json nominal_path = io::Json::array();
  for (const sc::State& x : nominal.states) nominal_path.push_back({x[0], x[1], x[2]});
  plot_data["nominal_path"] = nominal_path;

  std::string err = plan.stage(i_json, io::json_text(j));
  if (err.empty()) err = draw_closed_loop_plot(plan, i_png, plot_data, s.problem.name);
  // All or nothing: everything on disk first, then every rename with the signals blocked.
  if (err.empty()) err = plan.finish_all();
  if (err.empty()) err = folder.finish();
  if (err.empty()) {
    io::detail::out::SignalBlock block;
    err = folder.publish();
    if (err.empty()) err = plan.publish_all();
  }
  if (!err.empty()) {
    plan.abort_all();
    folder.discard();
    return out_dir.fail_with("sbmpo-plan: " + err);
  }
  const auto num = [](double v) { return io::csv_num(v); };
  const auto ms = [&](double v) { return sum.replans_total > 0 ? num(v * 1e3) + " ms" : std::string("n/a"); };
  std::ostringstream os;
  os << io::terminal_safe(s.problem.name) << ": " << (a.open_loop ? "open loop" : "closed loop") << ", "
     << sum.successes << "/" << sum.runs << " runs succeeded (" << num(100.0 * sum.success_rate())
     << " %), " << sum.collisions << " collided, " << sum.rule_violations << " broke a rule; delta-v median "
     << num(sum.delta_v_mps.p50) << " m/s, p95 " << num(sum.delta_v_mps.p95) << " m/s (nominal "
     << num(info.nominal_delta_v_mps) << "), six-thruster propellant (L1) median "
     << num(sum.propellant_delta_v_mps.p50) << " m/s; truth " << sc::sim::truth_model_name(models.truth.model)
     << "; in-flight replan latency median " << ms(sum.replan_latency_s.p50)
     << ", p99 " << ms(sum.replan_latency_s.p99) << ", max " << ms(sum.replan_latency_s.max) << "; fallbacks "
     << sum.fallbacks[static_cast<int>(sc::FlightMode::Coast)] << " coast, "
     << sum.fallbacks[static_cast<int>(sc::FlightMode::Avoid)] << " avoid, "
     << sum.fallbacks[static_cast<int>(sc::FlightMode::Hold)] << " hold in " << sum.runs_with_fallback << " run(s); " << num(wall_s)
     << " s on " << n_threads << " thread(s); outputs in " << io::terminal_safe(a.out_dir);
  std::cout << os.str() << std::endl;
  return sum.successes == sum.runs ? kExitSolved : kExitNoSolution;
}

}  // namespace sbmpo::app
