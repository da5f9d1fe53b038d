//! @file main.cpp
//! sbmpo-plan: plan spacecraft rendezvous scenarios from YAML files.
//!
//!   sbmpo-plan SCENARIO.yaml [--out F.csv] [--summary F.json] [--plot F.png] [--partial]
//!              [--quiet] [--seed N]
//!   sbmpo-plan batch SCENARIO.yaml... [--jobs N] [--shard K/N] [--out results.csv] [--quiet]
//!              [--seed N]
//!
//! Exit codes: 0 solved (batch: all solved), 1 no solution within the limits (batch: at least
//! one unsolved, none invalid), 2 invalid input, bad usage, or an output that cannot be written.
//!
//! Stale outputs: once the arguments are understood, every output path of the run (the CSV, the
//! summary, the plot) is removed before the scenario is even read, and each output is then
//! written to a temporary file in the same directory and renamed into place. So whatever way
//! the run fails (bad scenario, no solution without --partial, a crash, Ctrl-C), what is left
//! at an output path is either nothing or a complete file of this run. On exit 1 the summary
//! (which records the failure) is still written; the CSV and the plot only with --partial.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "output.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "sbmpo/version.hpp"

extern char** environ;

namespace cli = sbmpo::cli;

namespace {

constexpr int kExitSolved = 0;
constexpr int kExitNoSolution = 1;
constexpr int kExitInvalid = 2;

const char* const kUsage =
    "usage: sbmpo-plan SCENARIO.yaml [--out F.csv] [--summary F.json] [--plot F.png]\n"
    "                  [--partial] [--quiet] [--seed N]\n"
    "       sbmpo-plan batch SCENARIO.yaml... [--jobs N] [--shard K/N] [--out results.csv]\n"
    "                  [--quiet] [--seed N]\n"
    "       sbmpo-plan --help | --version\n";

void print_help() {
  std::cout << kUsage << R"(
Plan a 6-DOF spacecraft rendezvous with Sampling-Based Model Predictive Optimization.

Single scenario:
  --out F.csv       trajectory CSV (default: the scenario's name with .csv, beside it)
                    header t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz
                    (SI; q body->target, scalar first; omega, u, tau in the body frame;
                    row i's control is held over [t_i, t_i+1), the last row's is zero)
  --summary F.json  JSON summary (written on exit 0 and 1)
  --plot F.png      draw the path and the profiles (needs /usr/bin/python3 with matplotlib)
  --partial         on no solution, still write the best partial path (CSV and plot)
  --quiet           no progress line on stderr
  --seed N          override planner.seed

Batch (one CSV row per scenario, in input order):
  --jobs N          plan N scenarios at a time, one planner per thread (default 1)
  --shard K/N       take scenarios K, K+N, K+2N, ... (K from 0), e.g. for Slurm job arrays:
                    --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT
  --out F.csv       results file (default: stdout)
  Merge shards: head -n1 shard-0.csv > all.csv && tail -q -n +2 shard-*.csv >> all.csv

Exit codes: 0 solved, 1 no solution within the limits (batch: some unsolved),
            2 invalid input, usage, or an output that cannot be written.
Errors are one line on stderr: FILE: KEY.PATH: MESSAGE (syntax errors FILE:LINE:COL: ...).
)";
}

[[noreturn]] void usage_error(const std::string& msg) {
  std::cerr << "sbmpo-plan: " << msg << "\n" << kUsage;
  std::exit(kExitInvalid);
}

//! Split "--key=value" into key and value; plain "--key" has no value.
struct Arg {
  std::string key;
  std::optional<std::string> inline_value;
};

Arg split_arg(const std::string& a) {
  const auto eq = a.find('=');
  if (a.rfind("--", 0) == 0 && eq != std::string::npos) return {a.substr(0, eq), a.substr(eq + 1)};
  return {a, std::nullopt};
}

std::string suggest_option(const std::string& opt, std::initializer_list<const char*> known) {
  std::string best;
  std::size_t best_d = 4;
  for (const char* k : known) {
    const std::size_t d = cli::edit_distance(opt, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

std::uint64_t parse_seed(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    usage_error("--seed expects a non-negative integer, got '" + s + "'");
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) usage_error("--seed is out of range: '" + s + "'");
  return v;
}

int parse_positive_int(const std::string& s, const char* what) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    usage_error(std::string(what) + " expects a positive integer, got '" + s + "'");
  const long v = std::strtol(s.c_str(), nullptr, 10);
  if (v < 1 || v > 4096) usage_error(std::string(what) + " must be between 1 and 4096, got " + s);
  return static_cast<int>(v);
}

std::string default_csv_path(const std::string& scenario) {
  const auto slash = scenario.find_last_of('/');
  const auto dot = scenario.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash + 1))
    return scenario.substr(0, dot) + ".csv";
  return scenario + ".csv";
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return a == b;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string p(buf);
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

//! The plot script: $SBMPO_PLOT_SCRIPT, the source tree, the install prefix, or beside the
//! executable's ../share.
std::string find_plot_script() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SBMPO_PLOT_SCRIPT")) candidates.emplace_back(env);
#ifdef SBMPO_SOURCE_DIR
  candidates.emplace_back(std::string(SBMPO_SOURCE_DIR) + "/scripts/plot_trajectory.py");
#endif
#ifdef SBMPO_INSTALL_DATADIR
  candidates.emplace_back(std::string(SBMPO_INSTALL_DATADIR) + "/scripts/plot_trajectory.py");
#endif
  candidates.push_back(executable_dir() + "/../share/sbmpo/scripts/plot_trajectory.py");
  for (const std::string& c : candidates)
    if (is_file(c)) return c;
  return {};
}

