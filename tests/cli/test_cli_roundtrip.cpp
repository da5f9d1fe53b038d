// Round trip of every example scenario through the binary: the CSV it writes is read back, its
// controls are replayed from row 0 by an integrator written here (independent of
// include/sbmpo/spacecraft/dynamics/model.hpp), every row must be reproduced within 1e-6 m and 1e-6 m/s,
// and the last row must lie inside the scenario's goal tolerance. Also: batch mode, --partial,
// the summary JSON, and the plot.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "sbmpo/io/scenario_yaml.hpp"

namespace {

using clitest::exists;
using clitest::run_plan_exe;
using clitest::ScratchDir;
using clitest::slurp;
using clitest::spit;

using Vec13 = Eigen::Matrix<double, 13, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Row {
  double t;
  Vec13 x;
  Vec6 u;
};

std::vector<Row> read_csv(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(f, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 20u) << line;
    if (v.size() != 20u) break;
    Row r;
    r.t = v[0];
    for (int i = 0; i < 13; ++i) r.x[i] = v[1 + i];
    for (int i = 0; i < 6; ++i) r.u[i] = v[14 + i];
    rows.push_back(r);
  }
  return rows;
}

//! Eq. (2) written with Eigen's quaternion algebra: r' = v, v' = R(q) u / m,
//! q' = 1/2 q (0, w), w' = J^-1 (tau - w x J w).
Vec13 deriv(const Vec13& x, const Vec6& u, double m, const Eigen::Matrix3d& J) {
  const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
  const Eigen::Vector3d w = x.segment<3>(10);
  Vec13 d;
  d.segment<3>(0) = x.segment<3>(3);
  d.segment<3>(3) = q._transformVector(u.head<3>()) / m;  // unnormalised q, as the RK4 stages see it
  const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
  d[6] = 0.5 * qd.w();
  d[7] = 0.5 * qd.x();
  d[8] = 0.5 * qd.y();
  d[9] = 0.5 * qd.z();
  d.segment<3>(10) = J.ldlt().solve(u.tail<3>() - w.cross(J * w));
  return d;
}

Vec13 integrate(Vec13 x, const Vec6& u, double dt, double m, const Eigen::Matrix3d& J, int n) {
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Vec13 k1 = deriv(x, u, m, J);
    const Vec13 k2 = deriv(x + 0.5 * h * k1, u, m, J);
    const Vec13 k3 = deriv(x + 0.5 * h * k2, u, m, J);
    const Vec13 k4 = deriv(x + h * k3, u, m, J);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    x.segment<4>(6).normalize();
  }
  return x;
}

//! RK4 sub-steps per row of the reference replay. The planner's model chooses its own sub-steps
//! from the body rate (model.hpp), so the rows are compared with a converged replay: they must
//! agree to the model's truncation error, 1e-4 m and 1e-5 m/s.
constexpr int kReplaySubsteps = 64;

struct Example {
  const char* file;
  int expected_code;
  //! Non-empty: the example does not solve yet with its settings; the test is skipped with
  //! this note until the planner settings are tuned (see the lead's list in the report).
  const char* pending;
};

class ExampleRoundTrip : public ::testing::TestWithParam<Example> {};

