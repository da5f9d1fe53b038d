// Unit tests of the scenario reader (sbmpo/io/scenario_yaml.hpp) and the writers
// (trajectory_csv.hpp, summary_json.hpp, text.hpp): the Problem they fill, the new blocks
// (dynamics, approach, closed_loop, target), the errors for values that are finite but unusable,
// and the text that reaches a terminal or a JSON file.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <type_traits>
#include <variant>

#include <nlohmann/json.hpp>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/io/text.hpp"
#include "sbmpo/io/trajectory_csv.hpp"

namespace {

namespace io = sbmpo::io;
namespace sc = sbmpo::spacecraft;
using io::ScenarioError;

constexpr double kPi = 3.14159265358979323846;
const std::string kSG = "start: {position: [-20, 10, 5]}\ngoal: {position: [0, 0, 0]}\n";

io::LoadedScenario parse(const std::string& y) { return io::parse_scenario(y, "s.yaml", "."); }

std::string error_of(const std::string& y) {
  try {
    parse(y);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioParser, MinimalTakesEveryDefault) {
  const io::LoadedScenario s = parse(kSG);
  const sc::Problem& p = s.problem;
  const sc::RendezvousSettings D{};  // the library's defaults
  EXPECT_EQ(p.name, "s");
  EXPECT_DOUBLE_EQ(p.spacecraft.mass_kg, 100.0);
  EXPECT_DOUBLE_EQ(p.spacecraft.inertia_kgm2(1, 1), 16.67);
  EXPECT_DOUBLE_EQ(p.spacecraft.max_torque_Nm[2], 0.055);
  EXPECT_EQ(p.planner.objective, D.objective);
  EXPECT_DOUBLE_EQ(p.planner.step_s, D.step_s);
  EXPECT_EQ(p.planner.samples_per_expansion, D.samples_per_expansion);
  EXPECT_EQ(p.planner.max_nodes, D.max_nodes);
  EXPECT_DOUBLE_EQ(p.planner.grid_quaternion, D.grid_quaternion);
  EXPECT_EQ(p.planner.imminent_collision, D.imminent_collision);
  EXPECT_DOUBLE_EQ(p.planner.clearance_m, D.clearance_m);
  EXPECT_DOUBLE_EQ(p.planner.time_budget_s, io::ReadOptions{}.default_time_budget_s);
  EXPECT_DOUBLE_EQ(p.goal.tolerance.position_m, sc::standard_tolerance().position_m);
  EXPECT_TRUE(p.obstacles.empty());
  EXPECT_TRUE(p.start.segment<3>(sc::kVel).isZero());
  EXPECT_DOUBLE_EQ(p.start[sc::kQuat], 1.0);
  EXPECT_EQ(p.dynamics.model, sc::DynamicsChoice::Model::FreeSpace);
  EXPECT_FALSE(p.approach.enabled);
  EXPECT_FALSE(s.closed_loop.has_value());
  EXPECT_FALSE(p.validate());
}

TEST(ScenarioParser, UnitsAreConvertedToSi) {
  const sc::Problem p = parse(
      "start:\n  position: [1, 2, 3]\n  angular_velocity_deg_s: [180, 0, -90]\n"
      "goal:\n  position: [0, 0, 0]\n  tolerance: {attitude_deg: 90, angular_velocity_deg_s: 18}\n"
      "planner:\n  grid: {attitude_deg: 45, angular_velocity_rad_s: 0.2}\n").problem;
  EXPECT_NEAR(p.start[sc::kOmega], kPi, 1e-15);
  EXPECT_NEAR(p.start[sc::kOmega + 2], -kPi / 2, 1e-15);
  EXPECT_NEAR(p.goal.tolerance.attitude_rad, kPi / 2, 1e-15);
  EXPECT_NEAR(p.goal.tolerance.angular_velocity_radps, kPi / 10, 1e-15);
  EXPECT_NEAR(p.planner.grid_quaternion, 0.5 * kPi / 4, 1e-15);  // a rotation moves q by half
  EXPECT_DOUBLE_EQ(p.planner.grid_angular_velocity_radps, 0.2);
}

TEST(ScenarioParser, EulerIsIntrinsicZyxThroughTheLibrary) {
  const sc::Problem p = parse(
      "start:\n  position: [1, 2, 3]\n  attitude_euler_deg: [-45, -25, 0]\ngoal: {position: [0, 0, 0]}\n").problem;
  const Eigen::Matrix3d R = sc::rotation_matrix(p.start.segment<4>(sc::kQuat));
  const double y = -45 * kPi / 180, pt = -25 * kPi / 180;
  EXPECT_NEAR(R(0, 0), std::cos(y) * std::cos(pt), 1e-12);
  EXPECT_NEAR(R(1, 0), std::sin(y) * std::cos(pt), 1e-12);
  EXPECT_NEAR(R(2, 0), -std::sin(pt), 1e-12);
}

TEST(ScenarioParser, NearUnitQuaternionIsNormalised) {
  const sc::Problem p = parse(
      "start:\n  position: [1, 2, 3]\n  attitude_quaternion: [0.0000005, 1, 0, 0]\ngoal: {position: [0, 0, 0]}\n").problem;
  EXPECT_NEAR(p.start.segment<4>(sc::kQuat).norm(), 1.0, 1e-15);
  EXPECT_NE(error_of("start:\n  position: [1, 2, 3]\n  attitude_quaternion: [1.00001, 0, 0, 0]\n"
                     "goal: {position: [0, 0, 0]}\n").find("quaternion norm is 1.00001"),
            std::string::npos);
}

TEST(ScenarioParser, FullInertiaMatrix) {
  const sc::Problem p = parse(kSG + "spacecraft:\n  inertia: [[10, 1, 0], [1, 12, 0], [0, 0, 14]]\n").problem;
  EXPECT_DOUBLE_EQ(p.spacecraft.inertia_kgm2(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(p.spacecraft.inertia_kgm2(2, 2), 14.0);
  EXPECT_EQ(error_of(kSG + "spacecraft:\n  inertia: [[10, 1], [1, 12, 0], [0, 0, 14]]\n"),
            "s.yaml: spacecraft.inertia[0]: expected a list of 3 numbers, got 2 elements");
}

TEST(ScenarioParser, ObstaclesFillTheProblemAndMeshesLoad) {
  const io::LoadedScenario s = io::parse_scenario(
      kSG + "obstacles:\n"
            "  - sphere: {center: [-10, 0, 0], radius: 2}\n"
            "  - box: {center: [5, 5, 5], size: [1, 2, 3], attitude_euler_deg: [90, 0, 0], target: true}\n"
            "  - cylinder: {center: [-5, 5, 5], radius: 1, length: 3}\n"
            "  - mesh: {file: meshes/rock.obj, position: [-10, 8, 0], scale: 2}\n"
            "  - mesh: {file: meshes/rock.obj, position: [-10, -8, 0]}\n",
      "x/debris.yaml", SBMPO_EXAMPLES_DIR);
  const sc::Problem& p = s.problem;
  ASSERT_EQ(p.obstacles.size(), 5u);
  EXPECT_STREQ(p.obstacles[1].kind_name(), "box");
  EXPECT_TRUE(p.obstacles[1].target_body);
  EXPECT_FALSE(p.obstacles[0].target_body);
  const auto& mesh = std::get<sc::obstacles::Mesh>(p.obstacles[3].shape);
  EXPECT_DOUBLE_EQ(mesh.scale, 2.0);
  ASSERT_TRUE(mesh.triangles);
  EXPECT_FALSE(mesh.triangles->triangles.empty());
  // The same file is read once and shared.
  EXPECT_EQ(mesh.triangles, std::get<sc::obstacles::Mesh>(p.obstacles[4].shape).triangles);
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].path, std::string(SBMPO_EXAMPLES_DIR) + "/meshes/rock.obj");
  EXPECT_EQ(s.meshes[0].key_path, "obstacles[3].mesh.file");
  EXPECT_TRUE(s.meshes[0].id.valid);
}

// ---- new keys: dynamics, approach, closed_loop ----

TEST(ScenarioParser, DynamicsFreeSpaceAndHcw) {
  EXPECT_EQ(parse(kSG + "dynamics: {model: free_space}\n").problem.dynamics.model,
            sc::DynamicsChoice::Model::FreeSpace);
  const sc::Problem a = parse(kSG + "dynamics: {model: hcw, mean_motion_rad_s: 0.0011, gravity_gradient: true}\n").problem;
  EXPECT_EQ(a.dynamics.model, sc::DynamicsChoice::Model::Hcw);
  EXPECT_DOUBLE_EQ(a.dynamics.mean_motion_radps, 0.0011);
  EXPECT_TRUE(a.dynamics.gravity_gradient);
  const sc::Problem b = parse(kSG + "dynamics: {model: hcw, orbit_altitude_km: 400}\n").problem;
  // n = sqrt(mu / (Re + h)^3): about 1.131e-3 rad/s at 400 km (a 92.6-minute orbit).
  EXPECT_NEAR(b.dynamics.mean_motion_radps, std::sqrt(398600.4418 / std::pow(6378.137 + 400.0, 3)), 1e-15);
  EXPECT_NEAR(2 * kPi / b.dynamics.mean_motion_radps / 60.0, 92.6, 0.1);
  EXPECT_FALSE(b.dynamics.gravity_gradient);
  EXPECT_EQ(error_of(kSG + "dynamics: {model: hcw}\n"),
            "s.yaml: dynamics: model hcw needs mean_motion_rad_s or orbit_altitude_km");
  EXPECT_EQ(error_of(kSG + "dynamics: {model: hcw, mean_motion_rad_s: 0.001, orbit_altitude_km: 400}\n"),
            "s.yaml: dynamics: give either mean_motion_rad_s or orbit_altitude_km, not both");
  EXPECT_EQ(error_of(kSG + "dynamics: {model: hwc}\n"),
            "s.yaml: dynamics.model: unknown value 'hwc' (did you mean 'hcw'?); expected one of: free_space hcw");
  EXPECT_EQ(error_of(kSG + "dynamics: {model: free_space, gravity_gradient: true}\n"),
            "s.yaml: dynamics.gravity_gradient: applies only with model: hcw");
  EXPECT_EQ(error_of(kSG + "dynamics: {model: hcw, mean_motion_rad_s: 0.5}\n"),
            "s.yaml: dynamics.mean_motion_rad_s: must be an orbital rate in [1e-6, 0.01] rad/s");
  EXPECT_EQ(error_of(kSG + "dynamics: {model: hcw, orbit_altitude_km: -7000}\n"),
            "s.yaml: dynamics.orbit_altitude_km: must be in (0, 1e6] km above the Earth's equatorial radius, got -7000");
  EXPECT_EQ(error_of(kSG + "dynamics: {modle: hcw}\n"),
            "s.yaml: dynamics.modle: unknown key 'modle' (did you mean 'model'?)");
}

TEST(ScenarioParser, ApproachBlockAsTheIssueWritesIt) {
  const sc::Problem p = parse(kSG +
                              "approach:\n"
                              "  port: {position: [0.0, -2.0, 0.0], axis: [0.0, -3.0, 0.0]}\n"
                              "  cone: {half_angle_deg: 10.0, range_m: 30.0}\n"
                              "  closing_speed: {per_m: 0.01, floor_mps: 0.03}\n"
                              "  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 20.0}\n"
                              "  plume: {range_m: 20.0, half_angle_deg: 30.0}\n"
                              "  passive_safety: {horizon_s: 1800.0}\n").problem;
  const sc::ApproachRules& a = p.approach;
  EXPECT_TRUE(a.enabled);
  EXPECT_EQ(a.port_position_m, Eigen::Vector3d(0, -2, 0));
  EXPECT_NEAR((a.port_axis - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-15) << "axis normalised";
  EXPECT_TRUE(a.cone.enabled);
  EXPECT_NEAR(a.cone.half_angle_rad, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(a.cone.range_m, 30.0);
  EXPECT_DOUBLE_EQ(a.closing_speed.per_s, 0.01);
  EXPECT_DOUBLE_EQ(a.closing_speed.floor_mps, 0.03);
  EXPECT_DOUBLE_EQ(a.keep_out.radius_m, 20.0);
  EXPECT_NEAR(a.plume.half_angle_rad, kPi / 6, 1e-15);
  EXPECT_DOUBLE_EQ(a.passive_safety.horizon_s, 1800.0);
  EXPECT_EQ(a.validate(), nullptr);
  // Only the port: every rule off.
  const sc::Problem q = parse(kSG + "approach: {port: {position: [0, 0, 1], axis: [0, 0, 1]}}\n").problem;
  EXPECT_TRUE(q.approach.enabled);
  EXPECT_FALSE(q.approach.cone.enabled || q.approach.plume.enabled || q.approach.keep_out.enabled);

  EXPECT_EQ(error_of(kSG + "approach: {port: {position: [0, 0, 0], axis: [0, 0, 0]}}\n"),
            "s.yaml: approach.port.axis: must be a non-zero direction");
  EXPECT_EQ(error_of(kSG + "approach: {cone: {half_angle_deg: 10, range_m: 30}}\n"),
            "s.yaml: approach.port: required key is missing");
  EXPECT_EQ(error_of(kSG + "approach:\n  port: {position: [0, 0, 0], axis: [1, 0, 0]}\n  cone: {half_angle_deg: 95, range_m: 30}\n"),
            "s.yaml: approach.cone.half_angle_deg: must be in (0, 89.999] deg, got 95");
  EXPECT_EQ(error_of(kSG + "approach:\n  port: {position: [0, 0, 0], axis: [1, 0, 0]}\n  passive_safety: {horizon_s: 10}\n"),
            "s.yaml: approach.passive_safety: needs a keep-out zone (approach.keep_out_sphere, keep_out_ellipsoid or "
            "keep_out: the region free drift must avoid)");
  EXPECT_EQ(error_of(kSG + "approach:\n  port: {position: [0, 0, 0], axis: [1, 0, 0]}\n  plum: {range_m: 1}\n"),
            "s.yaml: approach.plum: unknown key 'plum' (did you mean 'plume'?)");
}

TEST(ScenarioParser, ClosedLoopBlock) {
  const io::LoadedScenario s = parse(kSG +
                                     "closed_loop:\n  runs: 500\n  seed: 42\n  replan_every_s: 30\n"
                                     "  dispersions: {start_position_m: 1.0, navigation_attitude_deg: 0.5, "
                                     "thrust_scale: 0.02, thrust_misalignment_deg: 1.0}\n");
  ASSERT_TRUE(s.closed_loop.has_value());
  EXPECT_EQ(s.closed_loop->runs, 500);
  EXPECT_EQ(s.closed_loop->seed, 42u);
  EXPECT_DOUBLE_EQ(s.closed_loop->replan_every_s, 30.0);
  EXPECT_DOUBLE_EQ(s.closed_loop->dispersions.start_position_m, 1.0);
  EXPECT_DOUBLE_EQ(s.closed_loop->dispersions.navigation_attitude_deg, 0.5);
  EXPECT_DOUBLE_EQ(s.closed_loop->dispersions.thrust_scale, 0.02);
  EXPECT_DOUBLE_EQ(s.closed_loop->dispersions.torque_scale, 0.0);
  const io::LoadedScenario d = parse(kSG + "closed_loop: {}\n");
  ASSERT_TRUE(d.closed_loop.has_value());
  EXPECT_EQ(d.closed_loop->runs, io::ClosedLoopSettings{}.runs);
  EXPECT_EQ(error_of(kSG + "closed_loop: {runs: 0}\n"), "s.yaml: closed_loop.runs: must be between 1 and 1000000, got 0");
  EXPECT_EQ(error_of(kSG + "closed_loop: {dispersions: {thrust_scale: 3}}\n"),
            "s.yaml: closed_loop.dispersions.thrust_scale: must be at most 1, got 3");
  EXPECT_EQ(error_of(kSG + "closed_loop: {dispersions: {start_position_m: -1}}\n"),
            "s.yaml: closed_loop.dispersions.start_position_m: must be zero or positive, got -1");
  EXPECT_EQ(error_of(kSG + "closed_loop: {dispersions: {torque_scal: 0.1}}\n"),
            "s.yaml: closed_loop.dispersions.torque_scal: unknown key 'torque_scal' (did you mean 'torque_scale'?)");
}

// ---- finite but unusable values name their key ----

TEST(ScenarioParser, FiniteButUnusableValuesNameTheirKey) {
  EXPECT_EQ(error_of(kSG + "spacecraft: {mass: 1e-300}\n"), "s.yaml: spacecraft.mass: must be between 1e-6 and 1e9 kg");
  EXPECT_EQ(error_of("start: {position: [1, 2, 3], attitude_euler_deg: [1e308, 0, 0]}\ngoal: {position: [0, 0, 0]}\n"),
            "s.yaml: start.attitude_euler_deg[0]: must be within [-360, 360] deg, got 1e+308");
  EXPECT_EQ(error_of(kSG + "planner: {grid: {position_m: 4.9e-324}}\n"),
            "s.yaml: planner.grid.position_m: must be >= 1e-6 m");
  EXPECT_EQ(error_of(kSG + "planner: {grid: {attitude_rad: 1e-310}}\n"),
            "s.yaml: planner.grid.attitude_rad: must be >= 1e-7 deg");
  EXPECT_EQ(error_of("start: {position: [1, 2, 3], angular_velocity_deg_s: [1e300, 0, 0]}\ngoal: {position: [0, 0, 0]}\n"),
            "s.yaml: start.angular_velocity_deg_s: is faster than 10 rad/s");
  EXPECT_EQ(error_of(kSG + "spacecraft: {inertia: [[1e300, 1e-300, 0], [1e-300, 1e-300, 0], [0, 0, 1e300]]}\n").rfind(
                "s.yaml: spacecraft.inertia: ", 0),
            0u);
  EXPECT_EQ(error_of("start: {position: [1e9, 0, 0]}\ngoal: {position: [0, 0, 0]}\n"),
            "s.yaml: start.position: is farther than 1e8 m from the target");
}

TEST(ScenarioParser, MultiDocumentFileIsAnError) {
  EXPECT_EQ(error_of(kSG + "---\n" + kSG),
            "s.yaml: (top level): the file holds more than one YAML document (separated by '---'); a scenario is exactly one");
  // yaml-cpp 0.7 reports endless empty documents for a stray ',' (LoadAll never returns): the
  // reader stops counting and reports the file as more than one document (found by the fuzzer).
  EXPECT_EQ(error_of(",0]\n"), "s.yaml: (top level): the file holds more than one YAML document "
                                "(separated by '---'); a scenario is exactly one");
  // One document with an explicit start marker is fine.
  EXPECT_EQ(error_of("---\n" + kSG), "(no error)");
}

TEST(ScenarioParser, EditDistanceAndSuggestion) {
  EXPECT_EQ(io::edit_distance("postion", "position"), 1u);
  EXPECT_EQ(io::edit_distance("", "abc"), 3u);
  EXPECT_EQ(io::edit_distance("kitten", "sitting"), 3u);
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

// ---- writers ----

struct Traj {
  std::vector<double> times_s;
  std::vector<sc::State> states;
  std::vector<sc::Control> controls;
};

TEST(Output, CsvHeaderRowsAndRoundTripDigits) {
  Traj t;
  sc::State x = sc::State::Zero();
  x[0] = 0.1 + 0.2;  // not representable in short decimal
  x[6] = 1.0;
  t.times_s = {0.0, 2.0};
  t.states = {x, x};
  sc::Control u;
  u << 1, -1, 0.5, 0.055, 0, -0.055;
  t.controls = {u};
  std::ostringstream os;
  io::write_trajectory_csv(os, t);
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

TEST(Output, JsonSummaryIsValidUtf8WithDynamicsAndEveryField) {
  io::PlanSummary s;
  s.name = std::string("bad \xff\xfe name \x1b[31m q\"uote");
  s.scenario_file = "s\xc3(.yaml";
  s.dynamics.model = sc::DynamicsChoice::Model::Hcw;
  s.dynamics.mean_motion_radps = 0.00113;
  s.cost = std::nan("");
  const std::string text = io::json_text(io::summary_json(s));
  // Parses back (strictly: nlohmann rejects invalid UTF-8), with the replacement character.
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["name"].get<std::string>(), "bad \xEF\xBF\xBD\xEF\xBF\xBD name \x1b[31m q\"uote");
  EXPECT_EQ(j["dynamics"]["model"], "hcw");
  EXPECT_DOUBLE_EQ(j["dynamics"]["mean_motion_rad_s"].get<double>(), 0.00113);
  EXPECT_TRUE(j["cost"].is_null()) << "NaN is written as null";
  for (const char* k : {"scenario", "name", "status", "solved", "objective", "dynamics", "cost", "path_length_m",
                        "duration_s", "delta_v_mps", "final_error", "waypoints", "iterations", "nodes",
                        "planning_time_s", "seed"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"position_m", "velocity_mps", "attitude_deg", "angular_velocity_deg_s"})
    EXPECT_TRUE(j["final_error"].contains(k)) << k;
  EXPECT_NE(text.find("\\u001b"), std::string::npos) << "control characters escaped in JSON";
}

TEST(Output, SceneCarriesTheLibrarysEulerAnglesEvenAtGimbalLock) {
  // The plot draws these angles; they come from the one conversion, correct at pitch = 90 deg.
  const io::LoadedScenario s = parse(kSG);
  Traj t;
  sc::State x = sc::State::Zero();
  x.segment<4>(sc::kQuat) = sc::quat_from_euler_zyx_rad(30.0 * kPi / 180, 0.5 * kPi, 0.0);
  t.states = {x};
  const io::Json j = io::scene_json(s.problem, t, {});
  ASSERT_EQ(j["euler_zyx_deg"].size(), 1u);
  EXPECT_NEAR(j["euler_zyx_deg"][0][0].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(j["euler_zyx_deg"][0][1].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(j["euler_zyx_deg"][0][2].get<double>(), 0.0, 1e-9);
}

TEST(Text, TerminalSafeEscapesControlsAndBadBytes) {
  EXPECT_EQ(io::terminal_safe("plain name-1.yaml"), "plain name-1.yaml");
  EXPECT_EQ(io::terminal_safe("a\x1b]0;pwned\x07z"), "a\\x1B]0;pwned\\x07z");
  EXPECT_EQ(io::terminal_safe("x\ry\n"), "x\\x0Dy\\x0A");
  EXPECT_EQ(io::terminal_safe("\xc2\x9b" "31m"), "\\u009B31m") << "C1 CSI";
  EXPECT_EQ(io::terminal_safe("\xff"), "\\xFF");
  EXPECT_EQ(io::terminal_safe("caf\xc3\xa9 \xe2\x9c\x93"), "caf\xc3\xa9 \xe2\x9c\x93") << "printable UTF-8 kept";
  EXPECT_EQ(io::terminal_safe("back\\slash"), "back\\\\slash");
  EXPECT_EQ(io::valid_utf8("ok\xc3"), "ok\xEF\xBF\xBD");
}

}  // namespace

// ---- a long obstacle list is read in chunks (issue 18: memory), with the same result ----

namespace {

//! A scenario above detail::obstacles::kStreamFromBytes: block and flow items, comments, blank
//! lines, every obstacle kind but meshes.
std::string long_scenario(int n, const std::string& radius_of_item_7777 = "0.5") {
  std::ostringstream os;
  os << "name: long\nstart:\n  position: [-20, 10, 5]\ngoal:\n  position: [0, 0, 0]\nobstacles:\n";
  for (int i = 0; i < n; ++i) {
    const int z = 1000 + i;
    switch (i % 4) {
      case 0:
        os << "  - sphere: {center: [" << i % 50 << ", 1, " << z << "], radius: "
           << (i == 7776 ? radius_of_item_7777 : "0.5") << "}   # item " << i << "\n";
        break;
      case 1:
        os << "  - box:\n      center: [" << i % 50 << ", 2, " << z << "]\n      size: [1, 2, 3]\n"
           << "      attitude_euler_deg: [10, 0, 0]\n";
        break;
      case 2: os << "  # a comment\n  - cylinder: {center: [" << i % 50 << ", 3, " << z << "], radius: 0.3, length: 2}\n"; break;
      default: os << "  - sphere:\n      center: [" << i % 50 << ", 4, " << z << "]\n      radius: 0.25\n\n"; break;
    }
  }
  os << "planner:\n  max_iterations: 1000\n";
  return os.str();
}

std::string dump(const io::LoadedScenario& s) {
  std::ostringstream os;
  os.precision(17);
  for (const sc::Obstacle& ob : s.problem.obstacles) {
    os << ob.kind_name() << ' ';
    std::visit(
        [&](const auto& sh) {
          using T = std::decay_t<decltype(sh)>;
          if constexpr (std::is_same_v<T, sc::obstacles::Sphere>) os << sh.center_m.transpose() << ' ' << sh.radius_m;
          if constexpr (std::is_same_v<T, sc::obstacles::Box>)
            os << sh.center_m.transpose() << ' ' << sh.size_m.transpose() << ' ' << sh.attitude.transpose();
          if constexpr (std::is_same_v<T, sc::obstacles::Cylinder>)
            os << sh.center_m.transpose() << ' ' << sh.radius_m << ' ' << sh.length_m;
        },
        ob.shape);
    os << '\n';
  }
  os << s.problem.planner.max_iterations << '\n';
  return os.str();
}

std::string parsed(const std::string& text, bool stream) {
  io::ReadOptions o;
  o.stream_obstacles = stream;
  try {
    return dump(io::parse_scenario(text, "long.yaml", ".", o));
  } catch (const ScenarioError& e) {
    return std::string("error: ") + e.what();
  }
}

}  // namespace

TEST(ScenarioParser, LongObstacleListReadInChunksGivesTheSameProblem) {
  const std::string text = long_scenario(16000);
  ASSERT_GT(text.size(), io::detail::obstacles::kStreamFromBytes);
  const io::detail::obstacles::Slices s = io::detail::obstacles::slice(text);
  ASSERT_TRUE(s.found) << "the list is not sliced: the test would compare the tree with itself";
  EXPECT_EQ(s.item_starts.size(), 16000u);
  const std::string chunked = parsed(text, true);
  EXPECT_EQ(chunked.rfind("sphere ", 0), 0u) << chunked.substr(0, 200);
  EXPECT_EQ(chunked, parsed(text, false));
}

TEST(ScenarioParser, LongObstacleListErrorsNameTheSameItem) {
  const std::string text = long_scenario(16000, "-2");
  const std::string chunked = parsed(text, true);
  EXPECT_EQ(chunked, "error: long.yaml: obstacles[7776].sphere.radius: must be positive, got -2");
  EXPECT_EQ(chunked, parsed(text, false));
  // An alias to an anchor in another chunk: the chunks do not load alone, the whole tree does.
  std::string aliased = long_scenario(16000);
  aliased.replace(aliased.find("radius: 0.5}"), 12, "radius: &r 0.5}");
  const std::size_t last = aliased.rfind("radius: 0.25\n");
  aliased.replace(last, 13, "radius: *r\n");
  EXPECT_EQ(parsed(aliased, true), parsed(aliased, false));
  EXPECT_EQ(parsed(aliased, true).find("error"), std::string::npos) << parsed(aliased, true).substr(0, 200);
}

TEST(ScenarioParser, DeepNestingIsNamedNotABadFile) {
  const std::string text = "start: " + std::string(3000, '[') + std::string(3000, ']') + "\n";
  try {
    (void)io::parse_scenario(text, "deep.yaml", ".");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("nesting deeper than"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("bad file"), std::string::npos) << e.what();
  }
}