//! Run argv without a shell; returns the exit status, or -1 if it could not be started.
int run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

//! Draw `plot_path` from the CSV through scripts/plot_trajectory.py. Throws OutputError.
void make_plot(const cli::Scenario& s, const std::string& csv_path, const std::string& plot_path) {
  const std::string script = find_plot_script();
  if (script.empty())
    throw cli::OutputError("cannot draw '" + plot_path +
                           "': scripts/plot_trajectory.py not found (set SBMPO_PLOT_SCRIPT)");
  const char* py_env = std::getenv("SBMPO_PYTHON");
  const std::string python = py_env ? py_env : "/usr/bin/python3";
  const std::string scene = cli::make_temp_beside(plot_path + ".scene");
  std::string tmp;
  try {
    {
      std::ofstream os(scene);
      cli::write_scene_json(os, s);
      if (!os) throw cli::OutputError("cannot write the plot's scene file '" + scene + "'");
    }
    tmp = cli::make_temp_beside(plot_path);
    std::string fmt = "png";
    const auto dot = plot_path.find_last_of('.');
    if (dot != std::string::npos && plot_path.find('/', dot) == std::string::npos)
      fmt = plot_path.substr(dot + 1);
    const int rc = run_process({python, script, "--csv", csv_path, "--scene", scene, "--out", tmp,
                                "--format", fmt, "--title", s.name});
    ::unlink(scene.c_str());
    if (rc != 0)
      throw cli::OutputError("cannot draw '" + plot_path + "': " + python + " " + script +
                             (rc < 0 ? " could not be started" : " failed with status " + std::to_string(rc)));
    cli::commit_temp(tmp, plot_path);
  } catch (...) {
    ::unlink(scene.c_str());
    if (!tmp.empty()) ::unlink(tmp.c_str());
    throw;
  }
}

//! Progress line on stderr: only on a terminal, only once the plan has run 0.5 s, at most
//! 10 times a second.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  ~ProgressLine() { finish(); }
  cli::ProgressFn fn() {
    if (!enabled_) return {};
    return [this](const cli::ProgressInfo& p) {
      if (p.elapsed_s < 0.5 || p.elapsed_s - last_ < 0.1) return;
      last_ = p.elapsed_s;
      std::fprintf(stderr, "\r\033[Ksbmpo-plan: %lld iterations, %lld nodes, best h %.3f, %.1f s",
                   static_cast<long long>(p.iterations), static_cast<long long>(p.nodes),
                   p.best_heuristic, p.elapsed_s);
      std::fflush(stderr);
      shown_ = true;
    };
  }
  void finish() {
    if (shown_) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
      shown_ = false;
    }
  }

 private:
  bool enabled_;
  bool shown_ = false;
  double last_ = -1.0;
};

cli::SummaryInfo make_summary(const cli::Scenario& s, const cli::PlanOutcome& o) {
  cli::SummaryInfo i;
  i.scenario_file = s.file;
  i.name = s.name;
  i.status = o.status;
  i.solved = o.solved;
  i.objective = cli::to_string(s.planner.objective);
  i.cost = o.cost;
  i.iterations = o.iterations;
  i.nodes = o.nodes;
  i.planning_time_s = o.planning_time_s;
  i.seed = s.planner.seed;
  i.waypoints = o.trajectory.states.size();
  i.metrics = cli::compute_metrics(o.trajectory, s);
  return i;
}

// ---- single scenario ---------------------------------------------------------------------------

