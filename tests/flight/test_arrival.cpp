// A docking's end (flight/arrival.hpp) and the final approach's thrust mask (hazards.hpp,
// thrust_mask_of): arrival inside the capture envelope, contact at the port's plane outside it,
// the committed range, and which thrusters may fire near the port.
#include <gtest/gtest.h>

#include <cmath>

#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/flight/arrival.hpp"
#include "sbmpo/spacecraft/flight/hazards.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using Eigen::Vector3d;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// V-bar port at (0, -2, 0), axis -y (out of the port); the chaser comes from -y closing at +y.
sc::ApproachRules vbar() {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 30.0, 0.6};
  a.closing_speed = {true, 0.01, 0.03};
  a.keep_out = {true, Vector3d::Zero(), 20.0};
  a.plume = {true, 20.0, 30.0 * kDeg};
  a.capture.enabled = true;
  a.capture.lateral_m = 0.1;
  a.capture.angle_rad = 5.0 * kDeg;
  a.capture.closing_speed_min_mps = 0.005;
  a.capture.closing_speed_max_mps = 0.04;
  return a;
}

sc::GoalRegion port_goal() {
  sc::GoalRegion g;
  g.position_m = Vector3d(0.0, -2.0, 0.0);
  g.velocity_mps = Vector3d(0.0, 0.02, 0.0);
  g.tolerance.position_m = 0.1;
  g.tolerance.velocity_mps = 0.01;
  return g;
}

// Lateral offset `lat` (x), `ax` metres out of the port, closing at `s` m/s, attitude identity.
sc::State at(double lat, double ax, double s) {
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = Vector3d(lat, -2.0 - ax, 0.0);
  x.segment<3>(sc::kVel) = Vector3d(0.0, s, 0.0);
  x[sc::kQuat] = 1.0;
  return x;
}

sc::ArrivalRegion arrival() {
  const sc::ApproachRules a = vbar();
  return sc::make_arrival_region(true, sc::make_capture_region(a, 0.1, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0)),
                                 port_goal(), 20.0, a.port_axis);
}

TEST(Arrival, CaptureInsideTheEnvelopeContactOutside) {
  const sc::ArrivalRegion r = arrival();
  EXPECT_TRUE(r.contains(at(0.05, 0.05, 0.02)));
  EXPECT_TRUE(r.at_port_plane(at(0.05, 0.05, 0.02)));
  // At the port's plane but 0.15 m off the axis: not captured, and contact all the same.
  EXPECT_FALSE(r.contains(at(0.15, 0.05, 0.02)));
  EXPECT_TRUE(r.at_port_plane(at(0.15, 0.05, 0.02)));
  // Too fast for the mechanism.
  EXPECT_FALSE(r.contains(at(0.0, 0.05, 0.06)));
  // Half a metre out: neither.
  EXPECT_FALSE(r.contains(at(0.0, 0.5, 0.02)));
  EXPECT_FALSE(r.at_port_plane(at(0.0, 0.5, 0.02)));
  // Behind the port's plane but far from the port (a fly-around on the far side): no contact.
  EXPECT_FALSE(r.at_port_plane(at(5.0, -10.0, 0.0)));
}

TEST(Arrival, CommittedWithinTheRangeOnlyInADocking) {
  const sc::ArrivalRegion r = arrival();
  EXPECT_TRUE(r.committed(at(0.0, 19.0, 0.02)));
  EXPECT_FALSE(r.committed(at(0.0, 21.0, 0.02)));
  const sc::ArrivalRegion off = sc::make_arrival_region(false, sc::CaptureRegion{}, port_goal(), 20.0);
  EXPECT_FALSE(off.enabled);
  EXPECT_FALSE(off.committed(at(0.0, 1.0, 0.02)));
  EXPECT_FALSE(off.contains(at(0.0, 0.0, 0.02)));
  EXPECT_FALSE(off.at_port_plane(at(0.0, 0.0, 0.02)));
}

