//! @file closed_loop_bind.cpp
//! The closed loop for Python: fly_runs() flies runs of a scenario's closed_loop campaign from a
//! nominal plan (spacecraft/closed_loop.hpp's simulate_run, set up as src/campaign.cpp sets it
//! up, GIL released), and summarize() reduces the runs' records into the campaign JSON
//! (spacecraft::summarize + io::campaign_json: the CLI's statistics, computed by the same code).
//! A run's record is a plain dict (picklable, so Dask can carry it): the run's main figures, `row`
//! (its NAME.runs.csv line) and `outcome`, the whole RunOutcome but its trajectory as bytes (one
//! field list, `fields`, for both directions), which summarize() reads back.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "campaign_setup.hpp"
#include "sbmpo/io/campaign_csv.hpp"
#include "sbmpo/io/campaign_json.hpp"
#include "sbmpo/io/closed_loop_truth.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"

namespace sbmpo::python {

namespace {

namespace sc = sbmpo::spacecraft;
using app::Environment;

// The campaign's set-up is src/campaign_setup.hpp's, the CLI's own.
using app::apply_campaign_budget;
using app::library_dispersions;

//! The scenario's closed_loop settings with the seed override (the CLI's --seed: the campaign's
//! seed and the planner's), or ScenarioError when the block is missing.
io::ClosedLoopSettings campaign_settings(io::LoadedScenario& s, std::optional<std::uint64_t> seed) {
  if (!s.closed_loop)
    throw io::ScenarioError(s.file, "closed_loop", "missing: a campaign needs a closed_loop block in the scenario "
                                                   "(runs, seed, replan_every_s, dispersions)");
  io::ClosedLoopSettings cl = *s.closed_loop;
  if (seed) {
    cl.seed = *seed;
    s.problem.planner.seed = *seed;
  }
  return cl;
}

py::array_t<double> rows_of(const std::vector<Eigen::Matrix<double, 6, 1>>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{6}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 6; ++k) w(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

//! Bytes out (Put) and back in (Get): a run's outcome travels between processes as bytes.
struct Put {
  std::string bytes;
  template <class T>
  void raw(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
};
struct Get {
  const std::string& bytes;
  std::size_t at = 0;
  template <class T>
  void raw(T& v) {
    if (at + sizeof v > bytes.size()) throw py::value_error("run record: the outcome bytes are cut short");
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
  }
};
template <class A, class T>
void field(A& a, T& v) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) a.raw(v);
  else if constexpr (std::is_same_v<T, std::vector<double>>) {
    std::uint64_t n = v.size();
    a.raw(n);
    if constexpr (std::is_same_v<A, Get>) {
      if (n > a.bytes.size() / sizeof(double)) throw py::value_error("run record: bad vector length");
      v.resize(n);
    }
    for (double& x : v) a.raw(x);
  } else {  // Eigen fixed-size vectors
    for (Eigen::Index i = 0; i < v.size(); ++i) a.raw(v[i]);
  }
}

//! Every RunOutcome field but the trajectory, ONCE, for both directions: what summarize() and
//! runs_csv_row() read, so a campaign reduced from records is the CLI's (tested against it).
template <class A>
void fields(A& a, sc::RunOutcome& r) {
  field(a, r.index), field(a, r.seed), field(a, r.success), field(a, r.in_goal), field(a, r.collision_free);
  field(a, r.obstacle_contact), field(a, r.rule_violation), field(a, r.aborted), field(a, r.first_violation_time_s);
  field(a, r.duration_s), field(a, r.delta_v_mps), field(a, r.propellant_delta_v_mps), field(a, r.final_errors.position_m);
  field(a, r.final_errors.velocity_mps), field(a, r.final_errors.attitude_rad);
  field(a, r.final_errors.angular_velocity_radps), field(a, r.min_clearance_m), field(a, r.replans);
  field(a, r.replans_unsolved), field(a, r.replans_warm), field(a, r.replan_latency_s), field(a, r.replan_expansions);
  field(a, r.replan_cycle_cpu_s), field(a, r.cycle_cpu_s), field(a, r.cold_latency_s), field(a, r.cold_unsolved);
  field(a, r.initial_plan_solved), field(a, r.initial_plan_attempted), field(a, r.initial_plan_latency_s);
  field(a, r.replans_uncertified), field(a, r.certification_failures), field(a, r.uncertified_cycles);
  for (int& f : r.fallbacks) field(a, f);
  field(a, r.fallbacks_unverified), field(a, r.fallback_time_s), field(a, r.fallback_min_clearance_m);
  std::uint64_t n = r.fallback_events.size();
  field(a, n);
  if constexpr (std::is_same_v<A, Get>) {
    if (n > a.bytes.size()) throw py::value_error("run record: bad event count");
    r.fallback_events.resize(n);
  }
  for (sc::FallbackEvent& e : r.fallback_events) {
    field(a, e.time_s), field(a, e.mode), field(a, e.position_m), field(a, e.predicted_clearance_m);
    field(a, e.verified), field(a, e.clear_for_s), field(a, e.violation_ahead_s);
  }
  field(a, r.cycles), field(a, r.saturated_cycles), field(a, r.draws.start), field(a, r.draws.thrust_scale);
  field(a, r.draws.thrust_misalignment), field(a, r.draws.torque_scale);
}

py::dict record_of(sc::RunOutcome& r, const std::string& row, bool keep_trajectory) {
  py::dict d;
  d["index"] = r.index;
  d["seed"] = r.seed;
  d["success"] = r.success;
  d["in_goal"] = r.in_goal;
  d["collision_free"] = r.collision_free;
  d["rule_violation"] = r.rule_violation;
  d["aborted"] = r.aborted;
  d["duration_s"] = r.duration_s;
  d["delta_v_mps"] = r.delta_v_mps;
  d["propellant_delta_v_mps"] = r.propellant_delta_v_mps;
  d["final_position_error_m"] = r.final_errors.position_m;
  d["final_velocity_error_mps"] = r.final_errors.velocity_mps;
  d["final_attitude_error_rad"] = r.final_errors.attitude_rad;
  d["final_angular_velocity_error_radps"] = r.final_errors.angular_velocity_radps;
  d["replans"] = r.replans;
  d["fallbacks"] = r.fallbacks_total();
  d["row"] = row;
  Put put;
  fields(put, r);
  d["outcome"] = py::bytes(put.bytes);
  if (keep_trajectory) {
    app::Planner::ResultType tr;
    tr.states = r.states;
    tr.times_s = r.times_s;
    py::dict a = trajectory_arrays(tr);
    d["t"] = a["t"];
    d["x"] = a["x"];
    d["u_applied"] = rows_of(r.applied);
    d["u_commanded"] = rows_of(r.commanded);
  }
  return d;
}

sc::RunOutcome outcome_of(const py::dict& d) {
  if (!d.contains("outcome")) throw py::key_error("run record: missing 'outcome'");
  const std::string bytes = d["outcome"].cast<std::string>();
  sc::RunOutcome r;
  Get get{bytes};
  fields(get, r);
  if (get.at != bytes.size()) throw py::value_error("run record: the outcome bytes are not this version's");
  return r;
}

//! Fly runs `indices` of the campaign from the nominal plan (t, x, u): one record per run.
py::list fly_runs(const ProblemHandle& h, const py::object& t, const py::object& x, const py::object& u,
                  const std::vector<int>& indices, bool open_loop, std::optional<std::uint64_t> seed,
                  bool keep_trajectories) {
  io::LoadedScenario s = h.s;
  const io::ClosedLoopSettings cl = campaign_settings(s, seed);
  for (const int k : indices)
    if (k < 0 || k >= cl.runs)
      throw py::value_error("closed_loop.runs: run " + std::to_string(k) + " is beyond the campaign's " +
                            std::to_string(cl.runs) + " runs (0 .. " + std::to_string(cl.runs - 1) + ")");
  const app::Planner::ResultType nominal = result_from_arrays(t, x, u);
  apply_campaign_budget(s.problem, cl);
  const sc::Problem& problem = s.problem;
  // The truth the runs fly in (closed_loop.truth, .thrusters, the navigation's correlation and
  // bias), chosen as the CLI's campaign chooses it (io/closed_loop_truth.hpp).
  std::string truth_key, truth_error;
  const io::TruthModels models =
      io::truth_models(cl, problem, library_dispersions(cl.dispersions), truth_key, truth_error);
  if (!truth_key.empty()) throw io::ScenarioError(s.file, truth_key, truth_error);
  Environment truth_env, env;
  if (const sc::ProblemError e = app::build_environment(app::truth_problem_of(problem), truth_env))
    throw io::ScenarioError(s.file, e.field, e.message);
  Environment certify_env;
  if (const sc::ProblemError e = app::build_environment(app::certify_problem_of(problem, cl), certify_env))
    throw io::ScenarioError(s.file, e.field, e.message);
  const sc::Problem replan_problem = app::replan_problem_of(problem, cl);
  if (const sc::ProblemError e = app::build_environment(replan_problem, env))
    throw io::ScenarioError(s.file, e.field, e.message);
  app::Planner planner;
  if (const sc::ProblemError e = planner.configure(replan_problem, std::move(env)))
    throw io::ScenarioError(s.file, e.field, e.message);
  const sc::ClosedLoopOptions opt = app::closed_loop_options(problem, cl, open_loop);
  std::vector<sc::RunOutcome> outcomes;
  std::vector<std::string> rows;
  {
    py::gil_scoped_release nogil;
    const auto fly = [&](auto& facade, const auto& dynamics) {
      using Dyn = std::decay_t<decltype(dynamics)>;
      sc::Replanner<Environment, Dyn> rp(facade);
      sc::sim::TruthPlant<Dyn> plant(models.truth, problem.spacecraft, problem.planner.model, dynamics, opt.refinement);
      sc::sim::ThrusterActuator actuator(models.thrusters, problem.spacecraft, opt.dispersions.actuator());
      sc::sim::GaussMarkovNavigation navigation(models.navigation);
      for (const int k : indices) {
        sc::RunOutcome r = sc::simulate_run(rp, nominal, problem.start, problem.spacecraft, problem.goal, truth_env, opt,
                                            sc::run_seed(cl.seed, static_cast<std::uint64_t>(k)), k, plant, actuator,
                                            navigation, &certify_env, &truth_env);
        rows.push_back(io::runs_csv_row(r, io::fnv1a64(io::run_csv_text(r))));
        if (!keep_trajectories) {
          std::vector<sc::State>().swap(r.states);
          std::vector<double>().swap(r.times_s);
          std::vector<sc::Control>().swap(r.applied);
          std::vector<sc::Control>().swap(r.commanded);
          std::vector<sc::State>().swap(r.estimates);
          std::vector<sc::FlightMode>().swap(r.modes);
        }
        outcomes.push_back(std::move(r));
      }
    };
    if (problem.dynamics.model == sc::DynamicsChoice::Model::Hcw)
      fly(*planner.hcw(), sc::Hcw(problem.dynamics.mean_motion_radps, problem.dynamics.gravity_gradient));
    else
      fly(*planner.free_space(), sc::FreeSpace{});
  }
  py::list out;
  for (std::size_t i = 0; i < outcomes.size(); ++i) out.append(record_of(outcomes[i], rows[i], keep_trajectories));
  return out;
}

//! The campaign JSON of `records` (sorted by run index by the caller), as the CLI writes it.
py::object summarize(const ProblemHandle& h, const py::list& records, bool open_loop, std::optional<std::uint64_t> seed,
                     double nominal_delta_v_mps, double nominal_plan_latency_s, double wall_time_s, int jobs,
                     int run_index, int shard_k, int shard_n) {
  io::LoadedScenario s = h.s;
  const io::ClosedLoopSettings cl = campaign_settings(s, seed);
  std::vector<sc::RunOutcome> outcomes;
  std::uint64_t digest = io::fnv1a64(io::kRunsHeader);
  for (const py::handle& rec : records) {
    const py::dict d = py::reinterpret_borrow<py::dict>(rec);
    outcomes.push_back(outcome_of(d));
    digest = io::fnv1a64(d["row"].cast<std::string>(), digest);
  }
  const sc::CampaignSummary sum = sc::summarize(outcomes);
  io::CampaignInfo info;
  info.scenario_file = s.file;
  info.name = s.problem.name;
  info.mode = open_loop ? "open_loop" : "closed_loop";
  info.dynamics = s.problem.dynamics.model == sc::DynamicsChoice::Model::Hcw ? sc::Hcw::kName : sc::FreeSpace::kName;
  info.campaign_runs = cl.runs;
  info.seed = cl.seed;
  info.planner_seed = s.problem.planner.seed;
  info.run_index = run_index;
  info.shard_k = shard_k;
  info.shard_n = shard_n;
  info.nominal_delta_v_mps = nominal_delta_v_mps;
  info.nominal_plan_latency_s = nominal_plan_latency_s;
  info.wall_time_s = wall_time_s;
  info.jobs = jobs;
  info.runs_csv_digest = digest;
  info.tolerance = s.problem.goal.tolerance;
  io::Json j = io::campaign_json(info, cl, sum, open_loop);
  std::string truth_key, truth_error;  // the truth flown, recorded as the CLI records it
  const io::TruthModels models =
      io::truth_models(cl, s.problem, library_dispersions(cl.dispersions), truth_key, truth_error);
  if (!truth_key.empty()) throw io::ScenarioError(s.file, truth_key, truth_error);
  j["truth"] = io::truth_json(models, s.problem);
  j["thrusters"] = io::thrusters_json(models);
  return to_python(j);
}

//! The problem the campaign's nominal plan is made for: a work-budget campaign (the default) is a
//! function of its seeds, so its nominal plan too is made without the clock (src/campaign.cpp).
ProblemHandle nominal_problem(const ProblemHandle& h, std::optional<std::uint64_t> seed) {
  ProblemHandle n = h;
  const io::ClosedLoopSettings cl = campaign_settings(n.s, seed);
  apply_campaign_budget(n.s.problem, cl);
  n.s.problem = app::nominal_problem_of(n.s.problem, cl);  // as the CLI plans its nominal
  return n;
}

}  // namespace

void bind_closed_loop(py::module_& m) {
  m.def("nominal_problem", &nominal_problem, py::arg("problem"), py::arg("seed") = py::none(),
        "The problem a campaign's nominal plan is made for (with a work budget: no wall clock), seed applied.");
  m.def("fly_runs", &fly_runs, py::arg("problem"), py::arg("t"), py::arg("x"), py::arg("u"), py::arg("indices"),
        py::arg("open_loop") = false, py::arg("seed") = py::none(), py::arg("keep_trajectories") = false,
        "Fly runs `indices` of the scenario's closed_loop campaign from the nominal plan (t, x, u); a list of "
        "per-run records (dicts), GIL released while flying.");
  m.def("summarize", &summarize, py::arg("problem"), py::arg("records"), py::arg("open_loop") = false,
        py::arg("seed") = py::none(), py::arg("nominal_delta_v_mps") = 0.0, py::arg("nominal_plan_latency_s") = 0.0,
        py::arg("wall_time_s") = 0.0, py::arg("jobs") = 1, py::arg("run_index") = -1, py::arg("shard_k") = 0,
        py::arg("shard_n") = 1,
        "The campaign JSON (as a dict) of per-run records, by the library's summarize() and the CLI's writer.");
  m.attr("RUNS_CSV_HEADER") = std::string(io::kRunsHeader);
}

}  // namespace sbmpo::python