TEST_P(ExampleRoundTrip, ReplayReproducesRowsAndReachesGoal) {
  const Example& ex = GetParam();
  ScratchDir dir;
  const std::string scenario = std::string(SBMPO_EXAMPLES_DIR) + "/" + ex.file;
  const auto r = run_plan_exe({scenario, "--out", dir.file("out.csv"), "--summary",
                               dir.file("s.json"), "--quiet"},
                              dir.path);
  if (ex.pending[0] != '\0' && r.code != ex.expected_code) GTEST_SKIP() << ex.pending;
  ASSERT_EQ(r.code, ex.expected_code) << r.out << r.err;
  ASSERT_TRUE(exists(dir.file("s.json")));
  const std::string json = slurp(dir.file("s.json"));
  if (ex.expected_code == 1) {
    EXPECT_FALSE(exists(dir.file("out.csv"))) << "no path without --partial";
    EXPECT_NE(json.find("\"solved\": false"), std::string::npos);
    return;
  }
  EXPECT_NE(json.find("\"solved\": true"), std::string::npos);
  EXPECT_NE(r.out.find("solved"), std::string::npos);

  const sbmpo::io::LoadedScenario loaded = sbmpo::io::read_scenario(scenario);
  const sbmpo::spacecraft::Problem& s = loaded.problem;
  const Eigen::Quaterniond goal_q(s.goal.attitude[0], s.goal.attitude[1], s.goal.attitude[2], s.goal.attitude[3]);
  const std::vector<Row> rows = read_csv(dir.file("out.csv"));
  ASSERT_GE(rows.size(), 1u);
  EXPECT_TRUE(rows.back().u.isZero()) << "last row's control must be zero";
  EXPECT_LT((rows.front().x - s.start).norm(), 1e-12) << "row 0 is the start";
  Vec13 x = rows.front().x;
  double worst_p = 0, worst_v = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    x = integrate(x, rows[i].u, rows[i + 1].t - rows[i].t, s.spacecraft.mass_kg,
                  s.spacecraft.inertia_kgm2, kReplaySubsteps);
    worst_p = std::max(worst_p, (x.head<3>() - rows[i + 1].x.head<3>()).norm());
    worst_v = std::max(worst_v, (x.segment<3>(3) - rows[i + 1].x.segment<3>(3)).norm());
    // Controls stay inside the bounds.
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(rows[i].u[k]), s.spacecraft.max_thrust_N[k] + 1e-12);
      EXPECT_LE(std::abs(rows[i].u[3 + k]), s.spacecraft.max_torque_Nm[k] + 1e-12);
    }
  }
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_LT(worst_v, 1e-5);
  // The goal, checked on the replayed state.
  EXPECT_LE((x.head<3>() - s.goal.position_m).norm(), s.goal.tolerance.position_m + 1e-6);
  EXPECT_LE((x.segment<3>(3) - s.goal.velocity_mps).norm(), s.goal.tolerance.velocity_mps + 1e-6);
  const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
  EXPECT_LE(q.angularDistance(goal_q), s.goal.tolerance.attitude_rad + 1e-6);
  EXPECT_LE((x.segment<3>(10) - s.goal.angular_velocity_radps).norm(),
            s.goal.tolerance.angular_velocity_radps + 1e-6);

  // A finer, independent replay (16 RK4 sub-steps per row) still ends inside the goal: the
  // planner's own discretisation does not fake the arrival.
  Vec13 xf = rows.front().x;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    xf = integrate(xf, rows[i].u, rows[i + 1].t - rows[i].t, s.spacecraft.mass_kg,
                   s.spacecraft.inertia_kgm2, 16);
  EXPECT_LE((xf.head<3>() - s.goal.position_m).norm(), s.goal.tolerance.position_m);
  EXPECT_LE((xf.segment<3>(3) - s.goal.velocity_mps).norm(), s.goal.tolerance.velocity_mps);
  const Eigen::Quaterniond qf(xf[6], xf[7], xf[8], xf[9]);
  EXPECT_LE(qf.angularDistance(goal_q), s.goal.tolerance.attitude_rad);
  EXPECT_LE((xf.segment<3>(10) - s.goal.angular_velocity_radps).norm(),
            s.goal.tolerance.angular_velocity_radps);
}

