//! @file merge.cpp
//! sbmpo-plan merge DIR1 DIR2 ... --out DIR: merge the folders of `--closed-loop --shard K/N`
//! runs of ONE campaign into one campaign folder: DIR/NAME.runs.csv (every row, in run order),
//! DIR/NAME/run-NNN.csv (copied byte for byte) and DIR/NAME.closed_loop.json, its statistics
//! recomputed by the library's summarize() and the CLI's writer (io/campaign_json.hpp) from the
//! runs.csv rows. Each shard is checked first: one campaign per folder, its runs.csv's digest the
//! one its JSON records, every run file's digest the one its row records; the shards must be the
//! same campaign (name, mode, dynamics, runs, seeds, replanning, dispersions, tolerances, nominal
//! delta-v), no run twice, and every run present (unless --partial). Outputs follow the other
//! modes' rules (io/output_plan.hpp): no output is an input, everything is written to
//! temporaries and committed together, the run folder replaced whole.
//!
//! What the rows cannot give back, and what the merged JSON says instead:
//!  - the rows hold numbers to 10 significant digits (csv_num), so the spreads (delta-v, final
//!    errors, durations) agree with an unsharded run's to about 1e-10 relative, not to the bit;
//!  - the rows do not list each replan or guidance cycle: the merged `replan_latency_s`,
//!    `replan_expansions`, `replan_cycle_cpu_s`, `cycle_cpu_s` have the exact max (the shards'
//!    largest) and null median / p99;
//!  - replans_warm_incumbent, initial_plans_unsolved, aborted, fallbacks_unverified and
//!    uncertified_cycles are not in the rows: they are the sums of the shards' JSON counts (exact);
//!  - nominal_plan_latency_s is the first shard's, wall_time_s and jobs the shards' sums.
//! The JSON records the merge: `merged_from` (the shards' folders) and `merge_notes`.

#include "merge.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sbmpo/io/campaign_csv.hpp"
#include "sbmpo/io/campaign_folder.hpp"
#include "sbmpo/io/campaign_json.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/output_plan.hpp"
#include "sbmpo/io/text.hpp"
#include "stderr_lines.hpp"

namespace sbmpo::app {

namespace {

namespace sc = sbmpo::spacecraft;
using Json = nlohmann::ordered_json;  // the shard JSON read in its order

constexpr std::size_t kMaxFileBytes = std::size_t{1} << 30;  //!< a runs.csv or run file, 1 GiB

struct MergeError {
  std::string message;
};
[[noreturn]] void refuse(const std::string& m) { throw MergeError{m}; }

std::string read_file(const std::string& path, io::FileId* id = nullptr) {
  std::string text;
  const std::string err = io::read_capped(path, kMaxFileBytes, io::InputKind::RegularFile, text, id);
  if (!err.empty()) refuse("cannot read '" + path + "': " + err);
  return text;
}

//! One shard: its folder, files and rows.
struct Shard {
  std::string dir, stem, json_path, runs_path;
  Json json;
  std::vector<std::string> rows;  //!< runs.csv lines without the header, each with its '\n'
};

//! The one NAME.closed_loop.json of `dir` (its stem), or a refusal.
std::string campaign_stem(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) refuse("cannot read the shard folder '" + dir + "': " + std::strerror(errno));
  std::vector<std::string> stems;
  const std::string suffix = ".closed_loop.json";
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 && n[0] != '.')
      stems.push_back(n.substr(0, n.size() - suffix.size()));
  }
  ::closedir(d);
  if (stems.empty()) refuse("'" + dir + "' holds no NAME.closed_loop.json: not a --closed-loop output folder");
  if (stems.size() > 1)
    refuse("'" + dir + "' holds " + std::to_string(stems.size()) + " campaigns ('" + stems[0] + "', '" + stems[1] +
           "'); give one folder per shard");
  return stems[0];
}

const Json& need(const Shard& s, const char* key) {
  if (!s.json.contains(key)) refuse(s.json_path + ": " + key + ": missing: not a campaign JSON of this version");
  return s.json.at(key);
}

