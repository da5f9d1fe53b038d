// The truth models wired into the closed-loop campaign (issue 21), through sbmpo-plan: the
// shipped two-body campaign (examples/closed_loop/paper-cluttered-hcw-closed-loop-two-body.yaml)
// flies a different truth than the planner's (run 0 differs), its planner-truth twin with the
// throttle and white navigation spelled out is today's campaign byte for byte, on-off thrusters
// fire full thrust or nothing, the JSON records the truth, runs.csv the L1 propellant beside the
// L2 delta-v, and bad truth keys are one-line errors naming the key (exit 2).
#include <gtest/gtest.h>

#include <cmath>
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


const char* const kTwoBodyName = "paper-cluttered-hcw-closed-loop-two-body";

// SBMPO_EXAMPLES_DIR is examples/scenarios.
std::string two_body_yaml() {
  return slurp(std::string(SBMPO_EXAMPLES_DIR) + "/../closed_loop/" + kTwoBodyName + ".yaml");
}
std::string hcw_yaml() { return slurp(std::string(SBMPO_EXAMPLES_DIR) + "/paper-cluttered-hcw-closed-loop.yaml"); }

//! `text` with the line containing `key` replaced by `line` (an empty result when missing).
std::string with_line(std::string text, const std::string& key, const std::string& line) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto begin = text.rfind('\n', at) + 1;
  text.replace(begin, text.find('\n', at) - begin, line);
  return text;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    rows.push_back(f);
  }
  return rows;
}

//! Run 0 of the campaign `yaml` (written as NAME.yaml in `d`) into d/OUT; the exit code.
int run0(const clitest::ScratchDir& d, const std::string& yaml, const std::string& out) {
  const std::string f = out + ".yaml";
  spit(d.file(f), yaml);
  const auto r = run_plan_exe({f, "--closed-loop", "--out", out, "--run", "0", "--quiet"}, d.path);
  EXPECT_EQ(r.err, "") << out;
  return r.code;
}

}  // namespace

TEST(CliTruth, TwoBodyDiffersAndThePlannerTwinIsTodaysCampaign) {
  const clitest::ScratchDir d("sbmpo-truthwire");
  const std::string tb = two_body_yaml();
  ASSERT_NE(tb.find("model: two_body"), std::string::npos);
  // The twin: the planner truth, the throttle and white navigation without bias, spelled out.
  std::string twin = with_line(tb, "truth: {model: two_body", "  truth: {model: planner}");
  twin = with_line(twin, "thrusters: {min_impulse_Ns", "  thrusters: {min_impulse_Ns: 0}");
  twin = with_line(twin, "navigation_correlation_s:", "    navigation_correlation_s: 0");
  twin = with_line(twin, "navigation_bias:", "    navigation_bias: false");
  ASSERT_FALSE(twin.empty());
  EXPECT_EQ(run0(d, tb, "tb"), 0);
  EXPECT_EQ(run0(d, twin, "twin"), 0);
  EXPECT_EQ(run0(d, hcw_yaml(), "today"), 0);
  const std::string run_tb = slurp(d.file(std::string("tb/") + kTwoBodyName + "/run-000.csv"));
  const std::string run_twin = slurp(d.file(std::string("twin/") + kTwoBodyName + "/run-000.csv"));
  const std::string run_today = slurp(d.file("today/paper-cluttered-hcw-closed-loop/run-000.csv"));
  ASSERT_GT(run_tb.size(), 1000u);
  ASSERT_GT(run_today.size(), 1000u);
  EXPECT_EQ(run_twin, run_today) << "the defaults spelled out must be today's models bit for bit";
  EXPECT_NE(run_tb, run_twin) << "a two-body, on-off, Gauss-Markov run must differ from the planner truth's";

  // The JSON names what was flown; the verifier reads it.
  const auto j = nlohmann::json::parse(slurp(d.file(std::string("tb/") + kTwoBodyName + ".closed_loop.json")));
  EXPECT_EQ(j["truth"]["model"], "two_body");
  EXPECT_EQ(j["truth"]["j2"], true);
  EXPECT_GT(j["truth"]["mean_motion_rad_s"].get<double>(), 1e-3);
  EXPECT_EQ(j["thrusters"]["model"], "on_off_pwm");
  EXPECT_EQ(j["thrusters"]["min_impulse_Ns"], 0.01);
  EXPECT_EQ(j["dispersions"]["navigation_correlation_s"], 60.0);
  EXPECT_EQ(j["dispersions"]["navigation_bias"], true);
  const auto jt = nlohmann::json::parse(slurp(d.file(std::string("twin/") + kTwoBodyName + ".closed_loop.json")));
  EXPECT_EQ(jt["truth"]["model"], "planner");
  EXPECT_EQ(jt["thrusters"]["model"], "throttle");
  // L1 (six thrusters) beside L2 (one engine): L2 <= L1 <= sqrt(3) L2 on every run.
  for (const char* dir : {"tb/", "twin/"}) {
    const auto rows = csv_rows(slurp(d.file(std::string(dir) + kTwoBodyName + ".runs.csv")));
    ASSERT_EQ(rows.size(), 2u);
    std::size_t l2 = 0, l1 = 0;
    for (std::size_t i = 0; i < rows[0].size(); ++i) {
      if (rows[0][i] == "delta_v_mps") l2 = i;
      if (rows[0][i] == "propellant_delta_v_mps") l1 = i;
    }
    ASSERT_GT(l1, 0u);
    const double a = std::stod(rows[1][l2]), b = std::stod(rows[1][l1]);
    EXPECT_GT(a, 0.0);
    EXPECT_GE(b, a);
    EXPECT_LE(b, std::sqrt(3.0) * a * (1.0 + 1e-12));
    EXPECT_EQ(j["propellant_delta_v_mps"].is_object(), true);
  }
}

