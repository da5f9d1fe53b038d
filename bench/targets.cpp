// bench/targets: measures, in one run, each speed and quality target of the spacecraft issue
// (scenarios (a) and (b) of the paper's section IV) and writes the table into bench/RESULTS.md
// between the "targets" markers.
//
//   targets [--repeats N] [--layouts N] [--no-results] [--update-results]
//
// Every plan is timed by Result::planning_time_s after one warm-up plan on the same configured
// planner (its pools touched), single thread, the library's default settings unless a row says
// otherwise. Each figure is a median over the runs of this invocation.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_report.hpp"
#include "rendezvous_problem.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using bench::format;
using bench::median;

struct Args {
  int repeats = 5;
  int layouts = 20;
  bool results = true;
  bool update_results = false;  //!< --update-results: also bench/RESULTS.md
};

//! The final state of `r` replayed from its start with `substeps` RK4 sub-steps per row, through
//! the obstacle-free model (the replay checks arrival, not collisions).
sc::State replay(const sc::SpacecraftParams& p, const sbmpo::Result<sc::State, sc::Control>& r,
                 int substeps) {
  const sc::SpacecraftModel<> m(p);
  sc::State x = r.states.front();
  for (std::size_t i = 0; i < r.controls.size(); ++i)
    x = m.step(x, r.controls[i], r.times_s[i + 1] - r.times_s[i], substeps);
  return x;
}

struct Timed {
  bench::SbmpoRun run;
  double median_time_ms = 0.0;
};

//! Warm up once, then plan `repeats` times; the run is the last one (plans are deterministic).
Timed timed_plan(bench::SbmpoRendezvous& p, int repeats) {
  p.plan();
  std::vector<double> t;
  Timed out;
  for (int i = 0; i < repeats; ++i) {
    out.run = p.plan();
    t.push_back(out.run.time_s * 1e3);
  }
  out.median_time_ms = median(t);
  return out;
}

struct LayoutStats {
  int solved = 0, total = 0;
  double median_time_ms = NAN, median_path_m = NAN, median_duration_s = NAN, median_nodes = NAN;
  double worst_time_ms = NAN;
};

LayoutStats run_layouts(int layouts, int repeats, bool imminent, bool connection,
                        const sc::RendezvousSettings* tuning) {
  std::vector<double> times, paths, durations, nodes;
  LayoutStats st;
  for (int k = 1; k <= layouts; ++k) {
    bench::Rendezvous s = bench::scenario_b(static_cast<std::uint64_t>(k));
    if (tuning != nullptr) s.settings = *tuning;
    s.settings.objective = sc::Objective::MinTime;
    s.imminent_collision = imminent;
    s.settings.analytic_connection = connection;
    s.settings.time_budget_s = 10.0;
    bench::SbmpoRendezvous p(s);
    if (!p.ok()) continue;
    const Timed t = timed_plan(p, repeats);
    ++st.total;
    nodes.push_back(static_cast<double>(t.run.nodes));
    if (!t.run.solved) continue;
    ++st.solved;
    times.push_back(t.median_time_ms);
    paths.push_back(t.run.path_length_m);
    durations.push_back(t.run.duration_s);
  }
  st.median_time_ms = median(times);
  st.median_path_m = median(paths);
  st.median_duration_s = median(durations);
  st.median_nodes = median(nodes);
  if (!times.empty()) {
    st.worst_time_ms = times[0];
    for (double v : times) st.worst_time_ms = std::max(st.worst_time_ms, v);
  }
  return st;
}

const char* verdict(bool met) { return met ? "**met**" : "**missed**"; }

}  // namespace

