// The output plan of every mode (issue 18): batch and shards check the results file against
// every scenario and every mesh before writing; closed-loop per-run files that are links to
// inputs are refused; campaign folders are replaced whole (an interrupted rerun leaves the old
// campaign as it was; the verifier detects a mix); all outputs of one run are all or nothing;
// every terminating signal removes temporaries and an inherited SIG_IGN is kept; the honest
// reports (empty shard, --run with --shard, n/a latencies, the seed recorded, empty metrics of
// invalid rows); one-line errors; '--' ends the options.
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_test_util.hpp"

namespace {

using clitest::exists;
using clitest::list_dir;
using clitest::no_temporaries;
using clitest::ScratchDir;
using clitest::slurp;
using clitest::Spawn;
using clitest::spawn;
using clitest::spit;

const char* const kGood = "name: good\nstart:\n  position: [-20, 10, 5]\ngoal:\n  position: [0, 0, 0]\n";
const char* const kMeshScenario =
    "name: rocky\nstart:\n  position: [-20, 10, 5]\ngoal:\n  position: [0, 0, 0]\n"
    "obstacles:\n  - mesh: {file: meshes/rock.obj, position: [-10.0, 30.0, 0.0]}\n";
const char* const kSlow = clitest::kSlowScenario;
const char* const kCampaign = R"(name: cl-test
start:
  position: [-101.0, -87.5, -111.2]
  attitude_euler_deg: [-45.0, -25.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
obstacles:
  - sphere: {center: [-50.0, -20.0, -80.0], radius: 5.0}
planner:
  objective: min_time
closed_loop:
  runs: 4
  seed: 3
  replan_every_s: 30.0
  replan_budget_s: 10.0
  dispersions:
    start_position_m: 1.0
    start_velocity_mps: 0.005
    thrust_scale: 0.02
)";

Spawn in_dir(const ScratchDir& d, std::vector<std::string> args) {
  Spawn s;
  s.args = std::move(args);
  s.cwd = d.path;
  return s;
}

void make_mesh(const ScratchDir& d) {
  ASSERT_EQ(::mkdir(d.file("meshes").c_str(), 0755), 0);
  spit(d.file("meshes/rock.obj"), slurp(std::string(SBMPO_SCRIPTS_DIR) + "/verify/tests/data/meshes/rock.obj"));
  ASSERT_FALSE(slurp(d.file("meshes/rock.obj")).empty());
}

std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

// ---- batch and shards ----

TEST(CliOutputPlan, BatchShardNeverTouchesAMeshOfAnyScenario) {
  ScratchDir d;
  make_mesh(d);
  const std::string mesh = slurp(d.file("meshes/rock.obj"));
  spit(d.file("good.yaml"), kGood);
  spit(d.file("debris-mesh.yaml"), kMeshScenario);
  // The critical case: the mesh belongs to a scenario outside the shard.
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--shard", "0/2"}, std::vector<std::string>{"--shard", "1/2"},
        std::vector<std::string>{}}) {
    std::vector<std::string> args = {"batch", "good.yaml", "debris-mesh.yaml", "--out", "meshes/rock.obj", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = spawn(in_dir(d, args));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err, "sbmpo-plan: --out 'meshes/rock.obj' would overwrite the mesh './meshes/rock.obj' "
                     "(obstacles[0].mesh.file)\n");
    EXPECT_EQ(slurp(d.file("meshes/rock.obj")), mesh) << "the mesh was overwritten";
  }
  // Through a symbolic link, and through a hard link.
  ASSERT_EQ(::symlink("meshes/rock.obj", d.file("link.csv").c_str()), 0);
  ASSERT_EQ(::link(d.file("meshes/rock.obj").c_str(), d.file("hard.csv").c_str()), 0);
  for (const char* out : {"link.csv", "hard.csv"}) {
    const auto r = spawn(in_dir(d, {"batch", "good.yaml", "debris-mesh.yaml", "--shard", "0/2", "--out", out}));
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  }
  EXPECT_EQ(slurp(d.file("meshes/rock.obj")), mesh);
  EXPECT_TRUE(no_temporaries(d.path));
  EXPECT_TRUE(no_temporaries(d.file("meshes")));
}

