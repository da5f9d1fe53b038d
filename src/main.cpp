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
#include <cstdlib>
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
  if (s.closed_loop) notes.push_back(s.file + ": closed_loop: parsed and validated; the closed-loop simulator is not part of this version");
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
    if (!shard_text.empty()) {
      const std::string& v = shard_text;
      const auto slash = v.find('/');
      if (slash == std::string::npos) usage_error("--shard expects K/N, got '" + v + "'");
      const std::string ks = v.substr(0, slash), ns = v.substr(slash + 1);
      if (ks.empty() || ks.size() > 6 || ks.find_first_not_of("0123456789") != std::string::npos)
        usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
      batch.shard_n = parse_positive_int(ns, "--shard N");
      batch.shard_k = static_cast<int>(std::strtol(ks.c_str(), nullptr, 10));
      if (batch.shard_k >= batch.shard_n) usage_error("--shard expects K/N with 0 <= K < N, got '" + v + "'");
    }
    return run_batch(batch);
  }
  reject_extras(app.remaining(), {"--out", "--summary", "--plot", "--partial", "--quiet", "--seed", "--help", "--version"}, "");
  const std::vector<std::string> extra = app.remaining();
  if (!extra.empty())
    usage_error("more than one scenario given ('" + single.scenario + "', '" + extra.front() +
                "'); use 'sbmpo-plan batch' for several");
  if (single.scenario.empty()) usage_error("no scenario file given");
  if (!seed_text.empty()) single.seed = parse_seed(seed_text);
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
