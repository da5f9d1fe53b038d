//! @file main.cpp
//! sbmpo-plan: plan spacecraft rendezvous scenarios from YAML files.
//!
//!   sbmpo-plan SCENARIO.yaml [--out F.csv] [--summary F.json] [--plot F.png] [--partial]
//!              [--quiet] [--seed N]
//!   sbmpo-plan batch SCENARIO.yaml... [--jobs N] [--shard K/N] [--out results.csv] [--quiet]
//!              [--seed N]
//!
//! Exit codes: 0 solved (batch: all solved), 1 no solution within the limits (batch: at least
//! one unsolved, none invalid), 2 invalid input, bad usage, an output that cannot be written, or
//! out of memory; 128 + N when stopped by signal N (SIGINT, SIGTERM, SIGHUP).
//!
//! The application only: argument parsing (CLI11), the order of the steps, the progress line,
//! batch threads and the plot child. Reading, writing and the file rules are sbmpo::io
//! (include/sbmpo/io/); planning is the library's RendezvousPlanner; the obstacle environment
//! is built in environment.hpp.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "environment.hpp"
#include "plot.hpp"
#include "sbmpo/io/output_files.hpp"
#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/io/text.hpp"
#include "sbmpo/io/trajectory_csv.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/problem_planner.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"
#include "sbmpo/version.hpp"

namespace {

namespace io = sbmpo::io;
namespace sc = sbmpo::spacecraft;
using Clock = std::chrono::steady_clock;
using Planner = sc::ProblemPlanner<sbmpo::app::Environment>;

constexpr int kExitSolved = 0;
constexpr int kExitNoSolution = 1;
constexpr int kExitInvalid = 2;

const char* const kUsage =
    "usage: sbmpo-plan SCENARIO.yaml [--out F.csv] [--summary F.json] [--plot F.png]\n"
    "                  [--partial] [--quiet] [--seed N]\n"
    "       sbmpo-plan batch SCENARIO.yaml... [--jobs N] [--shard K/N] [--out results.csv]\n"
    "                  [--quiet] [--seed N]\n"
    "       sbmpo-plan SCENARIO.yaml --closed-loop --out DIR [--open-loop] [--jobs N] [--shard K/N]\n"
    "                  [--run N] [--quiet] [--seed N]\n"
    "       sbmpo-plan --help | --version\n";

const char* const kFooter = R"(
Outputs are written to a temporary file beside them and renamed into place once complete; an
existing file keeps its mode and owner; a device or FIFO (/dev/null, a named pipe) is written
through; '-' is standard output. No output may be an input or another output. A scenario read
from standard input ('-' or /dev/stdin) needs --out.

Exit codes: 0 solved, 1 no solution within the limits (batch: some unsolved),
            2 invalid input, usage, an output that cannot be written, or out of memory,
            128+N stopped by signal N.
Errors are one line on stderr: FILE: KEY.PATH: MESSAGE (syntax errors FILE:LINE:COL: ...).
)";

//! Serialises whole lines on stderr (batch workers, library messages).
std::mutex g_stderr_mutex;

//! One line on stderr, made terminal-safe (user strings may hold escape bytes). Written with C
//! stdio, so it bypasses the std::cerr capture below.
void say(const std::string& line) {
  const std::lock_guard<std::mutex> lock(g_stderr_mutex);
  std::fputs((io::terminal_safe(line) + "\n").c_str(), stderr);
  std::fflush(stderr);
}

[[noreturn]] void usage_error(const std::string& msg) {
  {
    const std::lock_guard<std::mutex> lock(g_stderr_mutex);
    std::fputs(("sbmpo-plan: " + io::terminal_safe(msg) + "\n" + kUsage).c_str(), stderr);
    std::fflush(stderr);
  }
  std::exit(kExitInvalid);
}

//! Whatever a library writes to std::cerr or std::clog (FCL prints some warnings there) leaves
//! as whole, terminal-safe lines prefixed "sbmpo-plan: library: ", never unprefixed.
class PrefixedLines : public std::streambuf {
 protected:
  int overflow(int ch) override {
    if (ch == traits_type::eof()) return traits_type::not_eof(ch);
    line_ += static_cast<char>(ch);
    if (ch == '\n') flush_line();
    return ch;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    for (std::streamsize i = 0; i < n; ++i) overflow(static_cast<unsigned char>(s[i]));
    return n;
  }
  int sync() override {
    flush_line();
    return 0;
  }

 private:
  static void flush_line() {
    if (line_.empty()) return;
    if (line_.back() == '\n') line_.pop_back();
    if (!line_.empty()) say("sbmpo-plan: library: " + line_);
    line_.clear();
  }
  static thread_local std::string line_;
};
thread_local std::string PrefixedLines::line_;

void capture_library_stderr() {
  static PrefixedLines buf;
  std::cerr.rdbuf(&buf);
  std::clog.rdbuf(&buf);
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
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 6)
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

//! The scenario's identity before reading it ("-": standard input), for the clash check.
io::FileId input_id(const std::string& path) {
  struct stat st {};
  const int rc = path == "-" ? ::fstat(0, &st) : ::stat(path.c_str(), &st);
  return rc == 0 ? io::FileId::of(st) : io::FileId{};
}

