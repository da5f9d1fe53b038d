// ApproachConstraints (approach_constraints.hpp) on hand-made states and edges: each rule on its
// limit (the exact margin is 0), just inside (accepted) and just outside (rejected), with the
// planner's extra margins set to 0 so that the limits are the definitions'. Then the contact
// rule of ObstacleField and the HCW passive-safety decision against dense sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/constraints.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"

namespace {

using namespace fixtures;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The example: port 2 m along -y, axis -y (V-bar), keep-out sphere of 20 m at the origin.
sc::ApproachRules rules() {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 30.0};
  a.closing_speed = {true, 0.01, 0.03};
  a.keep_out = {true, Vector3d::Zero(), 20.0};
  a.plume = {true, 20.0, 30.0 * kDeg};
  a.passive_safety = {true, 1800.0};
  return a;
}

sc::ApproachCheckOptions exact() {
  sc::ApproachCheckOptions o;
  o.cone_margin_rad = 0.0;
  o.speed_margin_mps = 0.0;
  o.distance_margin_m = 0.0;
  o.plume_margin_rad = 0.0;
  return o;
}

sc::ApproachConstraints checker(const sc::ApproachRules& a = rules(), double n = 0.0) {
  return sc::ApproachConstraints(a, sc::SpacecraftParams{}, n, exact());
}

// A point at range rho from the port, at angle `deg` from the axis (turned toward +x).
Vector3d at_angle(double rho, double deg) {
  return Vector3d(0.0, -2.0, 0.0) + rho * Vector3d(std::sin(deg * kDeg), -std::cos(deg * kDeg), 0.0);
}

TEST(ApproachCone, OnInsideOutside) {
  const auto c = checker();
  EXPECT_NEAR(c.cone_margin_rad(at_angle(10.0, 10.0)), 0.0, 1e-12);
  EXPECT_TRUE(c.state_valid(make_state(at_angle(10.0, 9.99))));
  EXPECT_EQ(c.first_violation(make_state(at_angle(10.0, 10.01))), sc::ApproachRule::Cone);
  EXPECT_TRUE(c.in_corridor(at_angle(29.999, 9.99)));
  EXPECT_FALSE(c.in_corridor(at_angle(30.001, 9.99)));
  // Beyond range_m the cone does not apply (but the keep-out sphere does: 40 m is outside it).
  EXPECT_TRUE(c.state_valid(make_state(at_angle(40.0, 60.0))));
  // An edge whose ends are in the corridor but whose middle bulges out of the cone.
  const sc::State a = make_state(at_angle(15.0, 9.0), Vector3d(0.05, 0.0, 0.0));
  const sc::State b = make_state(at_angle(15.0, 9.0), Vector3d(-0.05, 0.0, 0.0));
  EXPECT_TRUE(c.state_valid(a));
  EXPECT_TRUE(c.state_valid(b));
  EXPECT_FALSE(c.edge_valid(a, b, 40.0)) << "the midpoint is 0.5 m beyond the 9 deg point";
  EXPECT_TRUE(c.edge_valid(a, a, 1.0));
}

// The tightened rules' lead-in (approach.hpp, tightened): the angle rule reaches (1 + f) range_m,
// the corridor (what exempts from the keep-out and passive-safety rules) still ends at range_m,
// so a path the tightened rules accept keeps the real rule, f range_m away from its ball.
TEST(ApproachCone, TightenedLeadIn) {
  sc::ApproachRules a = rules();
  a.keep_out.enabled = false;
  a.passive_safety.enabled = false;
  const sc::ApproachRules t = sc::tightened(a, 0.2);
  EXPECT_EQ(t.cone.range_m, 30.0);
  EXPECT_NEAR(t.cone.lead_in_m, 6.0, 1e-12);
  EXPECT_NEAR(t.cone.rule_range_m(), 36.0, 1e-12);
  const sc::ApproachConstraints real = checker(a), tight = checker(t);
  // 33 m out at 20 deg: outside the real rule's ball, inside the lead-in.
  EXPECT_TRUE(real.state_valid(make_state(at_angle(33.0, 20.0))));
  EXPECT_EQ(tight.first_violation(make_state(at_angle(33.0, 20.0))), sc::ApproachRule::Cone);
  EXPECT_TRUE(tight.state_valid(make_state(at_angle(37.0, 20.0))));
  // On the axis in the lead-in: allowed, and not in the corridor.
  EXPECT_TRUE(tight.state_valid(make_state(at_angle(33.0, 0.0))));
  EXPECT_FALSE(tight.in_corridor(at_angle(33.0, 0.0)));
  EXPECT_TRUE(tight.in_corridor(at_angle(29.0, 0.0)));
  EXPECT_LT(tight.cone_margin_rad(at_angle(33.0, 20.0)), 0.0);
  EXPECT_EQ(real.cone_margin_rad(at_angle(33.0, 20.0)), std::numeric_limits<double>::infinity());
  // An edge across the lead-in off the axis is refused; the same edge is fine under the real rules.
  const sc::State from = make_state(at_angle(33.0, 25.0)), to = make_state(at_angle(33.0, 35.0));
  EXPECT_TRUE(real.edge_valid(from, to, 100.0));
  EXPECT_FALSE(tight.edge_valid(from, to, 100.0));
  sc::ApproachRules bad = a;
  bad.cone.lead_in_m = -1.0;
  EXPECT_STREQ(bad.validate(), "cone.lead_in_m");
}

