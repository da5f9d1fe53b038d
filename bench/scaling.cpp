// Scaling sweep: how sbmpo's planning time and node count grow with the number of obstacles
// (0, 7, 25, 100 spheres in the corridor), the distance to the goal (50, 150, 500 m) and the
// number of samples per expansion. Planner and goal: those of scenario (b) (rendezvous_problem.hpp).
//
//   scaling [--quick] [--seeds N] [--budget S] [--outdir DIR] [--no-results] [--update-results] [--no-plot]
//
// Writes DIR/scaling.csv and DIR/scaling.md (default DIR: bench/results), a PNG through
// bench/plot_scaling.py (Debian's python3-matplotlib), and replaces the "scaling" section of
// bench/RESULTS.md.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_report.hpp"
#include "rendezvous_problem.hpp"

#ifndef SBMPO_BENCH_SOURCE_DIR
#define SBMPO_BENCH_SOURCE_DIR "bench"
#endif

namespace {

struct Point {
  std::string sweep;  // "obstacles", "distance", "samples"
  double value = 0;   // the swept quantity
  bool connect = true;
  std::vector<bench::SbmpoRun> runs;
};

bench::SbmpoRun run_once(bench::Rendezvous s, std::uint64_t seed, double budget_s) {
  s.settings.seed = seed;
  s.settings.time_budget_s = budget_s;
  bench::SbmpoRendezvous p(s);
  if (!p.ok()) {
    std::fprintf(stderr, "invalid settings: %s\n", p.invalid_parameter());
    std::exit(2);
  }
  return p.plan();
}

bench::Rendezvous with_corridor(int spheres, double distance_m) {
  bench::Rendezvous s = bench::scenario_b();
  s.start = bench::paper_start(distance_m);
  s.spheres = bench::corridor_spheres(spheres, 2013, s.start.segment<3>(bench::sc::kPos),
                                      s.goal.position_m);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, write_results = true, update_results = false, plot = true;
  int seeds = 3;
  double budget_s = 20.0;
  std::string outdir = std::string(SBMPO_BENCH_BINARY_DIR) + "/results";
  std::string cmdline = "bench/scaling";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    cmdline += " " + a;
    if (a == "--quick") quick = true;
    else if (a == "--no-results") write_results = false;
    else if (a == "--update-results") update_results = true;
    else if (a == "--no-plot") plot = false;
    else if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]), cmdline += std::string(" ") + argv[i];
    else if (a == "--budget" && i + 1 < argc) budget_s = std::atof(argv[++i]), cmdline += std::string(" ") + argv[i];
    else if (a == "--outdir" && i + 1 < argc) outdir = argv[++i], cmdline += std::string(" ") + argv[i];
    else {
      std::fprintf(stderr, "usage: scaling [--quick] [--seeds N] [--budget S] [--outdir DIR] "
                           "[--no-results] [--no-plot]\n");
      return 2;
    }
  }
  if (quick) {
    seeds = 1;
    budget_s = 3.0;
  }
  const double paper_distance = bench::paper_start().segment<3>(bench::sc::kPos).norm();

  std::vector<Point> points;
  for (int n : {0, 7, 25, 100}) {
    for (bool connect : {true, false}) {
      if (quick && !connect) continue;
      Point p{"obstacles", static_cast<double>(n), connect, {}};
      for (int seed = 1; seed <= seeds; ++seed) {
        bench::Rendezvous s = with_corridor(n, 0.0);
        s.settings.analytic_connection = connect;
        p.runs.push_back(run_once(s, static_cast<std::uint64_t>(seed), budget_s));
      }
      points.push_back(p);
    }
  }
  for (double d : {50.0, 150.0, 500.0}) {
    Point p{"distance", d, true, {}};
    for (int seed = 1; seed <= seeds; ++seed)
      p.runs.push_back(run_once(with_corridor(7, d), static_cast<std::uint64_t>(seed), budget_s));
    points.push_back(p);
  }
  for (int k : {8, 16, 24, 48}) {
    Point p{"samples", static_cast<double>(k), true, {}};
    for (int seed = 1; seed <= seeds; ++seed) {
      bench::Rendezvous s = bench::scenario_b();
      s.settings.samples_per_expansion = k;
      p.runs.push_back(run_once(s, static_cast<std::uint64_t>(seed), budget_s));
    }
    points.push_back(p);
  }

  if (!bench::make_dirs(outdir)) {
    std::fprintf(stderr, "cannot create %s\n", outdir.c_str());
    return 1;
  }
  const std::string csv_path = outdir + "/scaling.csv";
  std::ofstream csv(csv_path);
  csv << "sweep,value,analytic_connection,seed,solved,status,time_s,nodes,iterations,cost,"
         "path_length_m,duration_s,connected_segments\n";
  std::string md;
  md += "| sweep | value | analytic connection | solved | median time (ms) | median nodes | "
        "median iterations | median cost |\n|---|---|---|---|---|---|---|---|\n";
  std::printf("%-10s %8s %5s %7s %12s %10s %10s %10s\n", "sweep", "value", "conn", "solved",
              "time_ms", "nodes", "iters", "cost");
  for (const Point& p : points) {
    std::vector<double> t, nodes, iters, cost;
    int solved = 0;
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
      const bench::SbmpoRun& r = p.runs[i];
      csv << p.sweep << ',' << p.value << ',' << (p.connect ? 1 : 0) << ',' << (i + 1) << ','
          << (r.solved ? 1 : 0) << ',' << r.status << ',' << r.time_s << ',' << r.nodes << ','
          << r.iterations << ',' << r.cost << ',' << r.path_length_m << ',' << r.duration_s << ','
          << r.connected_segments << '\n';
      t.push_back(r.time_s * 1e3);
      nodes.push_back(static_cast<double>(r.nodes));
      iters.push_back(static_cast<double>(r.iterations));
      if (r.solved) {
        ++solved;
        cost.push_back(r.cost);
      }
    }
    const std::string value = p.sweep == "distance" ? bench::format("%.0f m", p.value)
                                                    : bench::format("%.0f", p.value);
    md += bench::format("| %s | %s | %s | %d/%zu | %.1f | %.0f | %.0f | %s |\n", p.sweep.c_str(),
                        value.c_str(), p.connect ? "on" : "off", solved, p.runs.size(),
                        bench::median(t), bench::median(nodes), bench::median(iters),
                        cost.empty() ? "-" : bench::format("%.1f s", bench::median(cost)).c_str());
    std::printf("%-10s %8.0f %5s %3d/%-3zu %12.1f %10.0f %10.0f %10s\n", p.sweep.c_str(), p.value,
                p.connect ? "on" : "off", solved, p.runs.size(), bench::median(t),
                bench::median(nodes), bench::median(iters),
                cost.empty() ? "-" : bench::format("%.1f", bench::median(cost)).c_str());
  }
  csv.close();
  std::ofstream(outdir + "/scaling.md") << md;

  std::string png_note;
  if (plot) {
    const std::string png = outdir + "/scaling.png";
    const std::string cmd = std::string("/usr/bin/python3 '") + SBMPO_BENCH_SOURCE_DIR +
                            "/plot_scaling.py' '" + csv_path + "' '" + png + "'";
    if (std::system(cmd.c_str()) == 0) png_note = "Plot: `" + png + "` (bench/plot_scaling.py).\n";
    else std::fprintf(stderr, "plotting failed (needs /usr/bin/python3 with matplotlib)\n");
  }

  if (write_results) {
    const bench::Machine m = bench::machine();
    std::string body = "## Scaling sweep (" + bench::now_string() + ")\n\n";
    body += "Command: `" + cmdline + "` — machine: " + m.cpu_model + ", " +
            std::to_string(m.cores) + " logical CPUs — commit " +
            bench::git_commit(SBMPO_BENCH_SOURCE_DIR) + ".\n\n";
    body += bench::format(
        "Scenario (b)'s planner and goal (rendezvous_problem.hpp), %d seed(s) per point, %.0f s "
        "budget per plan. Obstacles: spheres of radius 1.5-4 m within 15 m of the %.0f m "
        "start-goal line (seed 2013); distance: the paper's start direction scaled, 7 such "
        "spheres; samples: the 7 spheres of scenario (b). Times are wall clock on a shared "
        "machine: medians of this run only.\n\n",
        seeds, budget_s, paper_distance);
    body += md + "\n" + png_note + "CSV: `" + csv_path + "`.\n";
    if (!bench::publish_section(quick ? "scaling-quick" : "scaling", body, update_results)) return 1;
  }
  return 0;
}