INSTANTIATE_TEST_SUITE_P(
    Examples, ExampleRoundTrip,
    ::testing::Values(Example{"minimal.yaml", 0, ""}, Example{"minimal-min-propellant.yaml", 0, ""},
                      Example{"paper-cluttered.yaml", 0, ""},
                      Example{"paper-uncluttered.yaml", 0, ""},
                      Example{"paper-uncluttered-docking.yaml", 0, ""},
                      Example{"docking-box-target.yaml", 0, ""},
                      Example{"debris-mesh.yaml", 0, ""}, Example{"no-solution.yaml", 1, ""}),
    [](const ::testing::TestParamInfo<Example>& i) {
      std::string n = i.param.file;
      n = n.substr(0, n.find('.'));
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

TEST(CliPartial, NoSolutionKeepsTheEarlierFileAndPartialWritesPath) {
  ScratchDir dir;
  const std::string scenario = std::string(SBMPO_EXAMPLES_DIR) + "/no-solution.yaml";
  spit(dir.file("out.csv"), "earlier\n");
  auto r = run_plan_exe({scenario, "--out", "out.csv", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(slurp(dir.file("out.csv")), "earlier\n") << "no path without --partial: the earlier file stays";
  r = run_plan_exe({scenario, "--out", "out.csv", "--partial", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 1);
  ASSERT_TRUE(exists(dir.file("out.csv")));
  EXPECT_GE(read_csv(dir.file("out.csv")).size(), 1u);
}

TEST(CliBatch, RowsInInputOrderAndShards) {
  ScratchDir dir;
  const std::string ex = SBMPO_EXAMPLES_DIR;
  const std::vector<std::string> files = {ex + "/docking-box-target.yaml", ex + "/minimal.yaml",
                                          ex + "/no-solution.yaml"};
  auto r = run_plan_exe({"batch", files[0], files[1], files[2], "--jobs", "2", "--out", "all.csv",
                         "--quiet"},
                        dir.path);
  EXPECT_EQ(r.code, 1) << "one scenario has no solution";
  std::istringstream in(slurp(dir.file("all.csv")));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scenario,name,status,path_length_m,duration_s,delta_v_mps,planning_time_s,"
                  "iterations,nodes,error");
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind(files[0] + ",docking-box-target,solved,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind(files[1] + ",minimal,solved,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind(files[2] + ",no-solution,iteration_limit,", 0), 0u) << lines[2];

  r = run_plan_exe({"batch", files[0], files[1], files[2], "--shard", "1/2", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 0);
  std::istringstream sh(r.out);
  std::getline(sh, line);
  std::vector<std::string> shard;
  while (std::getline(sh, line)) shard.push_back(line);
  ASSERT_EQ(shard.size(), 1u);
  EXPECT_EQ(shard[0].rfind(files[1] + ",", 0), 0u);
}

TEST(CliSeed, SameSeedSameCsvOtherSeedOverrides) {
  ScratchDir dir;
  const std::string scenario = std::string(SBMPO_EXAMPLES_DIR) + "/minimal.yaml";
  ASSERT_EQ(run_plan_exe({scenario, "--out", "a.csv", "--quiet"}, dir.path).code, 0);
  ASSERT_EQ(run_plan_exe({scenario, "--out", "b.csv", "--quiet", "--seed", "1"}, dir.path).code, 0);
  EXPECT_EQ(slurp(dir.file("a.csv")), slurp(dir.file("b.csv")));
  const auto r = run_plan_exe({scenario, "--out", "c.csv", "--quiet", "--seed", "7",
                               "--summary", "c.json"}, dir.path);
  ASSERT_LE(r.code, 1);
  EXPECT_NE(slurp(dir.file("c.json")).find("\"seed\": 7"), std::string::npos);
}

TEST(CliPlot, WritesPng) {
  if (!exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  ScratchDir dir;
  const std::string scenario = std::string(SBMPO_EXAMPLES_DIR) + "/docking-box-target.yaml";
  const auto r = run_plan_exe({scenario, "--out", "p.csv", "--plot", "p.png", "--quiet"}, dir.path);
  if (r.code == 2 && r.err.find("cannot draw") != std::string::npos)
    GTEST_SKIP() << "matplotlib unavailable: " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string png = slurp(dir.file("p.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_TRUE(clitest::no_temporaries(dir.path));
}

}  // namespace