TEST(ApproachClosingSpeed, OnInsideOutsideAndFloor) {
  const auto c = checker();
  const Vector3d r = at_angle(10.0, 0.0);       // limit max(0.03, 0.1) = 0.1 m/s
  const Vector3d toward(0.0, 1.0, 0.0);         // toward the port
  EXPECT_NEAR(c.closing_speed_margin_mps(r, 0.1 * toward), 0.0, 1e-15);
  EXPECT_TRUE(c.state_valid(make_state(r, 0.0999 * toward)));
  EXPECT_EQ(c.first_violation(make_state(r, 0.1001 * toward)), sc::ApproachRule::ClosingSpeed);
  const Vector3d r2 = at_angle(2.0, 0.0);       // the floor: 0.03 m/s
  EXPECT_NEAR(c.closing_speed_margin_mps(r2, 0.03 * toward), 0.0, 1e-15);
  EXPECT_TRUE(c.state_valid(make_state(r2, 0.0299 * toward)));
  EXPECT_FALSE(c.state_valid(make_state(r2, 0.0301 * toward)));
  EXPECT_TRUE(c.state_valid(make_state(r2, -5.0 * toward))) << "moving away is never limited";
  // An edge that speeds up between two slow ends: v = 0 at both ends, 2 m in 10 s (peak 0.3 m/s).
  const sc::State a = make_state(at_angle(12.0, 0.0));
  const sc::State b = make_state(at_angle(10.0, 0.0));
  EXPECT_FALSE(c.edge_valid(a, b, 10.0));
  EXPECT_TRUE(c.edge_valid(a, b, 100.0)) << "peak 0.03 m/s";
}

TEST(ApproachKeepOut, OnInsideOutsideAndCorridorExemption) {
  auto a = rules();
  a.passive_safety.enabled = false;
  a.cone.range_m = 10.0;  // so that the sphere's surface is beyond the cone's range
  a.closing_speed.enabled = false;  // the 1 m/s edges below
  const auto c = checker(a);
  const Vector3d d = Vector3d(1.0, 1.0, 0.0).normalized();
  EXPECT_NEAR(c.keep_out_margin_m(20.0 * d), 0.0, 1e-12);
  EXPECT_TRUE(c.state_valid(make_state(20.01 * d)));
  EXPECT_EQ(c.first_violation(make_state(19.99 * d)), sc::ApproachRule::KeepOut);
  EXPECT_TRUE(c.state_valid(make_state(at_angle(5.0, 0.0)))) << "inside the corridor, 7 m from the centre";
  // A straight edge through the sphere between two valid ends.
  const sc::State e0 = make_state(Vector3d(-30.0, 5.0, 0.0), Vector3d(1.0, 0.0, 0.0));
  const sc::State e1 = make_state(Vector3d(30.0, 5.0, 0.0), Vector3d(1.0, 0.0, 0.0));
  EXPECT_FALSE(c.edge_valid(e0, e1, 60.0));
  const sc::State f0 = make_state(Vector3d(-30.0, 20.01, 0.0), Vector3d(1.0, 0.0, 0.0));
  const sc::State f1 = make_state(Vector3d(30.0, 20.01, 0.0), Vector3d(1.0, 0.0, 0.0));
  EXPECT_TRUE(c.edge_valid(f0, f1, 60.0)) << "tangent 1 cm outside";
}

