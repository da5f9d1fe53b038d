// The shipped docking campaigns (examples/closed_loop/approach-*-closed-loop.yaml), cut to a few
// runs, flown by sbmpo-plan: every run docks inside the capture envelope with every approach
// rule kept on the executed truth, and ends at the port (contact with the mechanism ends a
// run) long before the time cap. Campaigns are functions of their seeds (work budgets), so
// these runs are the same on every machine.
#include <gtest/gtest.h>

#include <filesystem>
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


using clitest::split_csv;

void expect_docks(const std::string& stem, int runs, double nominal_s) {
  SCOPED_TRACE(stem);
  const clitest::ScratchDir s("sbmpo-docking");
  std::string y = slurp(std::string(SBMPO_EXAMPLES_DIR) + "/../closed_loop/" + stem + ".yaml");
  const auto at = y.find("  runs: 100");
  ASSERT_NE(at, std::string::npos);
  y.replace(at, 11, "  runs: " + std::to_string(runs));
  const fs::path scenario = s.dir() / (stem + ".yaml");
  spit(scenario.string(), y);
  const auto r = run_plan_exe({scenario.string(), "--closed-loop", "--out", (s.dir() / "out").string(), "--jobs", "2", "--quiet"},
                              s.dir().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp((s.dir() / "out" / (stem + ".closed_loop.json")).string()));
  EXPECT_EQ(j.at("successes").get<int>(), runs);
  EXPECT_EQ(j.at("collisions").get<int>(), 0);
  EXPECT_EQ(j.at("rule_violations").get<int>(), 0);
  // Each run ends at the port: inside twice the nominal plan's duration (the cap is 4x).
  std::istringstream in(slurp((s.dir() / "out" / (stem + ".runs.csv")).string()));
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = split_csv(header);
  std::size_t dur = names.size(), goal = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "duration_s") dur = i;
    if (names[i] == "in_goal") goal = i;
  }
  ASSERT_LT(dur, names.size());
  ASSERT_LT(goal, names.size());
  int rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    const std::vector<std::string> f = split_csv(line);
    EXPECT_EQ(f.at(goal), "1") << line;
    EXPECT_LT(std::stod(f.at(dur)), 2.0 * nominal_s) << line;
  }
  EXPECT_EQ(rows, runs);
}

TEST(DockingCampaign, VbarRunsDock) { expect_docks("approach-vbar-hcw-200m-closed-loop", 4, 2295.0); }
TEST(DockingCampaign, RbarRunsDock) { expect_docks("approach-rbar-hcw-150m-closed-loop", 4, 1539.0); }
TEST(DockingCampaign, FlyaroundRunsDock) { expect_docks("approach-flyaround-hcw-closed-loop", 4, 2648.5); }

}  // namespace