TEST(Arrival, WithoutCaptureTheGoalIsTheArrival) {
  const sc::ArrivalRegion r = sc::make_arrival_region(true, sc::CaptureRegion{}, port_goal(), 20.0, -Vector3d::UnitY());
  EXPECT_TRUE(r.contains(at(0.02, 0.05, 0.02)));
  EXPECT_FALSE(r.contains(at(0.02, 0.05, 0.04)));  // the goal's velocity tolerance is 0.01 m/s
}

// Body axes = target axes (identity attitude). Thruster k, sign 0 (u_k > 0) exhausts along -e_k.
TEST(FinalApproachMask, NoBrakingAtThePortAndNoPushOnceClosing) {
  sc::SpacecraftParams craft;
  const sc::ApproachConstraints rules(vbar(), craft, 0.0011);
  // 5 m out, closing at 0.02 m/s (above half the 0.03 m/s floor).
  const sc::ThrustMask m = sc::thrust_mask_of(rules, at(0.0, 5.0, 0.02), 2.0);
  EXPECT_FALSE(m.allowed[1][1]);  // u_y < 0 brakes: its exhaust (+y) points at the port
  EXPECT_FALSE(m.allowed[1][0]);  // u_y > 0 pushes toward the port while closing: the approach coasts in
  EXPECT_TRUE(m.allowed[0][0] && m.allowed[0][1] && m.allowed[2][0] && m.allowed[2][1]);  // lateral
  // Closing slower than half the floor: the push is allowed again (the chaser must arrive).
  const sc::ThrustMask slow = sc::thrust_mask_of(rules, at(0.0, 5.0, 0.01), 2.0);
  EXPECT_TRUE(slow.allowed[1][0]);
  EXPECT_FALSE(slow.allowed[1][1]);
  // An estimate 3 cm past the port (on the wrong side of it): braking is still forbidden.
  const sc::ThrustMask past = sc::thrust_mask_of(rules, at(0.0, -0.03, 0.01), 2.0);
  EXPECT_FALSE(past.allowed[1][1]);
  // Far out (100 m): every thruster.
  EXPECT_TRUE(sc::thrust_mask_of(rules, at(0.0, 100.0, 0.02), 2.0).all());
}

TEST(FinalApproachMask, LooksAheadIntoThePlumeRange) {
  sc::SpacecraftParams craft;
  const sc::ApproachConstraints rules(vbar(), craft, 0.0011);
  // 21.5 m out closing at 0.3 m/s: outside the range (+1 m) now, inside it 2 s ahead.
  EXPECT_TRUE(sc::thrust_mask_of(rules, at(0.0, 21.5, 0.3), 0.0).all());
  EXPECT_FALSE(sc::thrust_mask_of(rules, at(0.0, 21.5, 0.3), 2.0).allowed[1][1]);
}

// The truth judges a piece by the thrusters that fire: a misaligned lateral force leaking onto
// the axis does not fire the axial thruster, and the force is never smaller than the applied one.
TEST(FiringControl, CommandedThrustersAppliedMagnitude) {
  sc::Control cmd = sc::Control::Zero(), applied = sc::Control::Zero();
  cmd[sc::kThrust + 0] = 0.05;
  applied[sc::kThrust + 0] = 0.0509;   // 2 % more, and 0.5 deg of misalignment:
  applied[sc::kThrust + 1] = -0.0004;  // a leak onto y, whose thruster was not commanded
  applied[sc::kTorque + 2] = 0.01;
  const sc::Control f = sc::detail::closed_loop::firing_control(cmd, applied);
  EXPECT_EQ(f[sc::kThrust + 1], 0.0);
  EXPECT_GT(f[sc::kThrust + 0], 0.0);
  EXPECT_GE(f.segment<3>(sc::kThrust).norm(), applied.segment<3>(sc::kThrust).norm() * (1.0 - 1e-12));
  EXPECT_EQ(f[sc::kTorque + 2], 0.01);
  // PWM: the thruster on at full thrust for part of the period while the command is the mean.
  cmd[sc::kThrust + 0] = -0.2;
  applied = sc::Control::Zero();
  applied[sc::kThrust + 0] = -1.0;
  EXPECT_EQ(sc::detail::closed_loop::firing_control(cmd, applied)[sc::kThrust + 0], -1.0);
}

}  // namespace