namespace sc = sbmpo::spacecraft;

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) a.repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--layouts") && i + 1 < argc) a.layouts = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-results")) a.results = false;
    else if (!std::strcmp(argv[i], "--update-results")) a.update_results = true;
    else {
      std::fprintf(stderr, "usage: targets [--repeats N] [--layouts N] [--no-results] [--update-results]\n");
      return 2;
    }
  }
  if (a.repeats < 1 || a.layouts < 1) {
    std::fprintf(stderr, "targets: --repeats and --layouts must be >= 1\n");
    return 2;
  }
  std::string md;
  const double kDeg = bench::kDeg;

  // (a) uncluttered, minimum distance, default tolerances.
  bench::Rendezvous sa = bench::scenario_a();
  bench::SbmpoRendezvous pa(sa);
  const Timed ta = timed_plan(pa, a.repeats);
  // (a) with docking-grade tolerances, and its replay with a 16x finer integrator.
  bench::Rendezvous sd = bench::scenario_a();
  sd.goal = bench::docking_goal();
  bench::SbmpoRendezvous pd(sd);
  const Timed td = timed_plan(pd, a.repeats);
  sc::RendezvousPlanner<bench::Env> vd;  // a planner of our own, to get the trajectory
  vd.configure(sd.vehicle, sd.goal, bench::environment_for(sd), sd.settings);
  const auto& rd = vd.plan(sd.start);
  const sc::State xd = replay(sd.vehicle, rd, 16);
  const sc::GoalErrors ed = sd.goal.errors(xd);
  const bool docking_ok = rd.solved() && sd.goal.contains(xd);
  // Minimum time, uncluttered.
  bench::Rendezvous st = bench::scenario_a();
  st.settings.objective = sc::Objective::MinTime;
  st.name = "uncluttered_min_time";
  bench::SbmpoRendezvous pt(st);
  const Timed tt = timed_plan(pt, a.repeats);
  const double bound_s = 2.0 * std::sqrt(111.2 / 0.01);  // slowest axis, aligned, rest to rest
  // (a) by the sampled search alone (the paper's method), with a paper-like coarse tuning.
  bench::Rendezvous sp = bench::scenario_a();
  sp.settings.analytic_connection = false;
  sp.settings.heuristic_weight = 3.0;
  sp.settings.grid_position_m = 5.0;
  sp.settings.grid_velocity_mps = 0.2;
  sp.settings.grid_quaternion = 0.2;
  sp.settings.grid_angular_velocity_radps = 0.05;
  sp.settings.max_nodes = 1000000;
  sp.settings.max_iterations = 1000000;
  sp.settings.time_budget_s = 30.0;
  bench::SbmpoRendezvous pp(sp);
  const Timed tp = timed_plan(pp, 1);
  bench::Rendezvous spt = sp;
  spt.settings.objective = sc::Objective::MinTime;
  bench::SbmpoRendezvous ppt(spt);
  const Timed tpt = timed_plan(ppt, a.repeats);

  // (b) over the seeded layouts, eq. (10) on (default) and off; and without the connection.
  const LayoutStats lb = run_layouts(a.layouts, a.repeats, true, true, nullptr);
  const LayoutStats lo = run_layouts(a.layouts, a.repeats, false, true, nullptr);
  const LayoutStats ln = run_layouts(a.layouts, 1, true, false, nullptr);
  const LayoutStats lc = run_layouts(a.layouts, 1, true, false, &sp.settings);

  const bench::Machine m = bench::machine();
  md += format("## Spacecraft targets (%s)\n\n", bench::now_string().c_str());
  md += format("Command: `bench/targets --repeats %d --layouts %d` — machine: %s, %d logical CPUs — "
               "commit %s. Single thread, Release; each time is the median of %d plans after a "
               "warm-up plan on the same configured planner. Library default settings "
               "(RendezvousSettings{}) unless a row says otherwise; goal tolerances 1 m, 0.05 m/s, "
               "5 deg, 0.5 deg/s unless docking grade; 0.5 m clearance.\n\n",
               a.repeats, a.layouts, m.cpu_model.c_str(), m.cores,
               bench::git_commit(SBMPO_BENCH_SOURCE_DIR).c_str(), a.repeats);
  md += "| target | paper | measured | verdict |\n|---|---|---|---|\n";
  md += format("| (a) path <= 174.02 m, plan <= 5 ms | 174.02 m, 483 ms | %s: %.2f m in %.3f ms (%lld nodes, %d connected segments) | %s |\n",
               ta.run.status, ta.run.path_length_m, ta.median_time_ms, static_cast<long long>(ta.run.nodes),
               ta.run.connected_segments,
               verdict(ta.run.solved && ta.run.path_length_m <= 174.02 && ta.median_time_ms <= 5.0));
  md += format("| (b) %d layouts of 7 spheres: all solved, median path <= 179.23 m, median plan <= 25 ms | 179.23 m, 2233 ms (one layout) | %d/%d solved; median path %.2f m; median plan %.2f ms (slowest %.1f ms); median duration %.1f s; median nodes %.0f | %s |\n",
               a.layouts, lb.solved, lb.total, lb.median_path_m, lb.median_time_ms, lb.worst_time_ms,
               lb.median_duration_s, lb.median_nodes,
               verdict(lb.solved == lb.total && lb.median_path_m <= 179.23 && lb.median_time_ms <= 25.0));
  md += format("| minimum time, uncluttered: duration within 5 %% of %.1f s | - | %s: %.2f s (%.2f %% over), %.2f m, %.3f ms | %s |\n",
               bound_s, tt.run.status, tt.run.duration_s, 100.0 * (tt.run.duration_s / bound_s - 1.0),
               tt.run.path_length_m, tt.median_time_ms,
               verdict(tt.run.solved && tt.run.duration_s <= 1.05 * bound_s));
  md += format("| docking grade (0.1 m, 0.01 m/s, 1 deg, 0.01 deg/s): (a) plans in <= 50 ms and the replay meets them | - | %s in %.3f ms; replayed with 16x finer RK4: %.1e m, %.1e m/s, %.1e deg, %.1e deg/s | %s |\n",
               td.run.status, td.median_time_ms, ed.position_m, ed.velocity_mps, ed.attitude_rad / kDeg,
               ed.angular_velocity_radps / kDeg, verdict(docking_ok && td.median_time_ms <= 50.0));
  {
    // Node generations (sample + RK4 step + cost + grid lookup, and heap push when stored) per
    // second inside a real plan: the sampled search of the uncluttered min-time row below.
    const double gens = static_cast<double>(tpt.run.iterations) * spt.settings.samples_per_expansion;
    const double rate = gens / (tpt.median_time_ms * 1e-3);
    md += format("| throughput >= 3 M node generations / s per core | - | %.2f M/s inside a plan (%.0f generations in %.1f ms: the search-only min-time row below); microbenchmark `BM_NodeGeneration` in the table above | %s |\n\n",
                 rate * 1e-6, gens, tpt.median_time_ms, verdict(tpt.run.iterations > 0 && rate >= 3e6));
  }

  md += "Without the analytic connection (the paper's steps 1-6 alone):\n\n";
  md += "| run | status | path (m) | duration (s) | plan (ms) | iterations | nodes |\n|---|---|---|---|---|---|---|\n";
  md += format("| (a) min distance, defaults | see compare | | | | | |\n");
  md += format("| (a) min distance, weight 3, grid 5 m / 0.2 m/s / 0.2 / 0.05 rad/s | %s | %.2f | %.1f | %.1f | %lld | %lld |\n",
               tp.run.status, tp.run.path_length_m, tp.run.duration_s, tp.median_time_ms,
               static_cast<long long>(tp.run.iterations), static_cast<long long>(tp.run.nodes));
  md += format("| uncluttered min time, same tuning | %s | %.2f | %.1f | %.1f | %lld | %lld |\n",
               tpt.run.status, tpt.run.path_length_m, tpt.run.duration_s, tpt.median_time_ms,
               static_cast<long long>(tpt.run.iterations), static_cast<long long>(tpt.run.nodes));
  md += format("| (b) %d layouts, defaults, connection off | %d/%d solved | %.2f (median) | %.1f | %.1f (median) | | %.0f (median) |\n",
               a.layouts, ln.solved, ln.total, ln.median_path_m, ln.median_duration_s, ln.median_time_ms,
               ln.median_nodes);
  md += format("| (b) %d layouts, weight 3 and the coarse grid above, connection off | %d/%d solved | %.2f (median) | %.1f | %.1f (median) | | %.0f (median) |\n\n",
               a.layouts, lc.solved, lc.total, lc.median_path_m, lc.median_duration_s, lc.median_time_ms,
               lc.median_nodes);

  md += "Imminent collision detection (eq. 10) on scenario (b), same layouts:\n\n";
  md += "| eq. (10) | solved | median plan (ms) | median nodes | median path (m) | median duration (s) |\n|---|---|---|---|---|---|\n";
  md += format("| on: doomed vertices pruned, a = norm(max thrust) / mass (default) | %d/%d | %.2f | %.0f | %.2f | %.1f |\n", lb.solved, lb.total,
               lb.median_time_ms, lb.median_nodes, lb.median_path_m, lb.median_duration_s);
  md += format("| off | %d/%d | %.2f | %.0f | %.2f | %.1f |\n\n", lo.solved, lo.total,
               lo.median_time_ms, lo.median_nodes, lo.median_path_m, lo.median_duration_s);
  md += "Eq. (10) applies to sampled vertices only: the edges of an analytic connection are a complete, "
        "collision-checked trajectory to the goal, so they are checked for collision alone "
        "(SpacecraftModel::propagate_connection).\n\n";

  std::fputs(md.c_str(), stdout);
  if (a.results &&
      !bench::publish_section("targets", md, a.update_results)) {
    std::fprintf(stderr, "targets: cannot write RESULTS.md\n");
    return 1;
  }
  return 0;
}