//! True when the scenario is a stream (standard input, a FIFO, a device): no default output.
bool scenario_is_stream(const std::string& path) {
  if (path == "-" || path == "/dev/stdin" || path == "/proc/self/fd/0" || path == "/dev/fd/0") return true;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

//! Load-time budget: what loading took comes off planner.time_budget_s (0 stays "none").
void charge_load_time(sc::Problem& p, Clock::time_point start) {
  if (!(p.planner.time_budget_s > 0.0)) return;
  const double used = std::chrono::duration<double>(Clock::now() - start).count();
  p.planner.time_budget_s = std::max(p.planner.time_budget_s - used, 1e-6);
}

//! What the library's facade does not fly yet, said once per scenario (not an error).
std::vector<std::string> notes_for(const io::LoadedScenario& s) {
  std::vector<std::string> notes;
  if (s.closed_loop) notes.push_back(s.file + ": closed_loop: this plans once; 'sbmpo-plan SCENARIO.yaml --closed-loop --out DIR' runs the campaign");
  return notes;
}

//! Progress line on stderr: only on a terminal, only once the plan has run 0.5 s, at most
//! 10 times a second.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  ~ProgressLine() { finish(); }
  void attach(Planner& p) {
    if (enabled_) p.set_progress_callback(&ProgressLine::trampoline, this, 256);
  }
  void finish() {
    if (shown_) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
      shown_ = false;
    }
  }

 private:
  static void trampoline(const sbmpo::Progress& p, void* user) {
    auto* self = static_cast<ProgressLine*>(user);
    if (p.elapsed_s < 0.5 || p.elapsed_s - self->last_ < 0.1) return;
    self->last_ = p.elapsed_s;
    std::fprintf(stderr, "\r\033[Ksbmpo-plan: %lld iterations, %lld nodes, best h %.3f, %.1f s",
                 static_cast<long long>(p.iterations), static_cast<long long>(p.nodes), p.best_heuristic,
                 p.elapsed_s);
    std::fflush(stderr);
    self->shown_ = true;
  }
  bool enabled_;
  bool shown_ = false;
  double last_ = -1.0;
};

//! One scenario through the planner: configure `planner` (reused across scenarios) and plan.
struct PlanRun {
  enum class Kind { Planned, Invalid, OutOfMemory } kind = Kind::Planned;
  std::string error;  //!< Invalid / OutOfMemory: the one-line message
  io::PlanSummary summary;
  const Planner::ResultType* result = nullptr;  //!< Planned: owned by the planner
};

