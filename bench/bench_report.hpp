#pragma once
//! @file bench_report.hpp
//! Reporting helpers shared by bench/compare and bench/scaling: the machine and commit a result
//! belongs to, a dated Markdown section replaced in place in bench/RESULTS.md, and OMPL benchmark
//! log files (the grammar of OMPL's doc/markdown/benchmark.md, "The benchmark logfile format"),
//! so ompl_benchmark_statistics.py and Planner Arena can load sbmpo's runs next to OMPL's.

#include <string>
#include <utility>
#include <vector>

namespace bench {

struct Machine {
  std::string cpu_model;  //!< "model name" of /proc/cpuinfo
  int cores = 0;          //!< logical CPUs listed in /proc/cpuinfo
  std::string hostname;
};
Machine machine();

//! `git rev-parse --short HEAD` in `source_dir`, plus "-dirty" when bench/ has uncommitted
//! changes; "unknown" without git.
std::string git_commit(const std::string& source_dir);

//! Local date and time, "YYYY-MM-DD HH:MM".
std::string now_string();
//! ISO 8601 local time, "YYYY-MM-DDTHH:MM:SS" (OMPL's log "Starting at").
std::string now_iso();

//! Replace the section between "<!-- BEGIN key -->" and "<!-- END key -->" of the Markdown file
//! `path` with `body` (markers included), or append it when absent. Returns false on I/O error.
bool replace_markdown_section(const std::string& path, const std::string& key,
                              const std::string& body);

//! Where a benchmark's results go: always `SBMPO_BENCH_BINARY_DIR/results/KEY.md` (the build
//! folder; running a benchmark never edits the source tree), and with `update_source`
//! (`--update-results`) also the KEY section of bench/RESULTS.md. Returns false on I/O error.
bool publish_section(const std::string& key, const std::string& body, bool update_source);

//! One planner's runs in an OMPL benchmark log.
struct LogPlanner {
  std::string name;                                          //!< e.g. "sbmpo", "control_SST"
  std::vector<std::pair<std::string, std::string>> common;   //!< "name = value" settings
  std::vector<std::string> properties;                       //!< "time REAL", "solved BOOLEAN", ...
  std::vector<std::vector<std::string>> runs;                //!< one value per property ("" = none)
};

struct LogExperiment {
  std::string name;
  std::string setup;      //!< free text (multi-line allowed)
  double time_limit_s = 0.0;
  double memory_limit_mb = 0.0;
  int runs_per_planner = 0;
  double total_time_s = 0.0;
  unsigned long seed = 0;
  std::vector<LogPlanner> planners;
};

//! Write `e` as an OMPL benchmark log at `path`. Returns false on I/O error.
bool write_ompl_log(const std::string& path, const LogExperiment& e, const std::string& version);

//! Median of `v` (NaN for an empty vector); `v` is copied.
double median(std::vector<double> v);

//! printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

//! Create directory `path` and its parents; true if it exists afterwards.
bool make_dirs(const std::string& path);

}  // namespace bench