TEST(CliOutputPlan, EmptyShardExits1AndWritesNothing) {
  ScratchDir d;
  spit(d.file("good.yaml"), kGood);
  const auto r = spawn(in_dir(d, {"batch", "good.yaml", "--shard", "1/2", "--out", "r.csv"}));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "sbmpo-plan: batch: shard 1/2 holds no scenario (1 given); nothing planned, nothing written\n");
  EXPECT_FALSE(exists(d.file("r.csv")));
}

TEST(CliOutputPlan, InvalidBatchRowsHaveEmptyMetrics) {
  ScratchDir d;
  spit(d.file("bad.yaml"), "start: {position: [0, 0]}\ngoal: {position: [0, 0, 0]}\n");
  const auto r = spawn(in_dir(d, {"batch", "bad.yaml", "--out", "r.csv", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  const std::string csv = slurp(d.file("r.csv"));
  EXPECT_NE(csv.find("\nbad.yaml,,invalid,,,,,,,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",0,0,"), std::string::npos) << csv;
}

// ---- single mode: all or nothing, the plotter first ----

TEST(CliOutputPlan, BadPlotFormatFailsBeforePlanningAndWritesNothing) {
  ScratchDir d;
  spit(d.file("good.yaml"), kGood);
  const auto r = spawn(in_dir(d, {"good.yaml", "--out", "p.csv", "--summary", "p.json", "--plot", "x.exe"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot draw 'x.exe': 'exe' is not a plot format (png, pdf, svg, svgz, eps, ps)\n");
  EXPECT_TRUE(r.out.empty()) << "planned before the plot check: " << r.out;
  EXPECT_FALSE(exists(d.file("p.csv")));
  EXPECT_FALSE(exists(d.file("p.json")));
}

TEST(CliOutputPlan, AFailingSummaryLeavesTheOldCsv) {
  ScratchDir d;
  spit(d.file("good.yaml"), kGood);
  spit(d.file("p.csv"), "old\n");
  // /dev/full: every write fails with ENOSPC, after the plan, at the commit.
  const auto r = spawn(in_dir(d, {"good.yaml", "--out", "p.csv", "--summary", "/dev/full", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_EQ(slurp(d.file("p.csv")), "old\n") << "the CSV was replaced although the summary failed";
  EXPECT_TRUE(no_temporaries(d.path));
}

// ---- closed loop ----

TEST(CliOutputPlan, ClosedLoopRunFileLinkedToAnInputIsRefused) {
  ScratchDir d;
  spit(d.file("victim.yaml"), kCampaign);
  const std::string before = slurp(d.file("victim.yaml"));
  ASSERT_EQ(::mkdir(d.file("plant").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir(d.file("plant/cl-test").c_str(), 0755), 0);
  ASSERT_EQ(::symlink("../../victim.yaml", d.file("plant/cl-test/run-001.csv").c_str()), 0);
  const auto r = spawn(in_dir(d, {"victim.yaml", "--closed-loop", "--out", "plant", "--quiet"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sbmpo-plan: cannot write 'plant/cl-test/run-001.csv': it is a symbolic link to the scenario "
                   "'victim.yaml'; a campaign's run files are replaced, never followed\n");
  EXPECT_EQ(slurp(d.file("victim.yaml")), before);
  EXPECT_FALSE(exists(d.file("plant/cl-test.runs.csv")));
  // A hard link to the scenario is caught by identity.
  ASSERT_EQ(::unlink(d.file("plant/cl-test/run-001.csv").c_str()), 0);
  ASSERT_EQ(::link(d.file("victim.yaml").c_str(), d.file("plant/cl-test/run-001.csv").c_str()), 0);
  const auto h = spawn(in_dir(d, {"victim.yaml", "--closed-loop", "--out", "plant", "--quiet"}));
  EXPECT_EQ(h.code, 2);
  EXPECT_NE(h.err.find("would overwrite the scenario 'victim.yaml'"), std::string::npos) << h.err;
  EXPECT_EQ(slurp(d.file("victim.yaml")), before);
  // A user file in the campaign folder is not deleted by the replacement.
  ASSERT_EQ(::unlink(d.file("plant/cl-test/run-001.csv").c_str()), 0);
  spit(d.file("plant/cl-test/notes.txt"), "mine\n");
  const auto u = spawn(in_dir(d, {"victim.yaml", "--closed-loop", "--out", "plant", "--quiet"}));
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.err.find("it holds 'notes.txt'"), std::string::npos) << u.err;
  EXPECT_EQ(slurp(d.file("plant/cl-test/notes.txt")), "mine\n");
}

TEST(CliOutputPlan, ClosedLoopFailureCreatesNoFolder) {
  ScratchDir d;
  spit(d.file("s.yaml"), kCampaign);
  const auto r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "fresh", "--quiet"}));
  ASSERT_EQ(r.code, 0) << r.err;
  // A run of the same campaign whose plot cannot be drawn fails before planning, and leaves
  // neither a new folder nor a half campaign.
  Spawn s = in_dir(d, {"s.yaml", "--closed-loop", "--out", "other", "--quiet"});
  s.env = {"SBMPO_PYTHON=/nonexistent/python3"};
  const auto f = spawn(s);
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(count_lines(f.err), 1u) << f.err;
  EXPECT_FALSE(exists(d.file("other")));
}

TEST(CliOutputPlan, CampaignRerunInterruptedLeavesTheOldCampaign) {
  ScratchDir d;
  spit(d.file("s.yaml"), kCampaign);
  auto r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "c", "--quiet"}));
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::pair<std::string, std::string>> old;
  for (const std::string& n : {"cl-test.closed_loop.json", "cl-test.runs.csv", "cl-test/run-000.csv",
                               "cl-test/run-003.csv"})
    old.push_back({n, slurp(d.file("c/" + n))});
  // A rerun with another seed, interrupted once its temporary folder holds a run file.
  Spawn s = in_dir(d, {"s.yaml", "--closed-loop", "--out", "c", "--seed", "9", "--quiet"});
  s.signal_when = [&] {
    for (const std::string& n : list_dir(d.file("c")))
      if (n.rfind(".sbmpo-", 0) == 0 && !list_dir(d.file("c/" + n)).empty()) return true;
    return false;
  };
  r = spawn(s);
  EXPECT_EQ(r.code, 130) << r.err;
  for (const auto& [n, text] : old) EXPECT_EQ(slurp(d.file("c/" + n)), text) << n << " changed";
  EXPECT_EQ(list_dir(d.file("c/cl-test")).size(), 4u);
  EXPECT_TRUE(no_temporaries(d.file("c")));
  // A completed rerun replaces the whole campaign, and records its seed.
  r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "c", "--seed", "9", "--run", "2", "--quiet"}));
  ASSERT_LE(r.code, 1) << r.err;
  EXPECT_EQ(list_dir(d.file("c/cl-test")), std::vector<std::string>{"run-002.csv"});
  const nlohmann::json j = nlohmann::json::parse(slurp(d.file("c/cl-test.closed_loop.json")));
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["planner_seed"], 9);
  EXPECT_TRUE(no_temporaries(d.file("c")));
}

TEST(CliOutputPlan, CampaignVerifierDetectsAMix) {
  ScratchDir d;
  spit(d.file("s.yaml"), kCampaign);
  auto r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "a", "--quiet"}));
  ASSERT_EQ(r.code, 0) << r.err;
  r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "b", "--seed", "5", "--quiet"}));
  ASSERT_LE(r.code, 1) << r.err;
  // A run file of campaign b in campaign a: the verdicts may agree, the digests do not.
  spit(d.file("a/cl-test/run-001.csv"), slurp(d.file("b/cl-test/run-001.csv")));
  const std::string cmd = "cd " + d.path + " && /usr/bin/python3 " + SBMPO_SCRIPTS_DIR +
                          "/verify/verify_campaign.py s.yaml a > v.out 2> v.err";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 1) << slurp(d.file("v.out")) << slurp(d.file("v.err"));
  EXPECT_NE(slurp(d.file("v.err")).find("run-001.csv"), std::string::npos) << slurp(d.file("v.err"));
}

