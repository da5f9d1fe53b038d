// The capture envelope (approach_capture.hpp) on each of its limits, just inside and just
// outside, and the tightened rules of approach.hpp (what a closed loop plans with).
#include <gtest/gtest.h>

#include <cmath>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/approach_capture.hpp"

namespace {

using namespace fixtures;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

sc::ApproachRules vbar() {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 30.0, 0.57};
  a.closing_speed = {true, 0.01, 0.03};
  a.keep_out = {true, Vector3d::Zero(), 20.0};
  a.keep_out_zones.push(sc::KeepOutZone::ellipsoid(Vector3d::Zero(), Vector3d(30.0, 40.0, 20.0)));
  a.plume = {true, 20.0, 30.0 * kDeg};
  a.capture.enabled = true;
  a.capture.lateral_m = 0.1;
  a.capture.angle_rad = 5.0 * kDeg;
  a.capture.closing_speed_min_mps = 0.005;
  a.capture.closing_speed_max_mps = 0.03;
  return a;
}

// A state at lateral offset `lat` (x), axial offset `ax` (out of the port), closing at `s`,
// turned by `deg` about z.
sc::State at(double lat, double ax, double s, double deg = 0.0) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(deg * kDeg, Vector3d::UnitZ()));
  return make_state(Vector3d(lat, -2.0 - ax, 0.0), Vector3d(0.0, s, 0.0), q);
}

TEST(ApproachCapture, EachLimit) {
  const sc::CaptureRegion c = sc::make_capture_region(vbar(), 0.1, Vector4d(1.0, 0.0, 0.0, 0.0));
  ASSERT_TRUE(c.enabled);
  EXPECT_TRUE(c.contains(at(0.0, 0.0, 0.02)));
  EXPECT_NEAR(c.errors(at(0.1, 0.0, 0.02)).lateral_m, 0.1, 1e-12);
  EXPECT_TRUE(c.contains(at(0.0999, 0.0, 0.02)));
  EXPECT_FALSE(c.contains(at(0.1001, 0.0, 0.02)));
  EXPECT_TRUE(c.contains(at(0.0, 0.0999, 0.02)));  // axial: the goal's 0.1 m
  EXPECT_FALSE(c.contains(at(0.0, -0.1001, 0.02)));
  EXPECT_TRUE(c.contains(at(0.0, 0.0, 0.0051)));
  EXPECT_FALSE(c.contains(at(0.0, 0.0, 0.0049)));
  EXPECT_TRUE(c.contains(at(0.0, 0.0, 0.0299)));
  EXPECT_FALSE(c.contains(at(0.0, 0.0, 0.0301)));
  EXPECT_FALSE(c.contains(at(0.0, 0.0, -0.01)));  // moving away
  EXPECT_NEAR(c.errors(at(0.0, 0.0, 0.02, 4.0)).angle_rad, 4.0 * kDeg, 1e-9);
  EXPECT_TRUE(c.contains(at(0.0, 0.0, 0.02, 4.99)));
  EXPECT_FALSE(c.contains(at(0.0, 0.0, 0.02, 5.01)));
  sc::ApproachRules off = vbar();
  off.capture.enabled = false;
  EXPECT_FALSE(sc::make_capture_region(off, 0.1, Vector4d(1.0, 0.0, 0.0, 0.0)).enabled);
}

TEST(ApproachCapture, ValidateNamesTheField) {
  sc::ApproachRules a = vbar();
  EXPECT_EQ(a.validate(), nullptr);
  a.capture.closing_speed_max_mps = 0.004;  // below the minimum
  EXPECT_STREQ(a.validate(), "capture.closing_speed_max_mps");
  a = vbar();
  a.cone.apex_offset_m = -0.1;
  EXPECT_STREQ(a.validate(), "cone.apex_offset_m");
}

TEST(ApproachCapture, TightenedRules) {
  const sc::ApproachRules a = vbar();
  const sc::ApproachRules t = sc::tightened(a, 0.2, 0.02);
  EXPECT_NEAR(t.cone.half_angle_rad, 8.0 * kDeg, 1e-12);
  EXPECT_EQ(t.cone.range_m, a.cone.range_m);
  EXPECT_NEAR(t.cone.lead_in_m, 0.2 * a.cone.range_m, 1e-12);
  EXPECT_NEAR(t.closing_speed.per_s, 0.008, 1e-15);
  EXPECT_NEAR(t.closing_speed.floor_mps, 0.024, 1e-15);
  EXPECT_NEAR(t.keep_out.radius_m, 24.0, 1e-12);
  EXPECT_NEAR(t.keep_out_zones.zone[0].semi_axes_m[1], 48.0, 1e-12);
  EXPECT_NEAR(t.plume.half_angle_rad, 42.0 * kDeg, 1e-12);
  EXPECT_EQ(t.cone.apex_offset_m, a.cone.apex_offset_m);
  EXPECT_EQ(t.capture.lateral_m, a.capture.lateral_m);
  // The floor is kept at the goal's closing speed; 0 changes nothing; f is clamped to 0.5.
  EXPECT_NEAR(sc::tightened(a, 0.5, 0.02).closing_speed.floor_mps, 0.02, 1e-15);
  EXPECT_EQ(sc::tightened(a, 0.0).cone.half_angle_rad, a.cone.half_angle_rad);
  EXPECT_NEAR(sc::tightened(a, 3.0).cone.half_angle_rad, 5.0 * kDeg, 1e-12);
  EXPECT_EQ(t.validate(), nullptr);
}

}  // namespace