Shard read_shard(const std::string& dir) {
  Shard s;
  s.dir = dir;
  s.stem = campaign_stem(dir);
  s.json_path = dir + "/" + s.stem + ".closed_loop.json";
  s.runs_path = dir + "/" + s.stem + ".runs.csv";
  try {
    s.json = Json::parse(read_file(s.json_path));
  } catch (const Json::exception& e) {
    refuse(s.json_path + ": not valid JSON: " + e.what());
  }
  if (!s.json.is_object()) refuse(s.json_path + ": not a campaign JSON (expected an object)");
  if (s.json.contains("run")) refuse(s.json_path + ": the output of --run N (one run reproduced), not a shard");
  const std::string text = read_file(s.runs_path);
  const std::string header = io::kRunsHeader;
  if (text.compare(0, header.size(), header) != 0)
    refuse(s.runs_path + ": its header is not this version's runs.csv header");
  const std::string want = need(s, "runs_csv_fnv1a64").get<std::string>();
  if (io::hex64(io::fnv1a64(text)) != want)
    refuse(s.runs_path + ": its FNV-1a digest is not the one " + s.json_path + " records (" + want +
           "): the folder mixes two campaigns, or a file was edited");
  for (std::size_t at = header.size(); at < text.size();) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) refuse(s.runs_path + ": the last row is cut short");
    s.rows.push_back(text.substr(at, nl + 1 - at));
    at = nl + 1;
  }
  if (static_cast<long long>(s.rows.size()) != need(s, "runs").get<long long>())
    refuse(s.runs_path + ": " + std::to_string(s.rows.size()) + " rows, but " + s.json_path + " says " +
           need(s, "runs").dump() + " runs");
  return s;
}

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> f;
  std::size_t at = 0;
  for (;;) {
    const std::size_t c = row.find(',', at);
    f.push_back(row.substr(at, c == std::string::npos ? std::string::npos : c - at));
    if (c == std::string::npos) break;
    at = c + 1;
  }
  if (!f.empty() && !f.back().empty() && f.back().back() == '\n') f.back().pop_back();
  return f;
}

double number(const std::string& v, double if_empty, const std::string& where) {
  if (v.empty()) return if_empty;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0') refuse(where + ": '" + v + "' is not a number");
  return d;
}

//! The columns of io::kRunsHeader by name.
struct Columns {
  std::map<std::string, std::size_t> at;
  Columns() {
    std::string h = io::kRunsHeader;
    h.pop_back();  // '\n'
    std::size_t i = 0;
    for (std::size_t from = 0;; ++i) {
      const std::size_t c = h.find(',', from);
      at[h.substr(from, c == std::string::npos ? std::string::npos : c - from)] = i;
      if (c == std::string::npos) break;
      from = c + 1;
    }
  }
  std::size_t count() const { return at.size(); }
  const std::string& of(const std::vector<std::string>& f, const char* name) const { return f[at.at(name)]; }
};