PlanRun plan_scenario(Planner& planner, io::LoadedScenario& s, Clock::time_point load_start,
                      ProgressLine* progress) {
  PlanRun run;
  try {
    sbmpo::app::check_endpoints(s);
  } catch (const io::ScenarioError& e) {
    run.kind = PlanRun::Kind::Invalid;
    run.error = e.what();
    return run;
  }
  try {
    sbmpo::app::Environment env;
    if (const sc::ProblemError e = sbmpo::app::build_environment(s.problem, env)) {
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
  io::PlanSummary& sum = run.summary;
  sum.scenario_file = s.file;
  sum.name = s.problem.name;
  sum.status = sbmpo::to_string(r.status);
  sum.solved = r.solved();
  sum.objective = s.problem.planner.objective;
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
  return run;
}

std::vector<std::pair<io::RunFile, io::FileId>> mesh_inputs(const io::LoadedScenario& s) {
  std::vector<std::pair<io::RunFile, io::FileId>> in;
  for (const io::MeshInput& m : s.meshes) in.push_back({{"the mesh", m.path, m.key_path}, m.id});
  return in;
}

// ---- single scenario ---------------------------------------------------------------------------

struct SingleArgs {
  std::string scenario, out, summary, plot;
  bool partial = false, quiet = false;
  std::optional<std::uint64_t> seed;
};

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
  io::OutputTarget t_out, t_summary, t_plot;
  std::vector<std::pair<io::RunFile, const io::OutputTarget*>> outputs;
  const auto prepare = [&](const std::string& role, const std::string& path, io::OutputTarget& t) {
    if (path.empty()) return;
    const std::string err = io::prepare_output(path, t);
    if (!err.empty()) {
      say("sbmpo-plan: " + err);
      std::exit(kExitInvalid);
    }
    outputs.push_back({{role, path, ""}, &t});
  };
  prepare("--out", out, t_out);
  prepare("--summary", a.summary, t_summary);
  prepare("--plot", a.plot, t_plot);
  std::vector<std::pair<io::RunFile, io::FileId>> inputs = {{{"the scenario", a.scenario, ""}, input_id(a.scenario)}};
  if (const std::string clash = io::find_clash(outputs, inputs); !clash.empty()) usage_error(clash);

  io::LoadedScenario s;
  try {
    s = io::read_scenario(a.scenario);
  } catch (const io::ScenarioError& e) {
    say(e.what());
    return kExitInvalid;
  }
  // The meshes are inputs too.
  if (const std::string clash = io::find_clash(outputs, mesh_inputs(s)); !clash.empty()) usage_error(clash);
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
  const bool stdout_taken = std::any_of(outputs.begin(), outputs.end(), [](const auto& o) {
    return o.second->mode == io::OutputMode::Descriptor && o.second->descriptor == 1;
  });
  if (stdout_taken) {
    say(io::human_summary(run.summary));
  } else {
    std::cout << io::human_summary(run.summary) << std::endl;
  }

  const bool write_path = run.summary.solved || a.partial;
  std::string csv_text;
  if (write_path || !a.plot.empty()) {
    std::ostringstream os;
    io::write_trajectory_csv(os, r);
    csv_text = os.str();
  }
  std::string err;
  if (write_path) err = io::write_output(t_out, csv_text);
  if (err.empty() && !a.summary.empty()) err = io::write_output(t_summary, io::json_text(io::summary_json(run.summary)));
  if (err.empty() && write_path && !a.plot.empty()) {
    std::vector<std::string> mesh_paths;
    for (const io::MeshInput& m : s.meshes) mesh_paths.push_back(m.path);
    err = sbmpo::app::draw_plot(t_plot, csv_text, io::scene_json(s.problem, r, mesh_paths), s.problem.name);
  }
  if (!err.empty()) {
    say("sbmpo-plan: " + err);
    return kExitInvalid;
  }
  if (!write_path && !a.quiet) say("sbmpo-plan: no trajectory written (use --partial for the best partial path)");
  return run.summary.solved ? kExitSolved : kExitNoSolution;
}

// ---- batch -------------------------------------------------------------------------------------

struct BatchArgs {
  std::vector<std::string> files;
  std::string out;
  int jobs = 1, shard_k = 0, shard_n = 1;
  bool quiet = false;
  std::optional<std::uint64_t> seed;
};

std::string csv_field(const std::string& raw) {
  const std::string s = io::terminal_safe(raw);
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

const char* const kBatchHeader =
    "scenario,name,status,path_length_m,duration_s,delta_v_mps,planning_time_s,iterations,nodes,error\n";

struct BatchRow {
  std::string line;   //!< the CSV row, newline included
  std::string error;  //!< printed on stderr when the row is written
  bool solved = false, invalid = false, oom = false;
};

BatchRow batch_row(const std::string& path, const std::string& name, const std::string& status,
                   const io::PlanSummary* sum, const std::string& error) {
  BatchRow row;
  const sc::TrajectoryMetrics m = sum ? sum->metrics : sc::TrajectoryMetrics{};
  row.line = csv_field(path) + ',' + csv_field(name) + ',' + csv_field(status) + ',' + csv_num(m.path_length_m) +
             ',' + csv_num(m.duration_s) + ',' + csv_num(m.delta_v_mps) + ',' +
             csv_num(sum ? sum->planning_time_s : 0.0) + ',' + std::to_string(sum ? sum->iterations : 0) + ',' +
             std::to_string(sum ? sum->nodes : 0) + ',' + csv_field(error) + '\n';
  row.error = error;
  return row;
}

BatchRow plan_batch_one(Planner& planner, const std::string& path, const BatchArgs& a,
                        const std::vector<std::pair<io::RunFile, const io::OutputTarget*>>& outputs) {
  const Clock::time_point start = Clock::now();
  try {
    io::LoadedScenario s;
    try {
      s = io::read_scenario(path);
    } catch (const io::ScenarioError& e) {
      BatchRow row = batch_row(path, "", "invalid", nullptr, e.what());
      row.invalid = true;
      return row;
    }
    if (const std::string clash = io::find_clash(outputs, mesh_inputs(s)); !clash.empty()) {
      BatchRow row = batch_row(path, s.problem.name, "invalid", nullptr, path + ": " + clash);
      row.invalid = true;
      return row;
    }
    if (a.seed) s.problem.planner.seed = *a.seed;
    const PlanRun run = plan_scenario(planner, s, start, nullptr);
    if (run.kind == PlanRun::Kind::Invalid) {
      BatchRow row = batch_row(path, s.problem.name, "invalid", nullptr, run.error);
      row.invalid = true;
      return row;
    }
    if (run.kind == PlanRun::Kind::OutOfMemory) {
      BatchRow row = batch_row(path, s.problem.name, "out_of_memory", nullptr, run.error);
      row.oom = true;
      return row;
    }
    BatchRow row = batch_row(path, s.problem.name, run.summary.status, &run.summary, "");
    row.solved = run.summary.solved;
    return row;
  } catch (const std::bad_alloc&) {
    BatchRow row = batch_row(path, "", "out_of_memory", nullptr, path + ": out of memory");
    row.oom = true;
    return row;
  }
}

//! Rows leave in input order as soon as every earlier row is done: a row that finishes early
//! waits in memory for the ones before it.
class RowSink {
 public:
  RowSink(io::OutputWriter& w, std::size_t n, bool show_progress) : w_(w), rows_(n), show_(show_progress) {}
  void put(std::size_t i, BatchRow row) {
    const std::lock_guard<std::mutex> lock(m_);
    rows_[i] = std::move(row);
    ++done_;
    while (next_ < rows_.size() && rows_[next_]) {
      BatchRow& r = *rows_[next_];
      if (error_.empty()) error_ = w_.write(r.line);
      if (show_) std::fputs("\r\033[K", stderr);
      if (!r.error.empty()) say(r.error);
      invalid_ = invalid_ || r.invalid || r.oom;
      all_solved_ = all_solved_ && r.solved;
      r.line.clear();
      ++next_;
    }
    if (show_) {
      std::fprintf(stderr, "\r\033[Ksbmpo-plan batch: %zu/%zu done", done_, rows_.size());
      std::fflush(stderr);
    }
  }
  const std::string& error() const { return error_; }
  bool invalid() const { return invalid_; }
  bool all_solved() const { return all_solved_; }

 private:
  io::OutputWriter& w_;
  std::mutex m_;
  std::vector<std::optional<BatchRow>> rows_;
  std::size_t next_ = 0, done_ = 0;
  bool show_;
  std::string error_;
  bool invalid_ = false, all_solved_ = true;
};

int run_batch(const BatchArgs& a) {
  if (a.files.empty()) usage_error("batch: no scenario files given");
  io::OutputTarget target;
  const std::string err = io::prepare_output(a.out.empty() ? "-" : a.out, target);
  if (!err.empty()) {
    say("sbmpo-plan: " + err);
    return kExitInvalid;
  }
  const std::vector<std::pair<io::RunFile, const io::OutputTarget*>> outputs = {{{"--out", a.out.empty() ? "-" : a.out, ""}, &target}};
  std::vector<std::pair<io::RunFile, io::FileId>> inputs;
  for (const std::string& f : a.files) inputs.push_back({{"the scenario", f, ""}, input_id(f)});
  if (const std::string clash = io::find_clash(outputs, inputs); !clash.empty()) usage_error(clash);

  std::vector<std::string> mine;
  for (std::size_t i = static_cast<std::size_t>(a.shard_k); i < a.files.size(); i += static_cast<std::size_t>(a.shard_n))
    mine.push_back(a.files[i]);

  io::OutputWriter writer;
  // A signal keeps the rows finished so far (renamed into place) instead of discarding them.
  std::string werr = writer.open(target, /*keep_on_signal=*/true);
  if (werr.empty()) werr = writer.write(kBatchHeader);
  if (!werr.empty()) {
    say("sbmpo-plan: " + werr);
    return kExitInvalid;
  }
  RowSink sink(writer, mine.size(), !a.quiet && ::isatty(2));
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    Planner planner;  // one per thread, reconfigured for each scenario
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= mine.size()) return;
      sink.put(i, plan_batch_one(planner, mine[i], a, outputs));
    }
  };
  const int n_threads = std::max(1, std::min<int>(a.jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (!a.quiet && ::isatty(2)) std::fputs("\r\033[K", stderr);
  std::string cerr_text = sink.error();
  if (cerr_text.empty()) cerr_text = writer.commit();
  if (!cerr_text.empty()) {
    say("sbmpo-plan: " + cerr_text);
    return kExitInvalid;
  }
  if (sink.invalid()) return kExitInvalid;
  return sink.all_solved() ? kExitSolved : kExitNoSolution;
}

// ---- closed loop -------------------------------------------------------------------------------

struct ClosedLoopArgs {
  std::string scenario, out_dir;
  int jobs = 1, shard_k = 0, shard_n = 1;
  bool open_loop = false, quiet = false;
  std::optional<int> run_index;
  std::optional<std::uint64_t> seed;
};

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

//! `dir` exists as a directory, or is created (one level). "" or the reason.
std::string ensure_dir(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? "" : "'" + dir + "' exists and is not a directory";
  if (::mkdir(dir.c_str(), 0777) != 0)
    return "cannot create the directory '" + dir + "': " + std::string(std::strerror(errno));
  return "";
}

sc::Dispersions to_library(const io::ClosedLoopSettings::Dispersions& d) {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  sc::Dispersions o;
  o.start_position_m = d.start_position_m;
  o.start_velocity_mps = d.start_velocity_mps;
  o.start_attitude_rad = d.start_attitude_deg * deg;
  o.start_angular_velocity_radps = d.start_angular_velocity_deg_s * deg;
  o.navigation_position_m = d.navigation_position_m;
  o.navigation_velocity_mps = d.navigation_velocity_mps;
  o.navigation_attitude_rad = d.navigation_attitude_deg * deg;
  o.navigation_angular_velocity_radps = d.navigation_angular_velocity_deg_s * deg;
  o.thrust_scale = d.thrust_scale;
  o.thrust_misalignment_rad = d.thrust_misalignment_deg * deg;
  o.torque_scale = d.torque_scale;
  return o;
}

const char* const kRunHeaderExtra = ",cmd_ux,cmd_uy,cmd_uz,cmd_taux,cmd_tauy,cmd_tauz";

//! The executed truth of one run: the plan CSV's columns with the APPLIED controls in
//! ux..tauz (what the truth was integrated with), then the commanded ones.
std::string run_csv_text(const sc::RunOutcome& r) {
  std::string text = std::string(io::kTrajectoryHeader) + kRunHeaderExtra + "\n";
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    text += io::g17(r.times_s[i]);
    for (int k = 0; k < 13; ++k) text += ',' + io::g17(r.states[i][k]);
    for (int k = 0; k < 6; ++k) text += ',' + io::g17(r.applied[i][k]);
    for (int k = 0; k < 6; ++k) text += ',' + io::g17(r.commanded[i][k]);
    text += '\n';
  }
  return text;
}

