// sbmpo-plan SCENARIO.yaml --closed-loop --out DIR: the campaign's outputs (JSON, runs CSV, one
// executed-trajectory CSV per run, plot), --run N reproducing one run alone, --shard, the
// independent verifier replaying the executed runs, and the errors (exit 2, one line naming the
// key) for hostile input.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"

namespace {

using clitest::exists;
using clitest::run_plan_exe;
using clitest::ScratchDir;
using clitest::slurp;
using clitest::spit;

// The paper's uncluttered rendezvous (fast to plan) with the issue's dispersions. The replan
// budget is far above what a replan takes, so that no replan stops on the clock and every run
// is a function of its seed alone.
const char* const kScenario = R"(name: cl-test
start:
  position: [-101.0, -87.5, -111.2]
  attitude_euler_deg: [-45.0, -25.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
obstacles:
  - sphere: {center: [-50.0, -20.0, -80.0], radius: 5.0}
planner:
  objective: min_time
)";
const char* const kBlock = R"(closed_loop:
  runs: 4
  seed: 3
  replan_every_s: 30.0
  replan_budget_s: 10.0
  dispersions:
    start_position_m: 1.0
    start_velocity_mps: 0.005
    start_attitude_deg: 1.0
    start_angular_velocity_deg_s: 0.05
    navigation_position_m: 0.05
    navigation_velocity_mps: 0.0005
    navigation_attitude_deg: 0.1
    navigation_angular_velocity_deg_s: 0.005
    thrust_scale: 0.02
    thrust_misalignment_deg: 0.5
    torque_scale: 0.02
)";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(CliClosedLoop, WritesTheCampaignOutputs) {
  ScratchDir d;
  spit(d.file("s.yaml"), std::string(kScenario) + kBlock);
  const auto r = run_plan_exe({"s.yaml", "--closed-loop", "--out", "out", "--jobs", "2", "--quiet"}, d.path);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4/4 runs succeeded"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(d.file("out/cl-test.closed_loop.json")));
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["successes"], 4);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 1.0);
  for (const char* k : {"delta_v_mps", "replan_latency_s", "replans_per_run", "final_error", "goal_tolerance",
                        "worst_obstacle_clearance_m", "nominal_delta_v_mps"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["delta_v_mps"].contains("p95"));
  EXPECT_TRUE(j["replan_latency_s"].contains("p99"));
  EXPECT_TRUE(j["final_error"]["position_m"].contains("p50"));
  EXPECT_GT(j["worst_obstacle_clearance_m"].get<double>(), 0.0);
  EXPECT_GT(j["replans_total"].get<int>(), 4) << "several replans per run";
  const auto runs = lines(slurp(d.file("out/cl-test.runs.csv")));
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0].rfind("run,seed,success,", 0), 0u);
  for (int k = 0; k < 4; ++k) {
    const std::string f = d.file("out/cl-test/run-00" + std::to_string(k) + ".csv");
    ASSERT_TRUE(exists(f)) << f;
    const auto rows = lines(slurp(f));
    EXPECT_EQ(rows[0], "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz,"
                       "cmd_ux,cmd_uy,cmd_uz,cmd_taux,cmd_tauy,cmd_tauz,mode,est_x,est_y,est_z,est_vx,est_vy,est_vz,"
                       "est_qw,est_qx,est_qy,est_qz,est_wx,est_wy,est_wz");
    EXPECT_GT(rows.size(), 100u);
  }
  EXPECT_TRUE(exists(d.file("out/cl-test.closed_loop.png")));

  // The independent verifier replays every executed run and agrees with the campaign.
  const std::string cmd = std::string("/usr/bin/python3 ") + SBMPO_SCRIPTS_DIR + "/verify/verify_campaign.py " +
                          d.file("s.yaml") + " " + d.file("out") + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;

  // --run 2 alone reproduces run 2 of the campaign, row for row.
  const std::string run2 = slurp(d.file("out/cl-test/run-002.csv"));
  const auto alone = run_plan_exe({"s.yaml", "--closed-loop", "--out", "alone", "--run", "2", "--quiet"}, d.path);
  ASSERT_EQ(alone.code, 0) << alone.err;
  EXPECT_EQ(slurp(d.file("alone/cl-test/run-002.csv")), run2);
  const auto alone_rows = lines(slurp(d.file("alone/cl-test.runs.csv")));
  ASSERT_EQ(alone_rows.size(), 2u);
  EXPECT_EQ(alone_rows[1].substr(0, alone_rows[1].find(",0.")), runs[3].substr(0, runs[3].find(",0.")))
      << "same seed and verdict";

  // --shard 1/2 keeps runs 1 and 3.
  const auto sh = run_plan_exe({"s.yaml", "--closed-loop", "--out", "shard", "--shard", "1/2", "--quiet"}, d.path);
  ASSERT_EQ(sh.code, 0) << sh.err;
  const auto sh_rows = lines(slurp(d.file("shard/cl-test.runs.csv")));
  ASSERT_EQ(sh_rows.size(), 3u);
  EXPECT_EQ(sh_rows[1].rfind("1,", 0), 0u);
  EXPECT_EQ(sh_rows[2].rfind("3,", 0), 0u);

  // Open loop: same dispersions, no replanning.
  const auto ol = run_plan_exe({"s.yaml", "--closed-loop", "--open-loop", "--out", "open", "--quiet"}, d.path);
  EXPECT_TRUE(ol.code == 0 || ol.code == 1) << ol.err;
  const nlohmann::json jo = nlohmann::json::parse(slurp(d.file("open/cl-test.closed_loop.json")));
  EXPECT_EQ(jo["mode"], "open_loop");
  EXPECT_EQ(jo["replans_total"], 0);
}