TEST(ApproachPlume, OnInsideOutside) {
  auto a = rules();
  a.cone.enabled = false;  // the plume alone (the chaser below is off the axis)
  a.keep_out.enabled = false;
  a.passive_safety.enabled = false;
  a.closing_speed.enabled = false;
  const auto c = checker(a);
  const Vector3d r = at_angle(10.0, 0.0);  // the direction to the port is +y
  const auto turned = [&](double deg) { return make_state(r, Vector3d::Zero(), about(Vector3d::UnitZ(), deg)); };
  sc::Control u = sc::Control::Zero();
  // u_y > 0 exhausts along -y: 180 deg from +y, fine; u_y < 0 exhausts straight at the port.
  u[1] = 0.5;
  EXPECT_TRUE(c.edge_valid(turned(0.0), u, turned(0.0), 1.0));
  u[1] = -0.5;
  EXPECT_FALSE(c.edge_valid(turned(0.0), u, turned(0.0), 1.0));
  EXPECT_TRUE(c.edge_valid(turned(0.0), turned(0.0), 1.0)) << "no control known: no plume rule";
  // u_x < 0 exhausts along +R e_x = (cos t, sin t, 0): 90 - t deg from +y; limit at t = 60.
  u = sc::Control::Zero();
  u[0] = -0.5;
  EXPECT_NEAR(c.plume_margin_rad(r, wxyz(about(Vector3d::UnitZ(), 60.0)), u.segment<3>(0)), 0.0, 1e-12);
  EXPECT_TRUE(c.edge_valid(turned(59.9), u, turned(59.9), 1.0));
  EXPECT_FALSE(c.edge_valid(turned(60.1), u, turned(60.1), 1.0));
  // Out of the plume range, anything goes; a thruster below the firing threshold never counts.
  const sc::State far = make_state(at_angle(20.5, 0.0));
  u = sc::Control::Zero();
  u[1] = -0.5;
  EXPECT_TRUE(c.edge_valid(far, u, far, 1.0));
  u[1] = -1e-12;
  EXPECT_TRUE(c.edge_valid(turned(0.0), u, turned(0.0), 1.0));
}

TEST(ApproachPassiveSafety, FreeSpaceLineOnInsideOutside) {
  const auto c = checker();
  const Vector3d v(0.0, -0.1, 0.0);
  // Closest point (x, 0, 0) at t = 500 s, within the horizon.
  EXPECT_NEAR(c.passive_safety_margin_m(Vector3d(20.0, 50.0, 0.0), v), 0.0, 1e-12);
  EXPECT_TRUE(c.passively_safe(Vector3d(20.01, 50.0, 0.0), v));
  EXPECT_FALSE(c.passively_safe(Vector3d(19.99, 50.0, 0.0), v));
  EXPECT_EQ(c.first_violation(make_state(Vector3d(19.99, 50.0, 0.0), v)), sc::ApproachRule::PassiveSafety);
  // The horizon: from y = 200 at 0.1 m/s the sphere (y = 20) is reached at exactly 1800 s.
  EXPECT_NEAR(c.passive_safety_margin_m(Vector3d(0.0, 200.0, 0.0), v), 0.0, 1e-9);
  EXPECT_TRUE(c.passively_safe(Vector3d(0.0, 200.01, 0.0), v));
  EXPECT_FALSE(c.passively_safe(Vector3d(0.0, 199.99, 0.0), v));
  // Inside the corridor there is no passive-safety rule.
  EXPECT_TRUE(c.state_valid(make_state(at_angle(25.0, 0.0), Vector3d(0.0, 0.2, 0.0))));
}