int run_single(const std::vector<std::string>& args) {
  std::string scenario_path, out, summary, plot;
  bool partial = false, quiet = false;
  std::optional<std::uint64_t> seed;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const Arg a = split_arg(args[k]);
    auto value = [&](const char* name) -> std::string {
      if (a.inline_value) return *a.inline_value;
      if (k + 1 >= args.size()) usage_error(std::string(name) + " needs a value");
      return args[++k];
    };
    if (a.key == "--out") out = value("--out");
    else if (a.key == "--summary") summary = value("--summary");
    else if (a.key == "--plot") plot = value("--plot");
    else if (a.key == "--seed") seed = parse_seed(value("--seed"));
    else if (a.key == "--partial" && !a.inline_value) partial = true;
    else if (a.key == "--quiet" && !a.inline_value) quiet = true;
    else if (a.key.size() > 1 && a.key[0] == '-')
      usage_error("unknown option '" + a.key + "'" +
                  suggest_option(a.key, {"--out", "--summary", "--plot", "--partial", "--quiet",
                                         "--seed", "--help", "--version"}));
    else if (scenario_path.empty()) scenario_path = a.key;
    else usage_error("more than one scenario given ('" + scenario_path + "', '" + a.key +
                     "'); use 'sbmpo-plan batch' for several");
  }
  if (scenario_path.empty()) usage_error("no scenario file given");
  if (out.empty()) out = default_csv_path(scenario_path);
  for (const std::string* p : {&out, &summary, &plot}) {
    if (p->empty()) continue;
    if (same_file(*p, scenario_path)) usage_error("output '" + *p + "' would overwrite the scenario");
  }
  if (out == summary || (!plot.empty() && (plot == out || plot == summary)))
    usage_error("--out, --summary and --plot must name different files");

  // No stale output survives this run, whatever happens next (see the file comment).
  for (const std::string* p : {&out, &summary, &plot}) {
    std::string err;
    if (!p->empty() && !cli::remove_stale(*p, &err)) {
      std::cerr << "sbmpo-plan: " << err << "\n";
      return kExitInvalid;
    }
  }

  cli::Scenario s;
  try {
    s = cli::load_scenario(scenario_path, cli::parse_options());
  } catch (const cli::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitInvalid;
  }
  if (seed) s.planner.seed = *seed;

  cli::PlanOutcome o;
  {
    ProgressLine progress(!quiet && ::isatty(2));
    o = cli::run_plan(s, progress.fn());
  }
  if (o.invalid_input) {
    std::cerr << cli::ScenarioError(s.file, o.error_key_path, o.error_message).what() << "\n";
    return kExitInvalid;
  }
  const cli::SummaryInfo info = make_summary(s, o);
  std::cout << cli::human_summary(info) << std::endl;

  try {
    const bool write_path = o.solved || partial;
    if (write_path)
      cli::write_file_atomically(out, [&](std::ostream& os) { cli::write_trajectory_csv(os, o.trajectory); });
    if (!summary.empty())
      cli::write_file_atomically(summary, [&](std::ostream& os) { cli::write_summary_json(os, info); });
    if (write_path && !plot.empty()) make_plot(s, out, plot);
    if (!write_path && !quiet)
      std::cerr << "sbmpo-plan: no trajectory written (use --partial for the best partial path)\n";
  } catch (const cli::OutputError& e) {
    std::cerr << "sbmpo-plan: " << e.what() << "\n";
    return kExitInvalid;
  }
  return o.solved ? kExitSolved : kExitNoSolution;
}

// ---- batch -------------------------------------------------------------------------------------