//! A run of the runs.csv row `f` (split), as summarize() reads it: what the row holds. The rest
//! (replans_warm, aborted, ...) comes from the shards' JSON (see the file comment).
sc::RunOutcome outcome_of(const std::vector<std::string>& f, const Columns& c, const std::string& where) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (f.size() != c.count())
    refuse(where + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(c.count()));
  const auto flag = [&](const char* name) {
    const std::string& v = c.of(f, name);
    if (v != "0" && v != "1") refuse(where + ": " + name + ": '" + v + "' is not 0 or 1");
    return v == "1";
  };
  const auto integer = [&](const char* name) {
    const std::string& v = c.of(f, name);
    errno = 0;
    const unsigned long long x = std::strtoull(v.c_str(), nullptr, 10);
    if (v.empty() || v.size() > 20 || v.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE)
      refuse(where + ": " + name + ": '" + v + "' is not a non-negative 64-bit integer");
    return x;
  };
  const auto num = [&](const char* name, double if_empty) { return number(c.of(f, name), if_empty, where + ": " + name); };
  sc::RunOutcome r;
  r.index = static_cast<int>(integer("run"));
  r.seed = integer("seed");
  r.success = flag("success");
  r.in_goal = flag("in_goal");
  r.collision_free = flag("collision_free");
  r.obstacle_contact = flag("obstacle_contact");
  r.rule_violation = flag("rule_violation");
  r.duration_s = num("duration_s", 0.0);
  r.delta_v_mps = num("delta_v_mps", 0.0);
  r.propellant_delta_v_mps = num("propellant_delta_v_mps", 0.0);
  r.final_errors.position_m = num("final_position_error_m", 0.0);
  r.final_errors.velocity_mps = num("final_velocity_error_mps", 0.0);
  r.final_errors.attitude_rad = num("final_attitude_error_deg", 0.0) / kDeg;
  r.final_errors.angular_velocity_radps = num("final_angular_velocity_error_deg_s", 0.0) / kDeg;
  r.replans = static_cast<int>(integer("replans"));
  r.replans_unsolved = static_cast<int>(integer("replans_unsolved"));
  r.initial_plan_attempted = c.of(f, "initial_plan_latency_s") != "n/a";
  if (r.initial_plan_attempted) r.initial_plan_latency_s = num("initial_plan_latency_s", 0.0);
  r.min_clearance_m = num("min_clearance_m", kInf);
  r.fallbacks[static_cast<int>(sc::FlightMode::Coast)] = static_cast<int>(integer("fallbacks_coast"));
  r.fallbacks[static_cast<int>(sc::FlightMode::Avoid)] = static_cast<int>(integer("fallbacks_avoid"));
  r.fallbacks[static_cast<int>(sc::FlightMode::Hold)] = static_cast<int>(integer("fallbacks_hold"));
  r.fallback_time_s = num("fallback_time_s", 0.0);
  r.fallback_min_clearance_m = num("fallback_min_clearance_m", kInf);
  r.certification_failures = static_cast<int>(integer("certification_failures"));
  r.replans_uncertified = static_cast<int>(integer("replans_uncertified"));
  return r;
}

//! The keys two shards of one campaign agree on.
constexpr const char* kSameCampaign[] = {"name", "mode", "dynamics", "campaign_runs", "seed", "planner_seed",
                                         "replan_every_s", "replan_budget_s", "replan_goal_scale",
                                         "replan_improve_iterations", "dispersions", "goal_tolerance",
                                         "nominal_delta_v_mps", "replan_budget_expansions", "control_rate_hz",
                                         "thrust_reserve", "abort_horizon_s", "certify_clearance_fraction",
                                         "approach_margin", "truth", "thrusters"};

struct OutDir {
  std::string path;
  bool created = false;
  ~OutDir() {
    if (created) ::rmdir(path.c_str());  // removed again when still empty (nothing published)
  }
};

