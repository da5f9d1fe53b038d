//! Replan latency with a warm start against a cold one, on the same states: a closed-loop
//! campaign (spacecraft/closed_loop.hpp) on a scenario with a closed_loop block, in which every
//! in-flight replan is preceded by a cold plan from the same navigation estimate with the same
//! budget (ClosedLoopOptions::cold_probe; the run flies the warm plan). Prints and writes
//! OUTDIR/replan_latency.md: latency median / p99 / max for both, solved counts.
//!
//!   replan_latency SCENARIO.yaml [--runs N] [--jobs J] [--outdir DIR]
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

template <class Dyn>
int run(const sbmpo::io::LoadedScenario& s, const Dyn& dyn, int runs, int jobs, const std::string& outdir) {
  const auto& cl = *s.closed_loop;
  const sc::Problem& problem = s.problem;
  sc::ObstacleField env;
  if (auto e = sc::make_obstacle_field(problem, env)) {
    std::fprintf(stderr, "%s: %s\n", e.field.c_str(), e.message.c_str());
    return 2;
  }
  sc::RendezvousPlanner<sc::ObstacleField, Dyn> nominal_planner;
  if (auto e = nominal_planner.configure(problem, env, dyn)) {
    std::fprintf(stderr, "%s: %s\n", e.field.c_str(), e.message.c_str());
    return 2;
  }
  const auto nominal = nominal_planner.plan(problem.start);
  if (!nominal.solved()) {
    std::fprintf(stderr, "no nominal plan\n");
    return 1;
  }
  sc::Problem truth_problem = problem;
  truth_problem.planner.clearance_m = 0.0;
  sc::ObstacleField truth;
  (void)sc::make_obstacle_field(truth_problem, truth);
  sc::Problem rp_problem = problem;
  rp_problem.planner.time_budget_s = cl.replan_budget_s;
  rp_problem.goal.tolerance.position_m *= cl.replan_goal_scale;
  rp_problem.goal.tolerance.velocity_mps *= cl.replan_goal_scale;
  rp_problem.goal.tolerance.attitude_rad *= cl.replan_goal_scale;
  rp_problem.goal.tolerance.angular_velocity_radps *= cl.replan_goal_scale;

  constexpr double deg = 3.14159265358979323846 / 180.0;
  const auto& d = cl.dispersions;
  sc::ClosedLoopOptions opt;
  opt.dispersions = {d.start_position_m, d.start_velocity_mps, d.start_attitude_deg * deg,
                     d.start_angular_velocity_deg_s * deg, d.navigation_position_m, d.navigation_velocity_mps,
                     d.navigation_attitude_deg * deg, d.navigation_angular_velocity_deg_s * deg, d.thrust_scale,
                     d.thrust_misalignment_deg * deg, d.torque_scale};
  opt.replan_every_s = cl.replan_every_s;
  opt.replan_budget_s = cl.replan_budget_s;
  opt.cold_probe = true;
  opt.record_trajectory = false;

  std::vector<sc::RunOutcome> out(static_cast<std::size_t>(runs));
  std::atomic<int> next{0};
  auto worker = [&]() {
    sc::RendezvousPlanner<sc::ObstacleField, Dyn> planner;
    if (planner.configure(rp_problem, env, dyn)) return;
    sc::Replanner<sc::ObstacleField, Dyn> rp(planner);
    for (int k; (k = next.fetch_add(1)) < runs;)
      out[static_cast<std::size_t>(k)] =
          sc::simulate_run(rp, nominal, problem.start, problem.spacecraft, problem.goal, problem.planner.model, dyn,
                           truth, opt, sc::run_seed(cl.seed, static_cast<std::uint64_t>(k)), k);
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  std::vector<double> warm, cold;
  int warm_unsolved = 0, cold_unsolved = 0, ok = 0;
  for (const auto& r : out) {
    warm.insert(warm.end(), r.replan_latency_s.begin(), r.replan_latency_s.end());
    cold.insert(cold.end(), r.cold_latency_s.begin(), r.cold_latency_s.end());
    warm_unsolved += r.replans_unsolved;
    cold_unsolved += r.cold_unsolved;
    ok += r.success ? 1 : 0;
  }
  const sc::Spread w = sc::spread(warm), c = sc::spread(cold);
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "| %s (%s), %d runs, %zu in-flight replans, budget %.0f ms | median ms | p99 ms | max ms | unsolved |\n"
                "|---|---|---|---|---|\n"
                "| warm start (remainder of the flown plan) | %.3f | %.3f | %.3f | %d |\n"
                "| cold (no warm start), same states | %.3f | %.3f | %.3f | %d |\n"
                "\nruns succeeded (flying the warm plans): %d/%d\n",
                problem.name.c_str(), Dyn::kName, runs, warm.size(), cl.replan_budget_s * 1e3, w.p50 * 1e3,
                w.p99 * 1e3, w.max * 1e3, warm_unsolved, c.p50 * 1e3, c.p99 * 1e3, c.max * 1e3, cold_unsolved, ok,
                runs);
  std::fputs(buf, stdout);
  if (!outdir.empty()) {
    std::ofstream f(outdir + "/replan_latency_" + problem.name + ".md");
    f << buf;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, outdir = ".";
  int runs = 100, jobs = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--jobs" && i + 1 < argc) jobs = std::atoi(argv[++i]);
    else if (a == "--outdir" && i + 1 < argc) outdir = argv[++i];
    else scenario = a;
  }
  if (scenario.empty() || runs < 1 || jobs < 1) {
    std::fprintf(stderr, "usage: replan_latency SCENARIO.yaml [--runs N] [--jobs J] [--outdir DIR]\n");
    return 2;
  }
  sbmpo::io::LoadedScenario s;
  try {
    s = sbmpo::io::read_scenario(scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (!s.closed_loop) {
    std::fprintf(stderr, "%s: closed_loop: missing\n", scenario.c_str());
    return 2;
  }
  if (s.problem.dynamics.model == sc::DynamicsChoice::Model::Hcw)
    return run(s, sc::Hcw(s.problem.dynamics.mean_motion_radps, s.problem.dynamics.gravity_gradient), runs, jobs,
               outdir);
  return run(s, sc::FreeSpace{}, runs, jobs, outdir);
}