struct BatchRow {
  std::string file, name, status, error;
  bool solved = false, invalid = false;
  cli::TrajectoryMetrics metrics;
  double planning_time_s = 0.0;
  std::int64_t iterations = 0, nodes = 0;
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string csv_num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

BatchRow plan_one(const std::string& path, const std::optional<std::uint64_t>& seed) {
  BatchRow row;
  row.file = path;
  try {
    cli::Scenario s = cli::load_scenario(path, cli::parse_options());
    if (seed) s.planner.seed = *seed;
    row.name = s.name;
    const cli::PlanOutcome o = cli::run_plan(s);
    row.status = o.status;
    row.solved = o.solved;
    row.iterations = o.iterations;
    row.nodes = o.nodes;
    row.planning_time_s = o.planning_time_s;
    if (o.invalid_input) {
      row.invalid = true;
      row.status = "invalid";
      row.error = cli::ScenarioError(s.file, o.error_key_path, o.error_message).what();
    } else {
      row.metrics = cli::compute_metrics(o.trajectory, s);
    }
  } catch (const cli::ScenarioError& e) {
    row.invalid = true;
    row.status = "invalid";
    row.error = e.what();
  } catch (const std::bad_alloc&) {
    row.invalid = true;
    row.status = "invalid";
    row.error = path + ": planner.max_nodes: out of memory for the node pool";
  } catch (const std::exception& e) {
    row.invalid = true;
    row.status = "invalid";
    row.error = path + ": " + e.what();
  }
  return row;
}

int run_batch(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out;
  int jobs = 1, shard_k = 0, shard_n = 1;
  bool quiet = false;
  std::optional<std::uint64_t> seed;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const Arg a = split_arg(args[k]);
    auto value = [&](const char* name) -> std::string {
      if (a.inline_value) return *a.inline_value;
      if (k + 1 >= args.size()) usage_error(std::string(name) + " needs a value");
      return args[++k];
    };
    if (a.key == "--jobs") jobs = parse_positive_int(value("--jobs"), "--jobs");
    else if (a.key == "--out") out = value("--out");
    else if (a.key == "--seed") seed = parse_seed(value("--seed"));
    else if (a.key == "--quiet" && !a.inline_value) quiet = true;
    else if (a.key == "--shard") {
      const std::string v = value("--shard");
      const auto slash = v.find('/');
      if (slash == std::string::npos) usage_error("--shard expects K/N, got '" + v + "'");
      const std::string ks = v.substr(0, slash), ns = v.substr(slash + 1);
      if (ks.empty() || ks.find_first_not_of("0123456789") != std::string::npos)
        usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
      shard_n = parse_positive_int(ns, "--shard N");
      shard_k = static_cast<int>(std::strtol(ks.c_str(), nullptr, 10));
      if (ks.size() > 6 || shard_k >= shard_n)
        usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
    } else if (a.key.size() > 1 && a.key[0] == '-')
      usage_error("unknown batch option '" + a.key + "'" +
                  suggest_option(a.key, {"--jobs", "--shard", "--out", "--quiet", "--seed"}));
    else files.push_back(a.key);
  }
  if (files.empty()) usage_error("batch: no scenario files given");
  for (const std::string& f : files)
    if (!out.empty() && same_file(out, f)) usage_error("output '" + out + "' would overwrite a scenario");
  if (!out.empty()) {
    std::string err;
    if (!cli::remove_stale(out, &err)) {
      std::cerr << "sbmpo-plan: " << err << "\n";
      return kExitInvalid;
    }
  }

  std::vector<std::string> mine;
  for (std::size_t i = static_cast<std::size_t>(shard_k); i < files.size();
       i += static_cast<std::size_t>(shard_n))
    mine.push_back(files[i]);

  std::vector<BatchRow> rows(mine.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex io;
  const bool show = !quiet && ::isatty(2);
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size()) return;
      rows[i] = plan_one(mine[i], seed);
      const std::size_t d = ++done;
      if (show) {
        const std::lock_guard<std::mutex> lock(io);
        std::fprintf(stderr, "\r\033[Ksbmpo-plan batch: %zu/%zu done", d, mine.size());
        std::fflush(stderr);
      }
    }
  };
  const int n_threads = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (show) std::fputs("\r\033[K", stderr);

  bool any_invalid = false, all_solved = true;
  auto fill = [&](std::ostream& os) {
    os << "scenario,name,status,path_length_m,duration_s,delta_v_mps,planning_time_s,iterations,"
          "nodes,error\n";
    for (const BatchRow& r : rows) {
      os << csv_field(r.file) << ',' << csv_field(r.name) << ',' << csv_field(r.status) << ','
         << csv_num(r.metrics.path_length_m) << ',' << csv_num(r.metrics.duration_s) << ','
         << csv_num(r.metrics.delta_v_mps) << ',' << csv_num(r.planning_time_s) << ','
         << r.iterations << ',' << r.nodes << ',' << csv_field(r.error) << '\n';
    }
  };
  for (const BatchRow& r : rows) {
    any_invalid = any_invalid || r.invalid;
    all_solved = all_solved && r.solved;
    if (r.invalid) std::cerr << r.error << "\n";
  }
  if (out.empty()) {
    fill(std::cout);
    std::cout.flush();
  } else {
    try {
      cli::write_file_atomically(out, fill);
    } catch (const cli::OutputError& e) {
      std::cerr << "sbmpo-plan: " << e.what() << "\n";
      return kExitInvalid;
    }
  }
  if (any_invalid) return kExitInvalid;
  return all_solved ? kExitSolved : kExitNoSolution;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        print_help();
        return kExitSolved;
      }
      if (a == "--version") {
        std::cout << "sbmpo-plan " << sbmpo::version_string << "\n";
        return kExitSolved;
      }
    }
    if (args.empty()) usage_error("no scenario file given");
    if (args[0] == "batch") return run_batch({args.begin() + 1, args.end()});
    return run_single(args);
  } catch (const std::bad_alloc&) {
    std::cerr << "sbmpo-plan: out of memory (lower planner.max_nodes)\n";
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "sbmpo-plan: " << e.what() << "\n";
    return kExitInvalid;
  } catch (...) {
    std::cerr << "sbmpo-plan: unexpected error\n";
    return kExitInvalid;
  }
}