const char* const kRunsHeader =
    "run,seed,success,in_goal,collision_free,duration_s,delta_v_mps,final_position_error_m,"
    "final_velocity_error_mps,final_attitude_error_deg,final_angular_velocity_error_deg_s,replans,"
    "replans_unsolved,replan_latency_median_s,replan_latency_max_s,initial_plan_latency_s,min_clearance_m,"
    "thrust_scale_x,thrust_scale_y,thrust_scale_z,misalignment_deg,torque_scale_x,torque_scale_y,torque_scale_z\n";

std::string runs_csv_row(const sc::RunOutcome& r) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const auto g = [](double v) { return std::isfinite(v) ? csv_num(v) : std::string(); };
  const sc::Spread lat = sc::spread(r.replan_latency_s);
  const double mis = 2.0 * std::acos(std::min(1.0, std::fabs(r.draws.thrust_misalignment[0]))) * kDeg;
  std::string row = std::to_string(r.index) + ',' + std::to_string(r.seed) + ',' + (r.success ? "1" : "0") + ',' +
                    (r.in_goal ? "1" : "0") + ',' + (r.collision_free ? "1" : "0") + ',' + g(r.duration_s) + ',' +
                    g(r.delta_v_mps) + ',' + g(r.final_errors.position_m) + ',' + g(r.final_errors.velocity_mps) +
                    ',' + g(r.final_errors.attitude_rad * kDeg) + ',' +
                    g(r.final_errors.angular_velocity_radps * kDeg) + ',' + std::to_string(r.replans) + ',' +
                    std::to_string(r.replans_unsolved) + ',' + g(lat.p50) + ',' + g(lat.max) + ',' +
                    g(r.initial_plan_latency_s) + ',' + g(r.min_clearance_m);
  for (int k = 0; k < 3; ++k) row += ',' + g(r.draws.thrust_scale[k]);
  row += ',' + g(mis);
  for (int k = 0; k < 3; ++k) row += ',' + g(r.draws.torque_scale[k]);
  return row + '\n';
}

