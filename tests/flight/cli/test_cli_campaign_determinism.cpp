// A closed-loop campaign with a work budget (closed_loop.replan_budget_expansions, the default)
// is bit-identical for any --jobs and any --shard split: every executed run file byte for byte,
// and the runs table and the JSON summary once their clock measurements (latencies, wall time,
// thread count) are set aside.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../cli/cli_test_util.hpp"

namespace fs = std::filesystem;
using clitest::run_plan_exe;
using clitest::slurp;
using clitest::spit;

namespace {

// The shipped campaign of paper (b) under HCW (its dispersions), cut to 6 runs with a small work
// budget: the replans search (the connection alone does not solve them), which is where a clock
// budget made campaigns differ.
std::string scenario_text() {
  std::string y = slurp(std::string(SBMPO_EXAMPLES_DIR) + "/paper-cluttered-hcw-closed-loop.yaml");
  const auto runs = y.find("  runs: 100");
  const auto budget = y.find("  replan_budget_expansions:");
  if (runs == std::string::npos || budget == std::string::npos) return "";
  y.replace(budget, y.find('\n', budget) - budget, "  replan_budget_expansions: 150");
  y.replace(runs, 11, "  runs: 6");
  return y;
}
const char* const kName = "paper-cluttered-hcw-closed-loop";


using clitest::split_csv;

//! runs.csv as {run -> row without the clock columns}.
std::map<std::string, std::string> runs_table(const fs::path& file) {
  static const std::set<std::string> clock = {"replan_latency_median_s", "replan_latency_max_s",
                                              "initial_plan_latency_s"};
  std::istringstream in(slurp(file.string()));
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = split_csv(header);
  std::map<std::string, std::string> rows;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> f = split_csv(line);
    std::string kept;
    for (std::size_t i = 0; i < f.size() && i < names.size(); ++i)
      if (!clock.count(names[i])) kept += names[i] + "=" + f[i] + ";";
    rows[f.at(0)] = kept;
  }
  return rows;
}

//! The summary without its clock measurements (runs_csv_fnv1a64 is the digest of a runs.csv that
//! holds the latency columns; runs_table compares its rows without them).
nlohmann::json summary(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(slurp(file.string()));
  for (const char* k : {"wall_time_s", "jobs", "replan_latency_s", "initial_plan_latency_s", "replan_cycle_cpu_s",
                        "cycle_cpu_s", "nominal_plan_latency_s", "runs_csv_fnv1a64"})
    j.erase(k);
  return j;
}

std::map<std::string, std::string> run_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir / kName)) out[e.path().filename().string()] = slurp(e.path().string());
  return out;
}

}  // namespace

TEST(CliCampaignDeterminism, JobsAndShardsGiveTheSameCampaign) {
  const clitest::ScratchDir s("sbmpo-determinism");
  const std::string text = scenario_text();
  ASSERT_FALSE(text.empty()) << "the shipped example has runs: 100 and a replan_budget_expansions line";
  spit((s.dir() / "det.yaml").string(), text);
  const std::string base = kName;
  const std::string dir = s.dir().string();
  const auto one = run_plan_exe({"det.yaml", "--closed-loop", "--out", "j1", "--jobs", "1", "--quiet"}, dir);
  ASSERT_TRUE(one.code == 0 || one.code == 1) << one.err;
  const auto eight = run_plan_exe({"det.yaml", "--closed-loop", "--out", "j8", "--jobs", "8", "--quiet"}, dir);
  ASSERT_TRUE(eight.code == 0 || eight.code == 1) << eight.err;
  const auto sh0 = run_plan_exe({"det.yaml", "--closed-loop", "--out", "s0", "--shard", "0/2", "--jobs", "3", "--quiet"}, dir);
  const auto sh1 = run_plan_exe({"det.yaml", "--closed-loop", "--out", "s1", "--shard", "1/2", "--quiet"}, dir);
  ASSERT_TRUE(sh0.code == 0 || sh0.code == 1) << sh0.err;
  ASSERT_TRUE(sh1.code == 0 || sh1.code == 1) << sh1.err;

  const nlohmann::json j1 = nlohmann::json::parse(slurp((s.dir() / ("j1/" + base + ".closed_loop.json")).string()));
  EXPECT_EQ(j1["replan_budget"], "expansions");
  EXPECT_GT(j1["replans_total"].get<int>(), 20) << "the runs replan";

  // Every executed run, byte for byte.
  const auto f1 = run_files(s.dir() / "j1"), f8 = run_files(s.dir() / "j8");
  auto fs01 = run_files(s.dir() / "s0");
  const auto fs1 = run_files(s.dir() / "s1");
  fs01.insert(fs1.begin(), fs1.end());
  ASSERT_EQ(f1.size(), 6u);
  EXPECT_TRUE(f1 == f8) << "--jobs 1 and --jobs 8 flew different runs";
  EXPECT_TRUE(f1 == fs01) << "the shards flew different runs";
  // The runs table and the summary, clock measurements aside.
  const auto t1 = runs_table(s.dir() / ("j1/" + base + ".runs.csv"));
  auto ts = runs_table(s.dir() / ("s0/" + base + ".runs.csv"));
  const auto ts1 = runs_table(s.dir() / ("s1/" + base + ".runs.csv"));
  ts.insert(ts1.begin(), ts1.end());
  EXPECT_EQ(t1, runs_table(s.dir() / ("j8/" + base + ".runs.csv")));
  EXPECT_EQ(t1, ts);
  EXPECT_EQ(summary(s.dir() / ("j1/" + base + ".closed_loop.json")), summary(s.dir() / ("j8/" + base + ".closed_loop.json")));
}