// Without hardware dispersions, on-off thrusters fire full thrust or nothing: every applied
// thrust component of the run file is 0 or +-max_thrust_N (1 N, the default).
TEST(CliTruth, OnOffThrustersFireFullThrustOrNothing) {
  const clitest::ScratchDir d("sbmpo-truthwire");
  std::string y = with_line(two_body_yaml(), "thrust_scale:", "    thrust_scale: 0");
  y = with_line(y, "thrust_misalignment_deg:", "    thrust_misalignment_deg: 0");
  ASSERT_FALSE(y.empty());
  EXPECT_EQ(run0(d, y, "onoff"), 0);
  const auto rows = csv_rows(slurp(d.file(std::string("onoff/") + kTwoBodyName + "/run-000.csv")));
  ASSERT_GT(rows.size(), 100u);
  int on = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    for (int k = 14; k < 17; ++k) {
      const double u = std::fabs(std::stod(rows[i][static_cast<std::size_t>(k)]));
      EXPECT_TRUE(u == 0.0 || u == 1.0) << "row " << i << " axis " << k - 14 << ": " << u;
      on += u == 1.0 ? 1 : 0;
    }
  EXPECT_GT(on, 100);
}

TEST(CliTruth, BadTruthKeysAreOneLineErrorsNamingTheKey) {
  const clitest::ScratchDir d("sbmpo-truthwire");
  const std::string tb = two_body_yaml();
  struct Case {
    std::string yaml, key;
  };
  std::string free_space = with_line(tb, "model: hcw", "  model: free_space");
  free_space = with_line(free_space, "orbit_altitude_km:", "");
  const std::vector<Case> cases = {
      {with_line(tb, "truth: {model", "  truth: {model: three_body}"), "closed_loop.truth.model"},
      {with_line(tb, "truth: {model", "  truth: {model: two_body, eccentricity: 1.0}"), "closed_loop.truth.eccentricity"},
      // perigee 6778 km (1 - 0.06) < R_E
      {with_line(tb, "truth: {model", "  truth: {model: two_body, eccentricity: 0.06}"), "closed_loop.truth.eccentricity"},
      {with_line(tb, "truth: {model", "  truth: {model: two_body, j3: true}"), "closed_loop.truth.j3"},
      {with_line(tb, "truth: {model", "  truth: {model: planner, j2: true}"), "closed_loop.truth.j2"},
      {with_line(tb, "truth: {model", "  truth: {model: two_body, tolerance: 1e-20}"), "closed_loop.truth.tolerance"},
      {with_line(tb, "thrusters: {", "  thrusters: {min_impulse_Ns: -0.01}"), "closed_loop.thrusters.min_impulse_Ns"},
      {with_line(tb, "thrusters: {", "  thrusters: {min_impulse_Ns: 5.0}"), "closed_loop.thrusters.min_impulse_Ns"},
      {with_line(tb, "thrusters: {", "  thrusters: {min_impulse_Ns: 0.01, policy: ceil}"), "closed_loop.thrusters.policy"},
      {with_line(tb, "navigation_correlation_s:", "    navigation_correlation_s: -60"),
       "closed_loop.dispersions.navigation_correlation_s"},
      {with_line(tb, "navigation_bias:", "    navigation_bias: 3"), "closed_loop.dispersions.navigation_bias"},
      {with_line(tb, "navigation_bias:", "    navigation_bias: true\n    navigation_range_reference_m: -5"),
       "closed_loop.dispersions.navigation_range_reference_m"},
      {with_line(tb, "navigation_bias:", "    navigation_bias: true\n    navigation_range_reference_m: 30\n    navigation_range_floor: 2"),
       "closed_loop.dispersions.navigation_range_floor"},
      {with_line(tb, "navigation_bias:", "    navigation_bias: true\n    navigation_range_floor: 0.2"),
       "closed_loop.dispersions.navigation_range_floor"},
      {free_space, "closed_loop.truth.model"},
  };
  int i = 0;
  for (const Case& c : cases) {
    ASSERT_FALSE(c.yaml.empty()) << c.key;
    const std::string f = "bad" + std::to_string(i++) + ".yaml";
    spit(d.file(f), c.yaml);
    const auto r = run_plan_exe({f, "--closed-loop", "--out", "o", "--run", "0", "--quiet"}, d.path);
    EXPECT_EQ(r.code, 2) << c.key << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.key << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_FALSE(fs::exists(d.dir() / "o")) << "nothing written for bad input";
}