io::Json spread_json(const sc::Spread& s, double scale, bool p99) {
  io::Json j;
  j["median"] = s.p50 * scale;
  if (p99) j["p99"] = s.p99 * scale;
  else j["p95"] = s.p95 * scale;
  j["max"] = s.max * scale;
  return j;
}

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
  const io::ClosedLoopSettings cl = *s.closed_loop;
  if (a.run_index && *a.run_index >= cl.runs) {
    say(s.file + ": closed_loop.runs: --run " + std::to_string(*a.run_index) + " is beyond the campaign's " +
        std::to_string(cl.runs) + " runs (0 .. " + std::to_string(cl.runs - 1) + ")");
    return kExitInvalid;
  }
  if (a.seed) s.problem.planner.seed = *a.seed;

  // Outputs, checked before anything is planned.
  if (const std::string e = ensure_dir(a.out_dir); !e.empty()) {
    say("sbmpo-plan: --out: " + e);
    return kExitInvalid;
  }
  const std::string stem = file_stem(s.problem.name);
  const std::string base = a.out_dir + "/" + stem;
  io::OutputTarget t_json, t_runs, t_png;
  std::vector<std::pair<io::RunFile, const io::OutputTarget*>> outputs;
  const auto prepare = [&](const std::string& path, io::OutputTarget& t) {
    const std::string err = io::prepare_output(path, t);
    if (!err.empty()) {
      say("sbmpo-plan: " + err);
      std::exit(kExitInvalid);
    }
    outputs.push_back({{"--out", path, ""}, &t});
  };
  prepare(base + ".closed_loop.json", t_json);
  prepare(base + ".runs.csv", t_runs);
  prepare(base + ".closed_loop.png", t_png);
  std::vector<std::pair<io::RunFile, io::FileId>> inputs = {{{"the scenario", a.scenario, ""}, input_id(a.scenario)}};
  if (const std::string clash = io::find_clash(outputs, inputs); !clash.empty()) usage_error(clash);
  if (const std::string clash = io::find_clash(outputs, mesh_inputs(s)); !clash.empty()) usage_error(clash);
  if (const std::string e = ensure_dir(base); !e.empty()) {
    say("sbmpo-plan: --out: " + e);
    return kExitInvalid;
  }

  // The nominal plan, from the undispersed start.
  const sc::Problem problem = s.problem;  // before plan_scenario charges the load time
  Planner nominal_planner;
  ProgressLine progress(!a.quiet && ::isatty(2));
  const PlanRun nominal_run = plan_scenario(nominal_planner, s, start, &progress);
  if (nominal_run.kind != PlanRun::Kind::Planned) {
    say(nominal_run.kind == PlanRun::Kind::OutOfMemory ? "sbmpo-plan: " + nominal_run.error : nominal_run.error);
    return kExitInvalid;
  }
  if (!nominal_run.summary.solved) {
    say(s.file + ": no nominal plan within the limits (" + nominal_run.summary.status +
        "): the campaign needs a plan to fly");
    return kExitNoSolution;
  }
  const Planner::ResultType nominal = *nominal_run.result;  // a copy: workers share it
  const double nominal_dv = nominal_run.summary.metrics.delta_v_mps;

  // The truth checker: the problem's environment with a zero margin (touching is failing).
  sc::Problem truth_problem = problem;
  truth_problem.planner.clearance_m = 0.0;
  truth_problem.planner.imminent_collision = false;
  sbmpo::app::Environment truth_env;
  if (const sc::ProblemError e = sbmpo::app::build_environment(truth_problem, truth_env)) {
    say(io::ScenarioError::format(s.file, e.field, e.message));
    return kExitInvalid;
  }
  // The replanning planners: the problem's settings, the replan budget as their budget.
  sc::Problem replan_problem = problem;
  replan_problem.planner.time_budget_s = cl.replan_budget_s;
  replan_problem.planner.improve_iterations = cl.replan_improve_iterations;
  replan_problem.goal.tolerance.position_m *= cl.replan_goal_scale;
  replan_problem.goal.tolerance.velocity_mps *= cl.replan_goal_scale;
  replan_problem.goal.tolerance.attitude_rad *= cl.replan_goal_scale;
  replan_problem.goal.tolerance.angular_velocity_radps *= cl.replan_goal_scale;

  sc::ClosedLoopOptions opt;
  opt.dispersions = to_library(cl.dispersions);
  opt.replan = !a.open_loop;
  opt.replan_every_s = cl.replan_every_s;
  opt.replan_budget_s = cl.replan_budget_s;
  opt.initial_budget_s = problem.planner.time_budget_s;  // the plan before the flight: the scenario's budget

  std::vector<int> mine;
  if (a.run_index) mine.push_back(*a.run_index);
  else
    for (int k = a.shard_k; k < cl.runs; k += a.shard_n) mine.push_back(k);

  struct Kept {
    sc::RunOutcome outcome;                 //!< without its trajectory
    std::vector<Eigen::Vector3d> positions; //!< subsampled truth positions, for the plot
    std::string error;
  };
  std::vector<Kept> kept(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0}, succeeded{0};
  std::mutex write_mutex;
  std::string first_error;
  const bool show = !a.quiet && ::isatty(2);
  const int width = cl.runs > 1000 ? static_cast<int>(std::to_string(cl.runs - 1).size()) : 3;
  auto worker = [&]() {
    Planner planner;
    sbmpo::app::Environment env;
    std::string setup_error;
    if (const sc::ProblemError e = sbmpo::app::build_environment(replan_problem, env))
      setup_error = io::ScenarioError::format(s.file, e.field, e.message);
    else if (const sc::ProblemError e2 = planner.configure(replan_problem, std::move(env)))
      setup_error = io::ScenarioError::format(s.file, e2.field, e2.message);
    const auto fly = [&](auto& facade, const auto& dynamics) {
      using Dyn = std::decay_t<decltype(dynamics)>;
      sc::Replanner<sbmpo::app::Environment, Dyn> rp(facade);
      for (;;) {
        const std::size_t slot = next.fetch_add(1);
        if (slot >= mine.size()) return;
        const int k = mine[slot];
        sc::RunOutcome r = sc::simulate_run(rp, nominal, problem.start, problem.spacecraft, problem.goal,
                                            problem.planner.model, dynamics, truth_env, opt,
                                            sc::run_seed(cl.seed, static_cast<std::uint64_t>(k)), k);
        Kept& out = kept[slot];
        const std::size_t stride = std::max<std::size_t>(1, r.states.size() / 400);
        for (std::size_t i = 0; i < r.states.size(); i += stride) out.positions.push_back(r.states[i].segment<3>(sc::kPos));
        if (!r.states.empty()) out.positions.push_back(r.states.back().segment<3>(sc::kPos));
        const std::string text = run_csv_text(r);
        char num[32];
        std::snprintf(num, sizeof num, "%0*d", width, k);
        const std::string path = base + "/run-" + num + ".csv";
        {
          const std::lock_guard<std::mutex> lock(write_mutex);
          io::OutputTarget t;
          std::string err = io::prepare_output(path, t);
          if (err.empty()) err = io::write_output(t, text);
          if (!err.empty() && first_error.empty()) first_error = err;
        }
        r.states.clear();
        r.states.shrink_to_fit();
        r.times_s.clear();
        r.times_s.shrink_to_fit();
        r.applied.clear();
        r.applied.shrink_to_fit();
        r.commanded.clear();
        r.commanded.shrink_to_fit();
        if (r.success) succeeded.fetch_add(1);
        out.outcome = std::move(r);
        const int d = done.fetch_add(1) + 1;
        if (show) {
          const std::lock_guard<std::mutex> lock(g_stderr_mutex);
          std::fprintf(stderr, "\r\033[Ksbmpo-plan closed loop: %d/%zu runs, %d succeeded", d, mine.size(),
                       succeeded.load());
          std::fflush(stderr);
        }
      }
    };
    if (!setup_error.empty()) {
      const std::lock_guard<std::mutex> lock(write_mutex);
      if (first_error.empty()) first_error = setup_error;
      return;
    }
    if (problem.dynamics.model == sc::DynamicsChoice::Model::Hcw)
      fly(*planner.hcw(), sc::Hcw(problem.dynamics.mean_motion_radps, problem.dynamics.gravity_gradient));
    else
      fly(*planner.free_space(), sc::FreeSpace{});
  };
  const int n_threads = std::max(1, std::min<int>(a.jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (show) std::fputs("\r\033[K", stderr);
  if (!first_error.empty()) {
    say(first_error.rfind(s.file, 0) == 0 ? first_error : "sbmpo-plan: " + first_error);
    return kExitInvalid;
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<sc::RunOutcome> outcomes;
  for (const Kept& k : kept) outcomes.push_back(k.outcome);
  const sc::CampaignSummary sum = sc::summarize(outcomes);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;

  io::Json j;
  j["scenario"] = s.file;
  j["name"] = s.problem.name;
  j["mode"] = a.open_loop ? "open_loop" : "closed_loop";
  j["dynamics"] = nominal_planner.dynamics_name();
  j["runs"] = sum.runs;
  j["campaign_runs"] = cl.runs;
  j["seed"] = cl.seed;
  if (a.run_index) j["run"] = *a.run_index;
  if (a.shard_n > 1) j["shard"] = std::to_string(a.shard_k) + "/" + std::to_string(a.shard_n);
  j["replan_every_s"] = cl.replan_every_s;
  j["replan_budget_s"] = cl.replan_budget_s;
  j["replan_goal_scale"] = cl.replan_goal_scale;
  j["replan_improve_iterations"] = cl.replan_improve_iterations;
  const auto& d = cl.dispersions;
  j["dispersions"] = {{"start_position_m", d.start_position_m},
                      {"start_velocity_mps", d.start_velocity_mps},
                      {"start_attitude_deg", d.start_attitude_deg},
                      {"start_angular_velocity_deg_s", d.start_angular_velocity_deg_s},
                      {"navigation_position_m", d.navigation_position_m},
                      {"navigation_velocity_mps", d.navigation_velocity_mps},
                      {"navigation_attitude_deg", d.navigation_attitude_deg},
                      {"navigation_angular_velocity_deg_s", d.navigation_angular_velocity_deg_s},
                      {"thrust_scale", d.thrust_scale},
                      {"thrust_misalignment_deg", d.thrust_misalignment_deg},
                      {"torque_scale", d.torque_scale}};
  j["success_rate"] = sum.success_rate();
  j["successes"] = sum.successes;
  j["failures"] = sum.runs - sum.successes;
  j["in_goal"] = sum.in_goal;
  j["collisions"] = sum.collisions;
  j["nominal_delta_v_mps"] = nominal_dv;
  j["delta_v_mps"] = spread_json(sum.delta_v_mps, 1.0, false);
  j["delta_v_p95_over_nominal"] = nominal_dv > 0.0 ? sum.delta_v_mps.p95 / nominal_dv : 0.0;
  io::Json fe;
  const auto p3 = [](const sc::Spread& sp, double scale) {
    return io::Json{{"p50", sp.p50 * scale}, {"p95", sp.p95 * scale}, {"max", sp.max * scale}};
  };
  fe["position_m"] = p3(sum.position_error_m, 1.0);
  fe["velocity_mps"] = p3(sum.velocity_error_mps, 1.0);
  fe["attitude_deg"] = p3(sum.attitude_error_rad, kDeg);
  fe["angular_velocity_deg_s"] = p3(sum.rate_error_radps, kDeg);
  j["final_error"] = fe;
  const auto& tol = problem.goal.tolerance;
  j["goal_tolerance"] = {{"position_m", tol.position_m},
                         {"velocity_mps", tol.velocity_mps},
                         {"attitude_deg", tol.attitude_rad * kDeg},
                         {"angular_velocity_deg_s", tol.angular_velocity_radps * kDeg}};
  j["replans_per_run"] = spread_json(sum.replans_per_run, 1.0, false);
  j["replans_total"] = sum.replans_total;
  j["replans_unsolved"] = sum.replans_unsolved;
  j["replans_warm_incumbent"] = sum.replans_warm;
  j["replan_latency_s"] = spread_json(sum.replan_latency_s, 1.0, true);
  if (!a.open_loop) {
    j["initial_plan_latency_s"] = spread_json(sum.initial_plan_latency_s, 1.0, true);
    j["initial_plans_unsolved"] = sum.initial_plans_unsolved;
  }
  j["duration_s"] = spread_json(sum.duration_s, 1.0, false);
  if (std::isfinite(sum.worst_clearance_m)) j["worst_obstacle_clearance_m"] = sum.worst_clearance_m;
  else j["worst_obstacle_clearance_m"] = nullptr;
  j["wall_time_s"] = wall_s;
  j["jobs"] = n_threads;

  std::string runs_text = kRunsHeader;
  for (const sc::RunOutcome& r : outcomes) runs_text += runs_csv_row(r);

  // The plot's data: the scene (obstacles, start, goal) and each run's subsampled path.
  std::vector<std::string> mesh_paths;
  for (const io::MeshInput& m : s.meshes) mesh_paths.push_back(m.path);
  io::Json plot_data;
  plot_data["scene"] = io::scene_json(problem, nominal, mesh_paths);
  plot_data["summary"] = j;
  io::Json runs_j = io::Json::array();
  for (const Kept& k : kept) {
    io::Json p = io::Json::array();
    for (const Eigen::Vector3d& v : k.positions) p.push_back({v[0], v[1], v[2]});
    const sc::RunOutcome& r = k.outcome;
    runs_j.push_back({{"run", r.index},
                      {"success", r.success},
                      {"delta_v_mps", r.delta_v_mps},
                      {"final_position_m", r.final_errors.position_m},
                      {"final_velocity_mps", r.final_errors.velocity_mps},
                      {"final_attitude_deg", r.final_errors.attitude_rad * kDeg},
                      {"final_angular_velocity_deg_s", r.final_errors.angular_velocity_radps * kDeg},
                      {"path", p}});
  }
  plot_data["runs"] = runs_j;
  io::Json nominal_path = io::Json::array();
  for (const sc::State& x : nominal.states) nominal_path.push_back({x[0], x[1], x[2]});
  plot_data["nominal_path"] = nominal_path;

  std::string err = io::write_output(t_runs, runs_text);
  if (err.empty()) err = io::write_output(t_json, io::json_text(j));
  if (err.empty())
    err = sbmpo::app::draw_closed_loop_plot(t_png, plot_data, s.problem.name);
  if (!err.empty()) {
    say("sbmpo-plan: " + err);
    return kExitInvalid;
  }
  const auto pct = [](double v) { return csv_num(100.0 * v); };
  std::ostringstream os;
  os << io::terminal_safe(s.problem.name) << ": " << (a.open_loop ? "open loop" : "closed loop") << ", "
     << sum.successes << "/" << sum.runs << " runs succeeded (" << pct(sum.success_rate()) << " %); delta-v median "
     << csv_num(sum.delta_v_mps.p50) << " m/s, p95 " << csv_num(sum.delta_v_mps.p95) << " m/s (nominal "
     << csv_num(nominal_dv) << "); in-flight replan latency median " << csv_num(sum.replan_latency_s.p50 * 1e3) << " ms, p99 "
     << csv_num(sum.replan_latency_s.p99 * 1e3) << " ms, max " << csv_num(sum.replan_latency_s.max * 1e3)
     << " ms; " << csv_num(wall_s) << " s on " << n_threads << " thread(s); outputs in " << io::terminal_safe(a.out_dir);
  std::cout << os.str() << std::endl;
  return sum.successes == sum.runs ? kExitSolved : kExitNoSolution;
}

//! The first unknown option among CLI11's leftovers, with a did-you-mean from `known`.
void reject_extras(const std::vector<std::string>& extras, const std::vector<std::string>& known,
                   const std::string& context) {
  for (const std::string& e : extras) {
    if (e.size() > 1 && e[0] == '-') {
      const std::string key = e.substr(0, e.find('='));
      const std::string best = io::closest_match(key, known);
      usage_error("unknown " + context + "option '" + key + "'" +
                  (best.empty() ? std::string() : " (did you mean '" + best + "'?)"));
    }
  }
}

//! --shard K/N into k and n (usage error otherwise).
void parse_shard(const std::string& v, int& k, int& n) {
  const auto slash = v.find('/');
  if (slash == std::string::npos) usage_error("--shard expects K/N, got '" + v + "'");
  const std::string ks = v.substr(0, slash), ns = v.substr(slash + 1);
  if (ks.empty() || ks.size() > 6 || ks.find_first_not_of("0123456789") != std::string::npos)
    usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
  n = parse_positive_int(ns, "--shard N");
  k = static_cast<int>(std::strtol(ks.c_str(), nullptr, 10));
  if (k >= n) usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
}

int run_main(int argc, char** argv) {
  io::install_signal_cleanup();
  capture_library_stderr();
  CLI::App app{std::string(kUsage) + "\nPlan a 6-DOF spacecraft rendezvous with Sampling-Based Model Predictive "
                                     "Optimization (Francis et al., AIAA GNC 2013).",
               "sbmpo-plan"};
  app.footer(kFooter);
  app.allow_extras();
  app.set_version_flag("--version", std::string("sbmpo-plan ") + sbmpo::version_string);
  SingleArgs single;
  std::string seed_text;
  app.add_option("scenario", single.scenario, "scenario YAML file ('-': standard input)");
  app.add_option("--out", single.out,
                 "trajectory CSV (default: the scenario's name with .csv, beside it); header "
                 "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz (SI; q body->target, "
                 "scalar first; omega, u, tau in the body frame; row i's control is held over [t_i, t_i+1))")
      ->type_name("F.csv");
  app.add_option("--summary", single.summary, "JSON summary (written on exit 0 and 1)")->type_name("F.json");
  app.add_option("--plot", single.plot, "draw the path and the profiles (needs python3 with matplotlib)")
      ->type_name("F.png");
  app.add_flag("--partial", single.partial, "on no solution, still write the best partial path (CSV and plot)");
  app.add_flag("--quiet", single.quiet, "no progress line or notes on stderr");
  app.add_option("--seed", seed_text, "override planner.seed")->type_name("N");
  bool closed_loop = false, open_loop = false;
  std::string cl_jobs_text, cl_shard_text, cl_run_text;
  app.add_flag("--closed-loop", closed_loop,
               "run the scenario's closed_loop Monte Carlo campaign; --out is then a directory: "
               "NAME.closed_loop.json, NAME.runs.csv, NAME.closed_loop.png, NAME/run-NNN.csv");
  app.add_flag("--open-loop", open_loop, "with --closed-loop: fly the nominal plan without replanning (same dispersions)");
  app.add_option("--jobs", cl_jobs_text, "with --closed-loop: runs at a time, one planner per thread (default 1)")
      ->type_name("N");
  app.add_option("--shard", cl_shard_text, "with --closed-loop: take runs K, K+N, K+2N, ... (K from 0)")
      ->type_name("K/N");
  app.add_option("--run", cl_run_text, "with --closed-loop: reproduce run N of the campaign alone")->type_name("N");

  BatchArgs batch;
  std::string jobs_text, shard_text, batch_seed_text;
  CLI::App* b = app.add_subcommand("batch", "plan many scenarios: one CSV row per scenario, in input order");
  b->allow_extras();
  b->add_option("scenarios", batch.files, "scenario YAML files");
  b->add_option("--jobs", jobs_text, "plan N scenarios at a time, one planner per thread (default 1)")->type_name("N");
  b->add_option("--shard", shard_text,
                "take scenarios K, K+N, K+2N, ... (K from 0), e.g. --shard "
                "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT")
      ->type_name("K/N");
  b->add_option("--out", batch.out, "results CSV (default: standard output)")->type_name("F.csv");
  b->add_flag("--quiet", batch.quiet, "no progress line on stderr");
  b->add_option("--seed", batch_seed_text, "override planner.seed of every scenario")->type_name("N");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    usage_error(e.what());
  }
  if (b->parsed()) {
    reject_extras(b->remaining(), {"--jobs", "--shard", "--out", "--quiet", "--seed", "--help"}, "batch ");
    for (const std::string& e : b->remaining()) batch.files.push_back(e);
    if (!jobs_text.empty()) batch.jobs = parse_positive_int(jobs_text, "--jobs");
    if (!batch_seed_text.empty()) batch.seed = parse_seed(batch_seed_text);
    if (!shard_text.empty()) parse_shard(shard_text, batch.shard_k, batch.shard_n);
    return run_batch(batch);
  }
  reject_extras(app.remaining(), {"--out", "--summary", "--plot", "--partial", "--quiet", "--seed", "--help", "--version",
                                  "--closed-loop", "--open-loop", "--jobs", "--shard", "--run"}, "");
  const std::vector<std::string> extra = app.remaining();
  if (!extra.empty())
    usage_error("more than one scenario given ('" + single.scenario + "', '" + extra.front() +
                "'); use 'sbmpo-plan batch' for several");
  if (single.scenario.empty()) usage_error("no scenario file given");
  if (!seed_text.empty()) single.seed = parse_seed(seed_text);
  if (closed_loop) {
    if (!single.summary.empty() || !single.plot.empty() || single.partial)
      usage_error("--closed-loop writes its own outputs into --out DIR: --summary, --plot and --partial do not apply");
    ClosedLoopArgs c;
    c.scenario = single.scenario;
    c.out_dir = single.out;
    c.open_loop = open_loop;
    c.quiet = single.quiet;
    c.seed = single.seed;
    if (!cl_jobs_text.empty()) c.jobs = parse_positive_int(cl_jobs_text, "--jobs");
    if (!cl_shard_text.empty()) parse_shard(cl_shard_text, c.shard_k, c.shard_n);
    if (!cl_run_text.empty()) {
      if (cl_run_text.size() > 7 || cl_run_text.find_first_not_of("0123456789") != std::string::npos)
        usage_error("--run expects a run index (0, 1, ...), got '" + cl_run_text + "'");
      c.run_index = static_cast<int>(std::strtol(cl_run_text.c_str(), nullptr, 10));
    }
    return run_closed_loop(c);
  }
  if (open_loop || !cl_jobs_text.empty() || !cl_shard_text.empty() || !cl_run_text.empty())
    usage_error("--open-loop, --jobs, --shard and --run go with --closed-loop (or use 'sbmpo-plan batch')");
  return run_single(single);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_main(argc, argv);
  } catch (const std::bad_alloc&) {
    say("sbmpo-plan: out of memory (lower planner.max_nodes, or plan fewer scenarios at a time)");
    return kExitInvalid;
  } catch (const std::exception& e) {
    say(std::string("sbmpo-plan: ") + e.what());
    return kExitInvalid;
  } catch (...) {
    say("sbmpo-plan: unexpected error");
    return kExitInvalid;
  }
}