TEST(CliOutputPlan, OpenLoopReportsNoLatencyAsNotMeasured) {
  ScratchDir d;
  spit(d.file("s.yaml"), kCampaign);
  const auto r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--open-loop", "--out", "o", "--quiet"}));
  ASSERT_LE(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(d.file("o/cl-test.closed_loop.json")));
  EXPECT_TRUE(j["replan_latency_s"].is_null()) << j["replan_latency_s"];
  EXPECT_GT(j["nominal_plan_latency_s"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("rule_violations"));
  const std::string runs = slurp(d.file("o/cl-test.runs.csv"));
  EXPECT_NE(runs.find(",n/a,n/a,n/a,"), std::string::npos) << runs;
  EXPECT_NE(r.out.find("replan latency median n/a"), std::string::npos) << r.out;
}

// ---- arguments and errors ----

TEST(CliOutputPlan, RunWithShardIsRefused) {
  ScratchDir d;
  spit(d.file("s.yaml"), kCampaign);
  const auto r = spawn(in_dir(d, {"s.yaml", "--closed-loop", "--out", "x", "--run", "1", "--shard", "0/2"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "sbmpo-plan: --run N reproduces one run and --shard K/N takes a share of them: give one or the other");
  EXPECT_FALSE(exists(d.file("x")));
}

TEST(CliOutputPlan, DoubleDashEndsTheOptionsAndAScenarioMayBeNamedBatch) {
  ScratchDir d;
  spit(d.file("batch"), kGood);
  auto r = spawn(in_dir(d, {"--out", "b.csv", "--quiet", "--", "batch"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(exists(d.file("b.csv")));
  spit(d.file("-odd.yaml"), kGood);
  r = spawn(in_dir(d, {"batch", "--out", "r.csv", "--quiet", "--", "-odd.yaml", "batch"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count_lines(slurp(d.file("r.csv"))), 3u);
}

TEST(CliOutputPlan, NonUsageErrorsAreOneLine) {
  ScratchDir d;
  spit(d.file("good.yaml"), kGood);
  auto r = spawn(in_dir(d, {"good.yaml", "--out", "good.yaml"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  r = spawn(in_dir(d, {"missing.yaml"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
}

// ---- signals ----

TEST(CliOutputPlan, EveryTerminatingSignalRemovesTemporaries) {
  ScratchDir d;
  spit(d.file("a.yaml"), kGood);
  spit(d.file("slow.yaml"), kSlow);
  for (const int sig : {SIGQUIT, SIGUSR1, SIGUSR2, SIGXCPU, SIGXFSZ, SIGPIPE, SIGALRM}) {
    ::unlink(d.file("res.csv").c_str());
    Spawn s = in_dir(d, {"batch", "a.yaml", "slow.yaml", "--out", "res.csv", "--quiet"});
    s.signal_when = [&] {
      for (const std::string& n : list_dir(d.path))
        if (n.rfind(".sbmpo-", 0) == 0 && slurp(d.file(n)).find("\na.yaml,good,solved,") != std::string::npos)
          return true;
      return false;
    };
    s.signal = sig;
    const auto r = spawn(s);
    EXPECT_EQ(r.code, 128 + sig) << "signal " << sig << ": " << r.err;
    EXPECT_TRUE(no_temporaries(d.path)) << "signal " << sig;
  }
}

TEST(CliOutputPlan, InheritedIgnoredSighupIsKept) {
  ScratchDir d;
  spit(d.file("a.yaml"), kGood);
  Spawn s = in_dir(d, {"batch", "a.yaml", "a.yaml", "a.yaml", "--out", "res.csv", "--quiet"});
  s.ignored_signals = {SIGHUP};  // as nohup does
  bool sent = false;
  s.signal_when = [&] {
    for (const std::string& n : list_dir(d.path))
      if (n.rfind(".sbmpo-", 0) == 0) return sent = true;
    return false;
  };
  s.signal = SIGHUP;
  const auto r = spawn(s);
  ASSERT_TRUE(sent) << "the batch ended before the signal could be sent";
  EXPECT_EQ(r.code, 0) << "SIGHUP was not ignored: " << r.err;
  EXPECT_EQ(count_lines(slurp(d.file("res.csv"))), 4u);
}

// ---- bounds seen from the command line ----

TEST(CliOutputPlan, HugePassiveSafetyHorizonIsRefusedAtOnce) {
  ScratchDir d;
  // The issue's case: 1e12 s under HCW ran for more than 90 s inside the start-state check.
  spit(d.file("s.yaml"),
       "start:\n  position: [0, 0, 60]\ngoal:\n  position: [0, -2, 0]\ndynamics: {model: hcw, orbit_altitude_km: 400}\n"
       "approach:\n  port: {position: [0, -2, 0], axis: [0, -1, 0]}\n  keep_out_sphere: {center: [0, 0, 0], radius_m: 20}\n"
       "  passive_safety: {horizon_s: 1e12}\n");
  Spawn s = in_dir(d, {"s.yaml", "--out", "o.csv", "--quiet"});
  s.timeout_s = 30.0;
  const auto r = spawn(s);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("approach.passive_safety.horizon_s"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(d.file("o.csv")));
}
