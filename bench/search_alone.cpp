//! @file search_alone.cpp
//! Experiment driver: the paper's scenarios (a) and (b) planned by the sampled search, with
//! settings overridden from the command line (key=value), over seeds / layouts.
//!   search_alone a|b|b-dist N [key=value ...]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "rendezvous_problem.hpp"

namespace sc = sbmpo::spacecraft;

static double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

static void apply(sc::RendezvousSettings& s, const std::string& k, const std::string& v) {
  const double d = std::atof(v.c_str());
  const int i = std::atoi(v.c_str());
  if (k == "connect") s.analytic_connection = i != 0;
  else if (k == "guided") s.guided_samples = i;
  else if (k == "aim") s.aim_offset = d;
  else if (k == "samples") s.samples_per_expansion = i;
  else if (k == "corners") s.corner_samples = i;
  else if (k == "step") s.step_s = d;
  else if (k == "min_step") s.min_step_s = d;
  else if (k == "frac") s.step_fraction = d;
  else if (k == "coarse") s.grid_coarsening_m = d;
  else if (k == "levels") s.max_grid_level = i;
  else if (k == "w") s.heuristic_weight = d;
  else if (k == "wf") s.final_weight = d;
  else if (k == "improve") s.improve_iterations = i;
  else if (k == "gen") s.goal_check_on_generation = i != 0;
  else if (k == "gp") s.grid_position_m = d;
  else if (k == "gv") s.grid_velocity_mps = d;
  else if (k == "gq") s.grid_quaternion = d;
  else if (k == "gw") s.grid_angular_velocity_radps = d;
  else if (k == "iters") s.max_iterations = i;
  else if (k == "nodes") s.max_nodes = i;
  else if (k == "budget") s.time_budget_s = d;
  else if (k == "aligned") s.heuristic_assume_aligned = i != 0;
  else if (k == "eq10") s.imminent_collision = i != 0;
  else if (k == "bound") s.obstacle_bound = i != 0;
  else if (k == "bound_cell") s.obstacle_bound_cell_m = d;
  else if (k == "bound_cells") s.obstacle_bound_max_cells = i;
  else { std::fprintf(stderr, "unknown key %s\n", k.c_str()); std::exit(2); }
}

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string which = argv[1];
  const int n = std::atoi(argv[2]);
  std::vector<double> times, costs, paths, nodes;
  int solved = 0;
  for (int seed = 1; seed <= n; ++seed) {
    bench::Rendezvous s = which == "a" ? bench::scenario_a() : bench::scenario_b(static_cast<std::uint64_t>(seed));
    if (which == "b-dist") s.settings.objective = sc::Objective::MinDistance;
    if (which == "t") { s = bench::scenario_a(); s.settings.objective = sc::Objective::MinTime; }
    s.settings.seed = static_cast<std::uint64_t>(seed);
    s.settings.analytic_connection = false;
    bool eq10 = s.imminent_collision;
    for (int a = 3; a < argc; ++a) {
      const char* eq = std::strchr(argv[a], '=');
      if (!eq) return 2;
      apply(s.settings, std::string(argv[a], static_cast<std::size_t>(eq - argv[a])), std::string(eq + 1));
    }
    s.imminent_collision = s.settings.imminent_collision && eq10;
    bench::SbmpoRendezvous p(s);
    if (!p.ok()) { std::fprintf(stderr, "configure: %s\n", p.invalid_parameter()); return 2; }
    const bench::SbmpoRun r = p.plan();
    if (std::getenv("IMPROVE")) {
      for (const auto& im : p.last().improvements)
        std::printf("  improvement t=%.3f s cost=%.2f it=%lld\n", im.time_s, im.cost, (long long)im.iterations);
    }
    if (std::getenv("DUMP")) {
      const auto& res = p.last();
      for (std::size_t i = 0; i < res.states.size(); ++i) {
        const auto& x = res.states[i];
        std::printf("  t=%6.1f r=(%7.2f %7.2f %7.2f) v=(%6.3f %6.3f %6.3f) |w|=%.4f att=%.1f u=(%5.2f %5.2f %5.2f | %6.3f %6.3f %6.3f)\n", res.times_s[i], x[0], x[1], x[2], x[3], x[4], x[5],
                    x.segment<3>(10).norm(), 2 * std::acos(std::min(1.0, std::fabs(x[6]))) * 57.3,
                    i < res.controls.size() ? res.controls[i][0] : 0.0, i < res.controls.size() ? res.controls[i][1] : 0.0, i < res.controls.size() ? res.controls[i][2] : 0.0,
                    i < res.controls.size() ? res.controls[i][3] : 0.0, i < res.controls.size() ? res.controls[i][4] : 0.0, i < res.controls.size() ? res.controls[i][5] : 0.0);
      }
    }
    std::printf("seed %2d %-18s t=%.3f s cost=%.2f path=%.2f dur=%.1f nodes=%lld it=%lld err=(%.2f m %.3f m/s %.1f deg %.2f deg/s)\n", seed,
                r.status, r.time_s, r.cost, r.path_length_m, r.duration_s, (long long)r.nodes,
                (long long)r.iterations, r.errors.position_m, r.errors.velocity_mps,
                r.errors.attitude_rad * 57.29578, r.errors.angular_velocity_radps * 57.29578);
    if (r.solved) {
      ++solved;
      times.push_back(r.time_s);
      costs.push_back(r.cost);
      paths.push_back(r.path_length_m);
      nodes.push_back(static_cast<double>(r.nodes));
    }
  }
  std::printf("SUMMARY %s: solved %d/%d, median time %.3f s, median cost %.2f, median path %.2f m, median nodes %.0f\n",
              which.c_str(), solved, n, median(times), median(costs), median(paths), median(nodes));
  return 0;
}