int merge(const MergeArgs& a) {
  std::vector<Shard> shards;
  for (const std::string& d : a.dirs) shards.push_back(read_shard(d));
  const Shard& first = shards.front();
  for (const Shard& s : shards) {
    for (const char* k : kSameCampaign)
      if (need(s, k) != need(first, k))
        refuse("'" + s.dir + "' is another campaign than '" + first.dir + "': " + k + " " + need(s, k).dump() +
               " vs " + need(first, k).dump() + "; merge only the shards of one campaign (same scenario, seed, runs)");
    if (s.stem != first.stem) refuse("'" + s.dir + "' holds campaign '" + s.stem + "', '" + first.dir + "' '" + first.stem + "'");
  }
  const int campaign_runs = need(first, "campaign_runs").get<int>();
  const std::string stem = first.stem;
  const int width = campaign_runs > 1000 ? static_cast<int>(std::to_string(campaign_runs - 1).size()) : 3;
  const auto run_name = [&](int k) {
    char num[32];
    std::snprintf(num, sizeof num, "%0*d", width, k);
    return std::string("run-") + num + ".csv";
  };

  // Every run once, its run file's digest the one its row records.
  const Columns columns;
  std::map<int, std::pair<const Shard*, std::string>> by_index;  // run -> (shard, row)
  io::OutputPlan plan;
  for (const Shard& s : shards) {
    plan.add_input("the shard file", s.json_path);
    plan.add_input("the shard file", s.runs_path);
    for (const std::string& row : s.rows) {
      const std::vector<std::string> f = split(row);
      const std::string where = s.runs_path + ": row '" + f[0] + "'";
      const int k = outcome_of(f, columns, where).index;
      if (k >= campaign_runs) refuse(where + ": run " + std::to_string(k) + " is beyond the campaign's runs");
      if (by_index.count(k))
        refuse("run " + std::to_string(k) + " is in both '" + by_index[k].first->dir + "' and '" + s.dir +
               "': give each shard once");
      by_index[k] = {&s, row};
      plan.add_input("the shard file", s.dir + "/" + stem + "/" + run_name(k));
    }
  }
  const int missing = campaign_runs - static_cast<int>(by_index.size());
  if (missing > 0 && !a.allow_partial) {
    int first_missing = 0;
    while (by_index.count(first_missing)) ++first_missing;
    refuse(std::to_string(missing) + " of the campaign's " + std::to_string(campaign_runs) + " runs are missing (run " +
           std::to_string(first_missing) + " first): give every shard, or --partial to merge what is there");
  }

  // The output plan, checked before anything is written.
  OutDir out{a.out};
  struct stat st {};
  if (::stat(a.out.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) refuse("--out: '" + a.out + "' exists and is not a directory");
  } else if (::mkdir(a.out.c_str(), 0777) != 0) {
    refuse("--out: cannot create the directory '" + a.out + "': " + std::strerror(errno));
  } else {
    out.created = true;
  }
  const std::string base = a.out + "/" + stem;
  int i_json = -1, i_runs = -1;
  if (std::string e = plan.add_output("--out", base + ".closed_loop.json", &i_json); !e.empty()) refuse(e);
  if (std::string e = plan.add_output("--out", base + ".runs.csv", &i_runs); !e.empty()) refuse(e);
  if (std::string e = plan.check(); !e.empty()) refuse(e);
  io::CampaignFolder folder;
  if (std::string e = folder.prepare(a.out, stem, plan.inputs()); !e.empty()) refuse(e);
  if (std::string e = folder.create(); !e.empty()) refuse(e);
  struct Discard {  // the temporaries go with any refusal from here on
    io::CampaignFolder& f;
    io::OutputPlan& p;
    bool armed = true;
    ~Discard() {
      if (armed) {
        p.abort_all();
        f.discard();
      }
    }
  } discard{folder, plan};

  std::vector<sc::RunOutcome> outcomes;
  std::string runs_text = io::kRunsHeader;
  for (const auto& [k, src] : by_index) {
    const std::vector<std::string> f = split(src.second);
    outcomes.push_back(outcome_of(f, columns, src.first->runs_path + ": run " + std::to_string(k)));
    const std::string run_path = src.first->dir + "/" + stem + "/" + run_name(k);
    const std::string text = read_file(run_path);
    const std::string& digest = columns.of(f, "run_file_fnv1a64");
    if (io::hex64(io::fnv1a64(text)) != digest)
      refuse(run_path + ": its FNV-1a digest is not the one its runs.csv row records (" + digest +
             "): the folder mixes two campaigns, or a file was edited");
    if (std::string e = folder.write(run_name(k), text); !e.empty()) refuse(e);
    runs_text += src.second;
  }
  const sc::CampaignSummary sum = sc::summarize(outcomes);

  // The statistics as the CLI writes them, then what the rows do not hold, from the shards.
  io::CampaignInfo info;
  info.scenario_file = need(first, "scenario").get<std::string>();
  info.name = need(first, "name").get<std::string>();
  info.mode = need(first, "mode").get<std::string>();
  info.dynamics = need(first, "dynamics").get<std::string>();
  info.campaign_runs = campaign_runs;
  info.seed = need(first, "seed").get<std::uint64_t>();
  info.planner_seed = need(first, "planner_seed").get<std::uint64_t>();
  info.nominal_delta_v_mps = need(first, "nominal_delta_v_mps").get<double>();
  info.nominal_plan_latency_s = need(first, "nominal_plan_latency_s").get<double>();
  info.jobs = 0;
  for (const Shard& s : shards) {
    info.wall_time_s += need(s, "wall_time_s").get<double>();
    info.jobs += need(s, "jobs").get<int>();
  }
  info.runs_csv_digest = io::fnv1a64(runs_text);
  const bool open_loop = info.mode == "open_loop";
  io::ClosedLoopSettings cl;  // only its replanning keys are written; copied from the shard below
  io::Json j = io::campaign_json(info, cl, sum, open_loop);
  // The campaign's settings (the keys every shard agrees on, kSameCampaign), as the shards wrote them.
  for (const char* k : kSameCampaign)
    if (first.json.contains(k)) j[k] = first.json.at(k);
  if (j.contains("replan_budget_expansions") && j["replan_budget_expansions"].is_number())
    j["replan_budget"] = j["replan_budget_expansions"].get<double>() > 0 ? "expansions" : "wall_clock";
  // Counts the rows do not hold: the sums of the shards'.
  for (const char* k : {"replans_warm_incumbent", "aborted", "initial_plans_unsolved", "fallbacks_unverified",
                        "uncertified_cycles"}) {
    if (!j.contains(k)) continue;
    long long total = 0;
    for (const Shard& s : shards) total += need(s, k).get<long long>();
    j[k] = total;
  }
  // Spreads of per-replan / per-cycle figures the rows do not list: the max of the shards' maxima
  // (exact), the median and p99 unknown (null).
  for (const char* k : {"replan_latency_s", "replan_expansions", "replan_cycle_cpu_s", "cycle_cpu_s"}) {
    if (!j.contains(k) || j[k].is_null()) continue;
    double mx = -std::numeric_limits<double>::infinity();
    for (const Shard& s : shards)
      if (s.json.contains(k) && s.json.at(k).is_object() && s.json.at(k).contains("max"))
        mx = std::max(mx, s.json.at(k).at("max").get<double>());
    j[k] = io::Json{{"median", nullptr}, {"p99", nullptr}, {"max", mx}};
  }
  io::Json from = io::Json::array();
  for (const Shard& s : shards) from.push_back(io::valid_utf8(s.dir));
  j["merged_from"] = from;
  j["merge_notes"] =
      "statistics recomputed from the shards' runs.csv rows (10 significant digits); replan_latency_s, "
      "replan_expansions, replan_cycle_cpu_s, cycle_cpu_s: the rows do not list each replan or cycle, so only the max "
      "(the shards' largest) is known, the median and p99 are null; replans_warm_incumbent, aborted, "
      "initial_plans_unsolved, fallbacks_unverified, uncertified_cycles: sums of the shards'; wall_time_s, jobs: sums "
      "of the shards'; nominal_plan_latency_s: the first shard's";

  std::string err = plan.stage(i_json, io::json_text(j));
  if (err.empty()) err = plan.stage(i_runs, runs_text);
  if (err.empty()) err = plan.finish_all();
  if (err.empty()) err = folder.finish();
  if (err.empty()) {
    io::detail::out::SignalBlock block;
    err = folder.publish();
    if (err.empty()) err = plan.publish_all();
  }
  if (!err.empty()) refuse(err);
  discard.armed = false;
  out.created = false;
  if (!a.quiet)
    std::cout << io::terminal_safe(info.name) << ": merged " << shards.size() << " shard(s), " << sum.successes << "/"
              << sum.runs << " runs succeeded, " << sum.collisions << " collided; outputs in "
              << io::terminal_safe(a.out) << std::endl;
  return sum.successes == sum.runs ? kExitSolved : kExitNoSolution;
}

}  // namespace

int run_merge(const MergeArgs& a) {
  if (a.dirs.empty()) usage_error("merge: no shard folder given (sbmpo-plan merge DIR1 DIR2 ... --out DIR)");
  if (a.out.empty()) usage_error("merge: --out DIR is required (the merged campaign's folder)");
  if (a.out == "-") usage_error("merge writes several files: --out must be a directory, not '-'");
  try {
    return merge(a);
  } catch (const MergeError& e) {
    say("sbmpo-plan merge: " + e.message);
    return kExitInvalid;
  }
}

}  // namespace sbmpo::app
