// Every error class of issue 4, through the real binary: the exact one-line message on stderr,
// exit code 2, nothing on stdout, and no output file left behind -- neither a stale one from an
// earlier run (each case starts with stale out.csv and summary.json in place) nor a temporary.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cli_test_util.hpp"

namespace {

using clitest::exists;
using clitest::list_dir;
using clitest::run_plan_exe;
using clitest::ScratchDir;
using clitest::spit;

const char* const kStartGoal =
    "start:\n  position: [-20, 10, 5]\ngoal:\n  position: [0, 0, 0]\n";

struct Case {
  const char* name;
  std::string yaml;      // written to scenario.yaml
  std::string expected;  // the whole of stderr, without the trailing newline
};

std::vector<Case> cases() {
  const std::string sg = kStartGoal;
  return {
      {"syntax_error", "start:\n  position: [1, 2\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml:3:5: YAML syntax error: end of sequence flow not found"},
      {"syntax_error_bad_indent", "start:\n  position: [0, 0, 0]\n bad: 1\n",
       "scenario.yaml:3:2: YAML syntax error: end of map not found"},
      {"empty_file", "", "scenario.yaml: (top level): expected a mapping with at least start and goal, got null"},
      {"top_level_list", "- 1\n- 2\n",
       "scenario.yaml: (top level): expected a mapping with at least start and goal, got a list"},
      {"missing_start", "goal:\n  position: [0, 0, 0]\n", "scenario.yaml: start: required key is missing"},
      {"missing_goal_position", "start:\n  position: [1, 2, 3]\ngoal:\n  velocity: [0, 0, 0]\n",
       "scenario.yaml: goal.position: required key is missing"},
      {"missing_sphere_radius", sg + "obstacles:\n  - sphere: {center: [50, 0, 0]}\n",
       "scenario.yaml: obstacles[0].sphere.radius: required key is missing"},
      {"unknown_key_typo", "start:\n  postion: [1, 2, 3]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.postion: unknown key 'postion' (did you mean 'position'?)"},
      {"unknown_key_typo_planner", sg + "planner:\n  setp_s: 1.0\n",
       "scenario.yaml: planner.setp_s: unknown key 'setp_s' (did you mean 'step_s'?)"},
      {"unknown_key_no_suggestion", sg + "weather: sunny\n",
       "scenario.yaml: weather: unknown key 'weather' (expected one of: name spacecraft start goal "
       "dynamics obstacles approach planner closed_loop)"},
      {"unknown_obstacle_kind", sg + "obstacles:\n  - sphre: {center: [50, 0, 0], radius: 1}\n",
       "scenario.yaml: obstacles[0].sphre: unknown key 'sphre' (did you mean 'sphere'?)"},
      {"duplicate_key", "start:\n  position: [1, 2, 3]\n  position: [1, 2, 3]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.position: key 'position' is given more than once"},
      {"unknown_enum_value", sg + "planner:\n  objective: min_tme\n",
       "scenario.yaml: planner.objective: unknown value 'min_tme' (did you mean 'min_time'?); "
       "expected one of: min_time min_distance min_fuel min_propellant"},
      {"wrong_type_list_for_number", sg + "spacecraft:\n  mass: [100]\n",
       "scenario.yaml: spacecraft.mass: expected a number, got a list"},
      {"wrong_type_word_for_number", sg + "spacecraft:\n  mass: heavy\n",
       "scenario.yaml: spacecraft.mass: expected a number, got 'heavy'"},
      {"wrong_type_quoted_number", sg + "spacecraft:\n  mass: \"100\"\n",
       "scenario.yaml: spacecraft.mass: expected a number, got the quoted string \"100\""},
      {"wrong_type_map_for_vector", "start:\n  position: {x: 1}\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.position: expected a list of 3 numbers, got a mapping"},
      {"wrong_type_integer", sg + "planner:\n  max_iterations: 10.5\n",
       "scenario.yaml: planner.max_iterations: expected an integer, got '10.5'"},
      {"wrong_type_bool", sg + "planner:\n  imminent_collision: maybe\n",
       "scenario.yaml: planner.imminent_collision: expected true or false, got 'maybe'"},
      {"wrong_length", "start:\n  position: [1, 2]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.position: expected a list of 3 numbers, got 2 elements"},
      {"wrong_length_quaternion",
       "start:\n  position: [1, 2, 3]\n  attitude_quaternion: [1, 0, 0]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.attitude_quaternion: expected a list of 4 numbers, got 3 elements"},
      {"wrong_length_inertia", sg + "spacecraft:\n  inertia: [1, 2, 3, 4]\n",
       "scenario.yaml: spacecraft.inertia: expected 3 principal moments or a 3x3 list of lists, got 4 elements"},
      // A start that breaks a docking-approach rule (issue 12): the rule's key and by how much.
      {"approach_start_in_keep_out",
       "start:\n  position: [5, 5, 5]\ngoal:\n  position: [0, -2, 0]\napproach:\n  port: {position: [0, -2, 0], "
       "axis: [0, -1, 0]}\n  keep_out_sphere: {center: [0, 0, 0], radius_m: 20}\n",
       "scenario.yaml: approach.keep_out_sphere: the start is inside the keep-out sphere outside the corridor (by "
       "11.3397 m)"},
      {"approach_start_outside_cone",
       "start:\n  position: [3, -12, 0]\ngoal:\n  position: [0, -2, 0]\napproach:\n  port: {position: [0, -2, 0], "
       "axis: [0, -1, 0]}\n  cone: {half_angle_deg: 10, range_m: 30}\n",
       "scenario.yaml: approach.cone: the start is within cone.range_m of the port but outside the cone (by 6.69924 "
       "deg)"},
      {"approach_start_too_fast",
       "start:\n  position: [0, -12, 0]\n  velocity: [0, 0.5, 0]\ngoal:\n  position: [0, -2, 0]\napproach:\n  port: "
       "{position: [0, -2, 0], axis: [0, -1, 0]}\n  closing_speed: {per_m: 0.01, floor_mps: 0.03}\n",
       "scenario.yaml: approach.closing_speed: the start closes on the port faster than the closing-speed limit (by "
       "0.4 m/s)"},
      {"approach_start_not_passively_safe",
       "start:\n  position: [0, 0, 60]\ngoal:\n  position: [0, -2, 0]\ndynamics: {model: hcw, orbit_altitude_km: "
       "400}\napproach:\n  port: {position: [0, -2, 0], axis: [0, -1, 0]}\n  keep_out_sphere: {center: [0, 0, 0], "
       "radius_m: 20}\n  passive_safety: {horizon_s: 1800}\n",
       "scenario.yaml: approach.passive_safety: free drift from the start enters the keep-out sphere within horizon_s "
       "(by 20 m)"},
      {"nan", "start:\n  position: [1, .nan, 3]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.position[1]: must be a finite number, got .nan"},
      {"inf", "start:\n  position: [1, 2, 3]\n  velocity: [-.inf, 0, 0]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.velocity[0]: must be a finite number, got -.inf"},
      {"overflow_to_inf", sg + "spacecraft:\n  mass: 1e999\n",
       "scenario.yaml: spacecraft.mass: must be a finite number, got 1e999 (out of range)"},
      {"zero_mass", sg + "spacecraft:\n  mass: 0\n", "scenario.yaml: spacecraft.mass: must be positive, got 0"},
      {"negative_inertia", sg + "spacecraft:\n  inertia: [16, -1, 16]\n",
       "scenario.yaml: spacecraft.inertia[1]: must be positive, got -1"},
      {"inertia_not_positive_definite", sg + "spacecraft:\n  inertia: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]\n",
       "scenario.yaml: spacecraft.inertia: inertia matrix is not positive definite (smallest eigenvalue -1)"},
      {"inertia_not_symmetric", sg + "spacecraft:\n  inertia: [[10, 1, 0], [0, 10, 0], [0, 0, 10]]\n",
       "scenario.yaml: spacecraft.inertia: inertia matrix is not symmetric: [0][1] = 1 but [1][0] = 0"},
      {"inertia_not_rigid_body", sg + "spacecraft:\n  inertia: [1, 1, 5]\n",
       "scenario.yaml: spacecraft.inertia: principal moments 1, 1, 5 violate the rigid-body triangle "
       "inequality J1 + J2 >= J3"},
      {"negative_size", sg + "spacecraft:\n  size: [1, 1, -1]\n",
       "scenario.yaml: spacecraft.size[2]: must be positive, got -1"},
      {"zero_thrust_bound", sg + "spacecraft:\n  max_thrust: [0, 1, 1]\n",
       "scenario.yaml: spacecraft.max_thrust[0]: must be positive, got 0"},
      {"negative_torque_bound", sg + "spacecraft:\n  max_torque: [0.05, 0.05, -0.05]\n",
       "scenario.yaml: spacecraft.max_torque[2]: must be positive, got -0.05"},
      {"negative_tolerance",
       "start:\n  position: [1, 2, 3]\ngoal:\n  position: [0, 0, 0]\n  tolerance: {position: -1}\n",
       "scenario.yaml: goal.tolerance.position: must be positive, got -1"},
      {"zero_step", sg + "planner:\n  step_s: 0\n", "scenario.yaml: planner.step_s: must be positive, got 0"},
      {"zero_grid_cell", sg + "planner:\n  grid: {position_m: 0}\n",
       "scenario.yaml: planner.grid.position_m: must be positive, got 0"},
      {"negative_radius", sg + "obstacles:\n  - sphere: {center: [50, 0, 0], radius: 1}\n  - sphere: {center: [60, 0, 0], radius: -3}\n",
       "scenario.yaml: obstacles[1].sphere.radius: must be positive, got -3"},
      {"non_unit_quaternion",
       "start:\n  position: [1, 2, 3]\n  attitude_quaternion: [1, 1, 0, 0]\ngoal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start.attitude_quaternion: quaternion norm is 1.41421; expected a unit "
       "quaternion [w, x, y, z] (norm within 1e-6 of 1)"},
      {"zero_quaternion",
       "start:\n  position: [1, 2, 3]\ngoal:\n  position: [0, 0, 0]\n  attitude_quaternion: [0, 0, 0, 0]\n",
       "scenario.yaml: goal.attitude_quaternion: quaternion is zero; expected a unit quaternion [w, x, y, z]"},
      {"euler_and_quaternion",
       "start:\n  position: [1, 2, 3]\n  attitude_quaternion: [1, 0, 0, 0]\n  attitude_euler_deg: [0, 0, 0]\n"
       "goal:\n  position: [0, 0, 0]\n",
       "scenario.yaml: start: give either attitude_euler_deg or attitude_quaternion, not both"},
      {"start_inside_sphere", sg + "obstacles:\n  - sphere: {center: [-20, 10, 4], radius: 2}\n",
       "scenario.yaml: start.position: the start is inside obstacle obstacles[0].sphere: the chaser's "
       "box at the start attitude is within clearance_m (0.5 m) of it"},
      {"goal_inside_box", sg + "obstacles:\n  - box: {center: [0, 0, 0], size: [4, 4, 4]}\n",
       "scenario.yaml: goal.position: the goal is inside obstacle obstacles[0].box: the chaser's box "
       "at the goal attitude is within clearance_m (0.5 m) of it"},
      {"goal_inside_cylinder",
       sg + "obstacles:\n  - cylinder: {center: [0, 0, 0], radius: 1.5, length: 10, attitude_euler_deg: [0, 90, 0]}\n",
       "scenario.yaml: goal.position: the goal is inside obstacle obstacles[0].cylinder: the chaser's "
       "box at the goal attitude is within clearance_m (0.5 m) of it"},
      {"mesh_missing", sg + "obstacles:\n  - mesh: {file: meshes/nope.obj, position: [30, 0, 0]}\n",
       "scenario.yaml: obstacles[0].mesh.file: cannot read mesh file './meshes/nope.obj': No such "
       "file or directory"},
      {"mesh_not_a_mesh", sg + "obstacles:\n  - mesh: {file: notes.txt}\n",
       "scenario.yaml: obstacles[0].mesh.file: mesh file 'notes.txt' is not a .stl or .obj file"},
      {"mesh_empty", sg + "obstacles:\n  - mesh: {file: empty.obj}\n",
       "scenario.yaml: obstacles[0].mesh.file: cannot read mesh file './empty.obj': it is empty"},
      {"mesh_is_directory", sg + "obstacles:\n  - mesh: {file: dir.stl}\n",
       "scenario.yaml: obstacles[0].mesh.file: cannot read mesh file './dir.stl': it is a directory"},
      {"goal_out_of_reach", sg + "planner:\n  step_s: 1\n  max_iterations: 10\n",
       "scenario.yaml: goal: the goal is out of reach within the planner limits: with at most "
       "0.0173205 m/s^2 it takes at least 50.3019 s, but step_s * min(max_iterations, max_nodes - 1) "
       "allows 10 s"},
      {"start_imminent_collision",
       "start:\n  position: [-20, 0, 0]\n  velocity: [1, 0, 0]\ngoal:\n  position: [20, 20, 0]\n"
       "obstacles:\n  - sphere: {center: [-10, 0, 0], radius: 3}\nplanner: {imminent_collision: true}\n",
       "scenario.yaml: start.velocity: the start moves toward obstacle obstacles[0].sphere faster than "
       "the eq. (10) stopping speed sqrt(2 a d): an imminent collision"},
  };
}

class CliErrors : public ::testing::TestWithParam<Case> {};

TEST_P(CliErrors, OneLineExitTwoNoOutput) {
  const Case& c = GetParam();
  ScratchDir dir;
  spit(dir.file("scenario.yaml"), c.yaml);
  spit(dir.file("notes.txt"), "not a mesh\n");
  spit(dir.file("empty.obj"), "");
  ASSERT_EQ(::mkdir(dir.file("dir.stl").c_str(), 0755), 0);
  spit(dir.file("out.csv"), "stale\n");
  spit(dir.file("summary.json"), "stale\n");
  const auto before = list_dir(dir.path);
  const clitest::RunResult r = run_plan_exe(
      {"scenario.yaml", "--out", "out.csv", "--summary", "summary.json", "--plot", "plot.png", "--quiet"},
      dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, c.expected + "\n");
  EXPECT_EQ(r.out, "");
  // Nothing is deleted or replaced unless a plan finished: the earlier outputs are untouched.
  EXPECT_EQ(clitest::slurp(dir.file("out.csv")), "stale\n") << "earlier trajectory harmed";
  EXPECT_EQ(clitest::slurp(dir.file("summary.json")), "stale\n") << "earlier summary harmed";
  EXPECT_FALSE(exists(dir.file("plot.png")));
  EXPECT_TRUE(clitest::no_temporaries(dir.path));
}

INSTANTIATE_TEST_SUITE_P(AllClasses, CliErrors, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(CliErrorsFile, MissingScenarioFile) {
  ScratchDir dir;
  spit(dir.file("nope.csv"), "stale\n");
  const auto r = run_plan_exe({"nope.yaml", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "nope.yaml: cannot open scenario file: No such file or directory\n");
  EXPECT_EQ(clitest::slurp(dir.file("nope.csv")), "stale\n") << "nothing is removed before a plan";
}

TEST(CliErrorsFile, ScenarioIsADirectory) {
  ScratchDir dir;
  ASSERT_EQ(::mkdir(dir.file("d.yaml").c_str(), 0755), 0);
  const auto r = run_plan_exe({"d.yaml", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "d.yaml: cannot open scenario file: it is a directory\n");
}

TEST(CliUsage, UnknownOptionSuggests) {
  ScratchDir dir;
  spit(dir.file("s.yaml"), kStartGoal);
  const auto r = run_plan_exe({"s.yaml", "--sumary", "x.json"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "sbmpo-plan: unknown option '--sumary' (did you mean '--summary'?)");
  EXPECT_FALSE(exists(dir.file("s.csv")));
}

TEST(CliUsage, NoArguments) {
  ScratchDir dir;
  const auto r = run_plan_exe({}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "sbmpo-plan: no scenario file given");
}

TEST(CliUsage, BadSeedAndShard) {
  ScratchDir dir;
  spit(dir.file("s.yaml"), kStartGoal);
  auto r = run_plan_exe({"s.yaml", "--seed", "-4"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "sbmpo-plan: --seed expects a non-negative integer, got '-4'");
  r = run_plan_exe({"batch", "s.yaml", "--shard", "3/3"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "sbmpo-plan: --shard expects K/N with 0 <= K < N, got '3/3'");
}

TEST(CliUsage, OutputWouldOverwriteScenario) {
  ScratchDir dir;
  spit(dir.file("s.yaml"), kStartGoal);
  const auto r = run_plan_exe({"s.yaml", "--out", "s.yaml"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(clitest::slurp(dir.file("s.yaml")), kStartGoal);
}

TEST(CliUsage, HelpAndVersion) {
  ScratchDir dir;
  auto r = run_plan_exe({"--help"}, dir.path);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: sbmpo-plan"), std::string::npos);
  r = run_plan_exe({"--version"}, dir.path);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("sbmpo-plan ", 0), 0u);
}

TEST(CliOutput, UnwritableOutputIsExitTwoAndLeavesNothing) {
  ScratchDir dir;
  spit(dir.file("s.yaml"), kStartGoal);
  const auto r = run_plan_exe({"s.yaml", "--out", "no/such/dir/out.csv", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot write 'no/such/dir/out.csv'"), std::string::npos) << r.err;
}

TEST(CliBatch, InvalidScenarioGivesRowAndExitTwo) {
  ScratchDir dir;
  spit(dir.file("bad.yaml"), "start:\n  position: [1, 2]\ngoal:\n  position: [0, 0, 0]\n");
  spit(dir.file("res.csv"), "stale\n");
  const auto r = run_plan_exe({"batch", "bad.yaml", "--out", "res.csv", "--quiet"}, dir.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "bad.yaml: start.position: expected a list of 3 numbers, got 2 elements\n");
  const std::string csv = clitest::slurp(dir.file("res.csv"));
  EXPECT_EQ(csv,
            "scenario,name,status,path_length_m,duration_s,delta_v_mps,planning_time_s,iterations,"
            "nodes,error\nbad.yaml,,invalid,,,,,,,\"bad.yaml: start.position: expected a "
            "list of 3 numbers, got 2 elements\"\n");
}

}  // namespace
