// Unit tests of the scenario parser (src/scenario.*) and the output writers (src/output.*).

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "output.hpp"
#include "scenario.hpp"

namespace {

using sbmpo::cli::parse_scenario;
using sbmpo::cli::Scenario;
using sbmpo::cli::ScenarioError;

constexpr double kPi = 3.14159265358979323846;

Scenario parse(const std::string& y) { return parse_scenario(y, "s.yaml", "."); }

std::string error_of(const std::string& y) {
  try {
    parse(y);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioParser, MinimalTakesEveryDefault) {
  const Scenario s = parse("start: {position: [-20, 10, 5]}\ngoal: {position: [0, 0, 0]}\n");
  const sbmpo::spacecraft::RendezvousSettings D{};  // the library's defaults
  EXPECT_EQ(s.name, "s");
  EXPECT_DOUBLE_EQ(s.spacecraft.mass_kg, 100.0);
  EXPECT_DOUBLE_EQ(s.spacecraft.inertia_kgm2(1, 1), 16.67);
  EXPECT_DOUBLE_EQ(s.spacecraft.max_torque_Nm[2], 0.055);
  EXPECT_EQ(s.planner.objective, D.objective);
  EXPECT_DOUBLE_EQ(s.planner.step_s, D.step_s);
  EXPECT_EQ(s.planner.samples_per_expansion, D.samples_per_expansion);
  EXPECT_EQ(s.planner.max_nodes, D.max_nodes);
  EXPECT_DOUBLE_EQ(s.planner.grid_quaternion, D.grid_quaternion);
  EXPECT_DOUBLE_EQ(s.planner.time_budget_s, sbmpo::cli::PlannerDefaults::time_budget_s);
  EXPECT_EQ(s.planner.imminent_collision, sbmpo::cli::PlannerDefaults::imminent_collision);
  EXPECT_DOUBLE_EQ(s.tolerance.position_m, 1.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.start.velocity_mps.isZero());
  EXPECT_DOUBLE_EQ(s.start.attitude.w(), 1.0);
}

TEST(ScenarioParser, UnitsAreConvertedToSi) {
  const Scenario s = parse(
      "start:\n  position: [1, 2, 3]\n  angular_velocity_deg_s: [180, 0, -90]\n"
      "goal:\n  position: [0, 0, 0]\n  tolerance: {attitude_deg: 90, angular_velocity_deg_s: 18}\n"
      "planner:\n  grid: {attitude_deg: 45, angular_velocity_rad_s: 0.2}\n");
  EXPECT_NEAR(s.start.angular_velocity_radps[0], kPi, 1e-15);
  EXPECT_NEAR(s.start.angular_velocity_radps[2], -kPi / 2, 1e-15);
  EXPECT_NEAR(s.tolerance.attitude_rad, kPi / 2, 1e-15);
  EXPECT_NEAR(s.tolerance.angular_velocity_radps, kPi / 10, 1e-15);
  EXPECT_NEAR(s.planner.grid_quaternion, 0.5 * kPi / 4, 1e-15);  // a rotation moves q by half
  EXPECT_DOUBLE_EQ(s.planner.grid_angular_velocity_radps, 0.2);
}

TEST(ScenarioParser, EulerIsIntrinsicZyx) {
  const Scenario s = parse(
      "start:\n  position: [1, 2, 3]\n  attitude_euler_deg: [-45, -25, 0]\ngoal: {position: [0, 0, 0]}\n");
  const Eigen::Matrix3d R = s.start.attitude.toRotationMatrix();
  const double y = -45 * kPi / 180, p = -25 * kPi / 180;
  // Body x axis in the target frame for R = Rz(yaw) Ry(pitch).
  EXPECT_NEAR(R(0, 0), std::cos(y) * std::cos(p), 1e-12);
  EXPECT_NEAR(R(1, 0), std::sin(y) * std::cos(p), 1e-12);
  EXPECT_NEAR(R(2, 0), -std::sin(p), 1e-12);
  // Yaw alone rotates body x toward target y.
  const Eigen::Vector3d x = sbmpo::cli::quaternion_from_euler_zyx(kPi / 2, 0, 0) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-12);
}

TEST(ScenarioParser, NearUnitQuaternionIsNormalised) {
  const Scenario s = parse(
      "start:\n  position: [1, 2, 3]\n  attitude_quaternion: [0.0000005, 1, 0, 0]\ngoal: {position: [0, 0, 0]}\n");
  EXPECT_NEAR(s.start.attitude.norm(), 1.0, 1e-15);
  EXPECT_EQ(s.start.vector()[7], s.start.attitude.x());  // layout (w, x, y, z) at 6..9
  EXPECT_NE(error_of("start:\n  position: [1, 2, 3]\n  attitude_quaternion: [1.00001, 0, 0, 0]\n"
                     "goal: {position: [0, 0, 0]}\n")
                .find("quaternion norm is 1.00001"),
            std::string::npos);
}

TEST(ScenarioParser, FullInertiaMatrix) {
  const Scenario s = parse(
      "start: {position: [1, 2, 3]}\ngoal: {position: [0, 0, 0]}\n"
      "spacecraft:\n  inertia: [[10, 1, 0], [1, 12, 0], [0, 0, 14]]\n");
  EXPECT_DOUBLE_EQ(s.spacecraft.inertia_kgm2(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(s.spacecraft.inertia_kgm2(2, 2), 14.0);
  EXPECT_EQ(error_of("start: {position: [1, 2, 3]}\ngoal: {position: [0, 0, 0]}\n"
                     "spacecraft:\n  inertia: [[10, 1], [1, 12, 0], [0, 0, 14]]\n"),
            "s.yaml: spacecraft.inertia[0]: expected a list of 3 numbers, got 2 elements");
}

TEST(ScenarioParser, ObstaclesAndMeshPathsResolve) {
  const Scenario s = parse_scenario(
      "start: {position: [-20, 10, 5]}\ngoal: {position: [0, 0, 0]}\nobstacles:\n"
      "  - sphere: {center: [-10, 0, 0], radius: 2}\n"
      "  - box: {center: [5, 5, 5], size: [1, 2, 3], attitude_euler_deg: [90, 0, 0]}\n"
      "  - cylinder: {center: [-5, 5, 5], radius: 1, length: 3}\n"
      "  - mesh: {file: meshes/rock.obj, position: [-10, 8, 0], scale: 2}\n",
      "x/debris.yaml", SBMPO_EXAMPLES_DIR);
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[1].key_path, "obstacles[1].box");
  EXPECT_EQ(s.obstacles[3].mesh_path, std::string(SBMPO_EXAMPLES_DIR) + "/meshes/rock.obj");
  EXPECT_DOUBLE_EQ(s.obstacles[3].scale, 2.0);
}

TEST(ScenarioParser, SignedDistances) {
  sbmpo::cli::Obstacle b;
  b.kind = sbmpo::cli::Obstacle::Kind::Box;
  b.size_m = Eigen::Vector3d(2, 4, 6);
  b.attitude = sbmpo::cli::quaternion_from_euler_zyx(kPi / 2, 0, 0);  // local x -> target y
  EXPECT_NEAR(sbmpo::cli::signed_distance(b, Eigen::Vector3d(0, 3, 0)), 2.0, 1e-12);
  EXPECT_NEAR(sbmpo::cli::signed_distance(b, Eigen::Vector3d(0, 0, 0)), -1.0, 1e-12);
  sbmpo::cli::Obstacle c;
  c.kind = sbmpo::cli::Obstacle::Kind::Cylinder;
  c.radius_m = 1;
  c.length_m = 4;
  EXPECT_NEAR(sbmpo::cli::signed_distance(c, Eigen::Vector3d(3, 0, 0)), 2.0, 1e-12);
  EXPECT_NEAR(sbmpo::cli::signed_distance(c, Eigen::Vector3d(0, 0, 5)), 3.0, 1e-12);
}

TEST(ScenarioParser, EditDistanceAndSuggestion) {
  EXPECT_EQ(sbmpo::cli::edit_distance("postion", "position"), 1u);
  EXPECT_EQ(sbmpo::cli::edit_distance("", "abc"), 3u);
  EXPECT_EQ(sbmpo::cli::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(error_of("start: {position: [1, 2, 3]}\ngoal: {position: [0, 0, 0], tolerence: {}}\n"),
            "s.yaml: goal.tolerence: unknown key 'tolerence' (did you mean 'tolerance'?)");
}

TEST(ScenarioParser, SyntaxErrorHasLineAndColumn) {
  try {
    parse("start:\n  position: [1, 2, 3]\n\tgoal: x\n");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_GT(e.column(), 0);
    EXPECT_EQ(std::string(e.what()).rfind("s.yaml:3:", 0), 0u) << e.what();
  }
}

TEST(Output, CsvHeaderRowsAndRoundTripDigits) {
  sbmpo::cli::Trajectory t;
  sbmpo::cli::StateVec x = sbmpo::cli::StateVec::Zero();
  x[0] = 0.1 + 0.2;  // not representable in short decimal
  x[6] = 1.0;
  t.times_s = {0.0, 2.0};
  t.states = {x, x};
  sbmpo::cli::ControlVec u;
  u << 1, -1, 0.5, 0.055, 0, -0.055;
  t.controls = {u};
  std::ostringstream os;
  sbmpo::cli::write_trajectory_csv(os, t);
  std::istringstream in(os.str());
  std::string header, row0, row1;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  EXPECT_EQ(header, "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz");
  EXPECT_EQ(row0.substr(0, row0.find(',', 2)), "0,0.30000000000000004");
  EXPECT_NE(row0.find(",1,-1,0.5,0.055,0,-0.055"), std::string::npos) << row0;
  EXPECT_EQ(row1.substr(row1.size() - 12), ",0,0,0,0,0,0");
}

TEST(Output, JsonStringsAreEscaped) {
  EXPECT_EQ(sbmpo::cli::json_string("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(sbmpo::cli::json_number(std::nan("")), "null");
  sbmpo::cli::SummaryInfo i;
  i.name = "q\"uote";
  std::ostringstream os;
  sbmpo::cli::write_summary_json(os, i);
  EXPECT_NE(os.str().find("\"name\": \"q\\\"uote\""), std::string::npos);
}

}  // namespace