TEST(ApproachPassiveSafety, HcwDecisionAgreesWithDenseSampling) {
  const double n = 0.00113;  // 400 km
  const auto c = checker(rules(), n);
  // A V-bar point at rest does not move under CW; an R-bar point at rest drifts away.
  EXPECT_TRUE(c.passively_safe(Vector3d(0.0, 40.0, 0.0), Vector3d::Zero()));
  EXPECT_NEAR(c.passive_safety_margin_m(Vector3d(0.0, 40.0, 0.0), Vector3d::Zero()), 20.0, 1e-9);
  // An H-bar point at rest falls through the target within half an orbit (cos(n t) < 0).
  EXPECT_FALSE(c.passively_safe(Vector3d(0.0, 0.0, 40.0), Vector3d::Zero()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int safe = 0, unsafe = 0;
  for (int k = 0; k < 1500; ++k) {
    const Vector3d r = 50.0 * Vector3d(u(rng), u(rng), u(rng));
    const Vector3d v = 0.1 * Vector3d(u(rng), u(rng), u(rng));
    if (c.in_corridor(r) || r.norm() < 21.0) continue;
    const double m = c.passive_safety_margin_m(r, v);
    if (m > 0.01) {
      EXPECT_TRUE(c.passively_safe(r, v)) << "margin " << m;
      ++safe;
    } else if (m < -0.01) {
      EXPECT_FALSE(c.passively_safe(r, v)) << "margin " << m;
      ++unsafe;
    }
  }
  EXPECT_GT(safe, 20);
  EXPECT_GT(unsafe, 20);
}

TEST(ApproachMarginsAlong, ReportsEachRulesWorstValue) {
  const auto c = checker();
  // Two waypoints on the axis closing at 0.05 m/s from 25 m to 24 m: every rule applies.
  const Vector3d toward(0.0, 1.0, 0.0);
  std::vector<sc::State> xs = {make_state(at_angle(25.0, 0.0), 0.05 * toward),
                               make_state(at_angle(24.0, 0.0), 0.05 * toward)};
  sc::Control u = sc::Control::Zero();
  u[0] = 0.3;  // lateral: exhaust along -x, 90 deg from the line to the port
  const std::vector<sc::Control> us = {u};
  const std::vector<double> ts = {0.0, 20.0};
  const sc::ApproachMargins m = c.margins_along(xs, us, ts);
  EXPECT_NEAR(m.cone_deg, 10.0, 1e-9);
  EXPECT_NEAR(m.closing_speed_mps, 0.24 - 0.05, 1e-9);
  EXPECT_TRUE(std::isnan(m.keep_out_m)) << "inside the corridor throughout";
  EXPECT_TRUE(std::isnan(m.plume_deg)) << "beyond the 20 m plume range";
  EXPECT_TRUE(std::isnan(m.passive_safety_m));
}

TEST(ContactRule, TargetBodyWithoutMarginInsideTheCorridorOnly) {
  // The target: a 2 m cube at the origin, its -y face at y = -1; the port at (0, -1, 0), axis -y.
  sc::Problem p;
  sc::Obstacle body = box(Vector3d::Zero(), Vector3d(2.0, 2.0, 2.0), Quaterniond::Identity());
  body.target_body = true;
  p.obstacles = {body};
  p.planner.clearance_m = 0.5;
  p.approach = rules();
  p.approach.port_position_m = Vector3d(0.0, -1.0, 0.0);
  sc::ObstacleField f;
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  // The chaser (1 m cube) 0.1 m from the face, centred on the axis: in the corridor.
  const sc::State docked = make_state(Vector3d(0.0, -1.6, 0.0));
  EXPECT_TRUE(f.state_valid(docked));
  EXPECT_FALSE(f.state_valid(make_state(Vector3d(0.0, -1.51, 0.0)))) << "1 cm from the face";
  // The same 0.1 m gap beside the body, outside the corridor: the 0.5 m margin holds.
  EXPECT_FALSE(f.state_valid(make_state(Vector3d(1.6, 0.0, 0.0))));
  EXPECT_TRUE(f.state_valid(make_state(Vector3d(2.01, 0.0, 0.0))));
  // The final approach along the axis, both ends in the corridor.
  const sc::Control coast = sc::Control::Zero();
  EXPECT_TRUE(f.edge_valid(make_state(Vector3d(0.0, -3.6, 0.0), Vector3d(0.0, 0.02, 0.0)), coast,
                           make_state(Vector3d(0.0, -1.6, 0.0), Vector3d(0.0, 0.02, 0.0)), 100.0));
  EXPECT_FALSE(f.edge_valid(make_state(Vector3d(0.0, -3.6, 0.0), Vector3d(0.0, 0.0212, 0.0)), coast,
                            make_state(Vector3d(0.0, -1.48, 0.0), Vector3d(0.0, 0.0212, 0.0)), 100.0))
      << "ends 2 cm from the face: inside the contact margin";
  // An obstacle not flagged as the target's body keeps its margin inside the corridor.
  p.obstacles[0].target_body = false;
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  EXPECT_FALSE(f.state_valid(docked));
  // Without approach rules nothing changes.
  p.obstacles[0].target_body = true;
  p.approach = sc::ApproachRules{};
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  EXPECT_FALSE(f.state_valid(docked));
}

TEST(ApproachComposite, AllOfAsksBoth) {
  sc::Problem p;
  p.obstacles = {sphere(Vector3d(60.0, 0.0, 0.0), 5.0)};
  p.approach = rules();
  sc::ObstacleField f;
  ASSERT_FALSE(sc::make_obstacle_field(p, f));
  const sbmpo::AllOf<sc::ObstacleField, sc::ApproachConstraints> env(f, sc::make_approach_constraints(p));
  EXPECT_TRUE(env.state_valid(make_state(Vector3d(0.0, 60.0, 0.0))));
  EXPECT_FALSE(env.state_valid(make_state(Vector3d(60.0, 0.0, 0.0)))) << "in the sphere obstacle";
  EXPECT_FALSE(env.state_valid(make_state(Vector3d(0.0, 10.0, 0.0)))) << "in the keep-out sphere";
}

}  // namespace