TEST(CliClosedLoop, HostileInputIsExit2WithTheKey) {
  ScratchDir d;
  struct Case {
    std::string yaml, expect;
    std::vector<std::string> extra;
  };
  std::string neg = std::string(kScenario) + kBlock;
  neg.replace(neg.find("start_position_m: 1.0"), 21, "start_position_m: -1.0");
  std::string zero = std::string(kScenario) + kBlock;
  zero.replace(zero.find("runs: 4"), 7, "runs: 0");
  const std::vector<Case> cases = {
      {zero, "closed_loop.runs", {}},
      {neg, "closed_loop.dispersions.start_position_m", {}},
      {kScenario, "closed_loop: missing", {}},
      {std::string(kScenario) + kBlock, "--run 9 is beyond", {"--run", "9"}},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string f = "h" + std::to_string(i++) + ".yaml";
    spit(d.file(f), c.yaml);
    std::vector<std::string> args = {f, "--closed-loop", "--out", "o"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = run_plan_exe(args, d.path);
    EXPECT_EQ(r.code, 2) << c.expect << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << "one line: " << r.err;
  }
  spit(d.file("ok.yaml"), std::string(kScenario) + kBlock);
  const auto no_out = run_plan_exe({"ok.yaml", "--closed-loop"}, d.path);
  EXPECT_EQ(no_out.code, 2);
  EXPECT_NE(no_out.err.find("--closed-loop needs --out DIR"), std::string::npos) << no_out.err;
  const auto jobs_alone = run_plan_exe({"ok.yaml", "--jobs", "2"}, d.path);
  EXPECT_EQ(jobs_alone.code, 2);
  EXPECT_NE(jobs_alone.err.find("go with --closed-loop"), std::string::npos) << jobs_alone.err;
  spit(d.file("file"), "x");
  const auto out_is_file = run_plan_exe({"ok.yaml", "--closed-loop", "--out", "file"}, d.path);
  EXPECT_EQ(out_is_file.code, 2);
  EXPECT_NE(out_is_file.err.find("not a directory"), std::string::npos) << out_is_file.err;
  EXPECT_FALSE(exists(d.file("o"))) << "nothing written for bad input";
}
