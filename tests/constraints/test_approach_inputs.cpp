// check_approach_inputs (approach_inputs.hpp): the approach inputs that cannot work are refused
// with the key to fix, each on its limit, just inside and just outside; the shipped V-bar layout
// passes.
#include <gtest/gtest.h>

#include <string>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/approach_inputs.hpp"

namespace {

using namespace fixtures;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The shipped V-bar layout (examples/scenarios/approach/vbar-hcw-200m.yaml): a 3 x 2.8 x 3 m
// target box at the origin, the port 2 m along -y (0.6 m off the -y face), axis -y.
sc::Problem vbar(bool flagged = true) {
  sc::Problem p;
  p.start.segment<3>(sc::kPos) = Vector3d(0.0, -200.0, 0.0);
  p.goal.position_m = Vector3d(0.0, -2.0, 0.0);
  p.goal.velocity_mps = Vector3d(0.0, 0.02, 0.0);
  ob::Box b;
  b.size_m = Vector3d(3.0, 2.8, 3.0);
  p.obstacles.push_back(sc::Obstacle{b, flagged});
  sc::ApproachRules& a = p.approach;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 30.0};
  a.closing_speed = {true, 0.01, 0.03};
  return p;
}

TEST(ApproachInputs, ShippedLayoutPasses) {
  const sc::ProblemError e = sc::check_approach_inputs(vbar());
  EXPECT_FALSE(e) << e.field << ": " << e.message;
  sc::Problem off = vbar();
  off.approach.enabled = false;  // no approach: nothing to check
  off.goal.position_m = Vector3d(0.0, -50.0, 0.0);
  EXPECT_FALSE(sc::check_approach_inputs(off));
}

TEST(ApproachInputs, ContactSpeedAboveTheFloor) {
  sc::Problem p = vbar();
  p.goal.velocity_mps = Vector3d(0.0, 0.0299, 0.0);  // just below the 0.03 m/s floor
  EXPECT_FALSE(sc::check_approach_inputs(p));
  p.goal.velocity_mps = Vector3d(0.0, 0.0301, 0.0);
  const sc::ProblemError e = sc::check_approach_inputs(p);
  EXPECT_EQ(e.field, "goal.velocity");
  EXPECT_NE(e.message.find("floor_mps"), std::string::npos) << e.message;
  // Moving away from the port along the axis (negative closing speed) is no contact problem here.
  p.goal.velocity_mps = Vector3d(0.0, -0.05, 0.0);
  EXPECT_FALSE(sc::check_approach_inputs(p));
}

TEST(ApproachInputs, AxisIntoTheBody) {
  sc::Problem p = vbar();
  p.approach.port_axis = Vector3d(0.0, 1.0, 0.0);  // toward the box, 0.6 m away
  const sc::ProblemError e = sc::check_approach_inputs(p);
  EXPECT_EQ(e.field, "approach.port.axis");
  // Sideways along the face (x): the ray never enters the box.
  p.approach.port_axis = Vector3d(1.0, 0.0, 0.0);
  EXPECT_FALSE(sc::check_approach_inputs(p));
  // Tilted 60 deg toward the body: the 30 m ray meets the face's plane 1.2 m out, at x = 1.04 < 1.5.
  p.approach.port_axis = Vector3d(std::sin(60.0 * kDeg), std::cos(60.0 * kDeg), 0.0);
  EXPECT_EQ(sc::check_approach_inputs(p).field, "approach.port.axis");
}

TEST(ApproachInputs, PortInsideTheBody) {
  sc::Problem p = vbar();
  p.approach.port_position_m = p.goal.position_m = Vector3d(0.0, -1.3, 0.0);  // 0.1 m inside the face
  sc::ProblemError e = sc::check_approach_inputs(p);
  EXPECT_EQ(e.field, "approach.port.position");
  EXPECT_NE(e.message.find("inside the target's body"), std::string::npos) << e.message;
  p.approach.port_position_m = p.goal.position_m = Vector3d(0.0, -1.45, 0.0);  // 5 cm outside
  e = sc::check_approach_inputs(p);
  EXPECT_FALSE(e) << e.field << ": " << e.message;
}

TEST(ApproachInputs, UnflaggedBodyAtThePortHintsAtTheFlag) {
  sc::Problem p = vbar(false);
  p.approach.port_position_m = p.goal.position_m = Vector3d(0.0, -1.3, 0.0);
  const sc::ProblemError e = sc::check_approach_inputs(p);
  EXPECT_EQ(e.field, "approach.port.position");
  EXPECT_NE(e.message.find("target: true"), std::string::npos) << e.message;
}

TEST(ApproachInputs, GoalAwayFromThePort) {
  sc::Problem p = vbar();
  p.goal.position_m = Vector3d(0.0, -2.099, 0.0);  // within the 0.1 m position tolerance
  EXPECT_FALSE(sc::check_approach_inputs(p));
  p.goal.position_m = Vector3d(0.0, -2.101, 0.0);
  EXPECT_EQ(sc::check_approach_inputs(p).field, "goal.position");
}

}  // namespace
