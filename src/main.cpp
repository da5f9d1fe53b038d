//! @file main.cpp
//! sbmpo-plan: plan spacecraft rendezvous scenarios from YAML files. This file parses the
//! arguments (CLI11) and hands them to one mode (modes.hpp): single.cpp, batch.cpp,
//! campaign.cpp. Exit codes: 0 solved (batch: all solved), 1 no solution within the limits
//! (batch: at least one unsolved, none invalid; an empty shard), 2 invalid input, bad usage,
//! an output that cannot be written, or out of memory; 128 + N when stopped by signal N.

#include <cerrno>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "merge.hpp"
#include "modes.hpp"
#include "sbmpo/io/output_files.hpp"
#include "sbmpo/io/text.hpp"
#include "sbmpo/version.hpp"
#include "stderr_lines.hpp"

namespace {

namespace io = sbmpo::io;
using sbmpo::app::usage_error;

const char* const kFooter = R"(
Outputs are written to a temporary file beside them and renamed into place once complete, all
outputs of one run together; an existing file keeps its mode and owner; a device or FIFO
(/dev/null, a named pipe) is written through; '-' is standard output. No output may be an input
(a scenario, a mesh: all of a batch's, in or out of the shard) or another output. A scenario read
from standard input ('-' or /dev/stdin) needs --out. '--' ends the options.

Exit codes: 0 solved, 1 no solution within the limits (batch: some unsolved; an empty shard),
            2 invalid input, usage, an output that cannot be written, or out of memory,
            128+N stopped by signal N.
Errors are one line on stderr: FILE: KEY.PATH: MESSAGE (syntax errors FILE:LINE:COL: ...).
)";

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
  sbmpo::app::capture_library_stderr();
  using sbmpo::app::kUsage;
  CLI::App app{std::string(kUsage) + "\nPlan a 6-DOF spacecraft rendezvous with Sampling-Based Model Predictive "
                                     "Optimization (Francis et al., AIAA GNC 2013).",
               "sbmpo-plan"};
  app.footer(kFooter);
  app.allow_extras();
  app.set_version_flag("--version", std::string("sbmpo-plan ") + sbmpo::version_string);
  sbmpo::app::SingleArgs single;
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

  sbmpo::app::BatchArgs batch;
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

  sbmpo::app::MergeArgs merge;
  CLI::App* mg = app.add_subcommand("merge", "merge the --closed-loop --shard K/N output folders of one campaign into one");
  mg->allow_extras();
  mg->add_option("dirs", merge.dirs, "the shards' --out folders");
  mg->add_option("--out", merge.out, "the merged campaign's folder (not one of the shards')")->type_name("DIR");
  mg->add_flag("--partial", merge.allow_partial, "merge even when some of the campaign's runs are missing");
  mg->add_flag("--quiet", merge.quiet, "no summary line on stdout");

  // '--' ends the options: what follows is scenario files, whatever their names ("batch",
  // "--out"); CLI11 parses what comes before.
  std::vector<char*> before(argv, argv + argc);
  std::vector<std::string> after;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      before.assign(argv, argv + i);
      after.assign(argv + i + 1, argv + argc);
      break;
    }
  try {
    app.parse(static_cast<int>(before.size()), before.data());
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
    batch.files.insert(batch.files.end(), after.begin(), after.end());
    if (!jobs_text.empty()) batch.jobs = parse_positive_int(jobs_text, "--jobs");
    if (!batch_seed_text.empty()) batch.seed = parse_seed(batch_seed_text);
    if (!shard_text.empty()) parse_shard(shard_text, batch.shard_k, batch.shard_n);
    return sbmpo::app::run_batch(batch);
  }
  if (mg->parsed()) {
    reject_extras(mg->remaining(), {"--out", "--partial", "--quiet", "--help"}, "merge ");
    for (const std::string& e : mg->remaining()) merge.dirs.push_back(e);
    merge.dirs.insert(merge.dirs.end(), after.begin(), after.end());
    return sbmpo::app::run_merge(merge);
  }
  reject_extras(app.remaining(), {"--out", "--summary", "--plot", "--partial", "--quiet", "--seed", "--help", "--version",
                                  "--closed-loop", "--open-loop", "--jobs", "--shard", "--run"}, "");
  std::vector<std::string> extra = app.remaining();
  extra.insert(extra.end(), after.begin(), after.end());
  if (single.scenario.empty() && !extra.empty()) {
    single.scenario = extra.front();
    extra.erase(extra.begin());
  }
  if (!extra.empty())
    usage_error("more than one scenario given ('" + single.scenario + "', '" + extra.front() +
                "'); use 'sbmpo-plan batch' for several");
  if (single.scenario.empty()) usage_error("no scenario file given");
  if (!seed_text.empty()) single.seed = parse_seed(seed_text);
  if (closed_loop) {
    if (!single.summary.empty() || !single.plot.empty() || single.partial)
      usage_error("--closed-loop writes its own outputs into --out DIR: --summary, --plot and --partial do not apply");
    sbmpo::app::ClosedLoopArgs c;
    c.scenario = single.scenario;
    c.out_dir = single.out;
    c.open_loop = open_loop;
    c.quiet = single.quiet;
    c.seed = single.seed;
    if (!cl_jobs_text.empty()) c.jobs = parse_positive_int(cl_jobs_text, "--jobs");
    if (!cl_shard_text.empty()) parse_shard(cl_shard_text, c.shard_k, c.shard_n);
    if (!cl_run_text.empty() && !cl_shard_text.empty())
      usage_error("--run N reproduces one run and --shard K/N takes a share of them: give one or the other");
    if (!cl_run_text.empty()) {
      if (cl_run_text.size() > 7 || cl_run_text.find_first_not_of("0123456789") != std::string::npos)
        usage_error("--run expects a run index (0, 1, ...), got '" + cl_run_text + "'");
      c.run_index = static_cast<int>(std::strtol(cl_run_text.c_str(), nullptr, 10));
    }
    return sbmpo::app::run_closed_loop(c);
  }
  if (open_loop || !cl_jobs_text.empty() || !cl_shard_text.empty() || !cl_run_text.empty())
    usage_error("--open-loop, --jobs, --shard and --run go with --closed-loop (or use 'sbmpo-plan batch')");
  return sbmpo::app::run_single(single);
}

}  // namespace

int main(int argc, char** argv) {
  using sbmpo::app::kExitInvalid;
  using sbmpo::app::say;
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
