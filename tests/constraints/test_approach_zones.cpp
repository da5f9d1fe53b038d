// Keep-out zones (approach.hpp, approach_geometry.hpp, approach_drift.hpp) against brute force:
// the exact point-to-ellipsoid distance against a dense surface search, the cheap and segment
// bounds never above the truth, the checker's keep-out rule over several zones with the corridor
// exemption on its limit, the apex offset's width at the port, and the dispersed passive-safety
// certificate against sampled velocity errors and dense drift sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"

namespace {

using namespace fixtures;
namespace ag = sc::approach_geometry;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Brute force: the distance from y to the surface point e * (spherical direction), over a
// 720 x 360 grid, then refined by a local grid around the best cell.
double brute_ellipsoid_distance(const Vector3d& y, const Vector3d& e) {
  double best = 1e300, bu = 0.0, bv = 0.0;
  const auto at = [&](double u, double v) {
    return (Vector3d(e[0] * std::cos(u) * std::sin(v), e[1] * std::sin(u) * std::sin(v), e[2] * std::cos(v)) - y).norm();
  };
  for (int i = 0; i < 720; ++i)
    for (int j = 0; j <= 360; ++j) {
      const double u = 2.0 * kPi * i / 720, v = kPi * j / 360, d = at(u, v);
      if (d < best) best = d, bu = u, bv = v;
    }
  double h = 2.0 * kPi / 720;
  for (int level = 0; level < 30; ++level, h *= 0.5)
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) {
        const double u = bu + i * h / 4, v = bv + j * h / 4, d = at(u, v);
        if (d < best) best = d, bu = u, bv = v;
      }
  return best;
}

TEST(ApproachZones, EllipsoidDistanceMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0), E(0.5, 4.0);
  for (int k = 0; k < 60; ++k) {
    const Vector3d e(E(rng), E(rng), E(rng));
    Vector3d y(U(rng) * 2.0 * e[0], U(rng) * 2.0 * e[1], U(rng) * 2.0 * e[2]);
    if (k % 10 == 0) y[k % 3] = 0.0;                 // on a principal plane
    if (k % 20 == 5) y = 0.1 * y.cwiseProduct(e.cwiseInverse());  // near the centre
    const double d = ag::point_ellipsoid_distance(y, e), b = brute_ellipsoid_distance(y, e);
    EXPECT_NEAR(d, b, 1e-6 * (1.0 + b)) << "case " << k << " y " << y.transpose() << " e " << e.transpose();
  }
}

TEST(ApproachZones, BoundsNeverAboveTheTruth) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-60.0, 60.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const ag::ZoneFrame z(sc::KeepOutZone::ellipsoid(Vector3d(3, -2, 1), Vector3d(30, 10, 8), R));
  for (int k = 0; k < 300; ++k) {
    const Vector3d a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng));
    const double sa = z.signed_distance(a);
    EXPECT_LE(z.distance_lower_bound(a), sa + 1e-12);
    double seg = 1e300;  // dense sampling of the segment: the bound must be below every sample
    for (int i = 0; i <= 2000; ++i) seg = std::fmin(seg, z.signed_distance(a + (b - a) * (i / 2000.0)));
    const double lb = z.segment_lower_bound(a, b, 1e9);  // ask for the exact minimum
    EXPECT_LE(lb, seg + 1e-9);
    if (seg > 0.0) {
      EXPECT_GT(lb, seg - 1e-3) << "the convex search should be tight outside";
    }
  }
}

sc::ApproachRules zoned() {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -10.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.cone = {true, 10.0 * kDeg, 12.0};  // the cone rule bites only within 12 m of the port
  a.keep_out_zones.push(sc::KeepOutZone::ellipsoid(Vector3d::Zero(), Vector3d(20.0, 30.0, 15.0)));
  a.keep_out_zones.push(sc::KeepOutZone::sphere(Vector3d(60.0, 0.0, 0.0), 5.0));
  return a;
}

sc::ApproachCheckOptions exact() {
  sc::ApproachCheckOptions o;
  o.cone_margin_rad = o.speed_margin_mps = o.distance_margin_m = o.plume_margin_rad = 0.0;
  return o;
}

TEST(ApproachZones, EveryZoneWithTheCorridorExemption) {
  const sc::ApproachConstraints c(zoned(), sc::SpacecraftParams{}, 0.0, exact());
  ASSERT_EQ(c.num_zones(), 2);
  // The ellipsoid's x semi-axis: on the limit, just inside, just outside.
  EXPECT_NEAR(c.keep_out_margin_m(Vector3d(20.0, 0.0, 0.0)), 0.0, 1e-9);
  EXPECT_EQ(c.first_violation(make_state(Vector3d(19.99, 0.0, 0.0))), sc::ApproachRule::KeepOut);
  EXPECT_TRUE(c.state_valid(make_state(Vector3d(20.01, 0.0, 0.0))));
  // The sphere of the list.
  EXPECT_NEAR(c.keep_out_margin_m(Vector3d(55.0, 0.0, 0.0)), 0.0, 1e-12);
  EXPECT_EQ(c.first_violation(make_state(Vector3d(56.0, 0.0, 0.0))), sc::ApproachRule::KeepOut);
  // Inside the ellipsoid but inside the corridor (the port at y = -10 is inside the ellipsoid).
  EXPECT_TRUE(c.state_valid(make_state(Vector3d(0.0, -20.0, 0.0))));
  EXPECT_TRUE(std::isinf(c.keep_out_margin_m(Vector3d(0.0, -20.0, 0.0))));
  // Just outside the cone at 10 m from the port: the ellipsoid bites.
  const Vector3d out = Vector3d(0.0, -10.0, 0.0) + 10.0 * Vector3d(std::sin(10.5 * kDeg), -std::cos(10.5 * kDeg), 0.0);
  EXPECT_EQ(c.first_violation(make_state(out)), sc::ApproachRule::Cone);  // the cone rule first
  EXPECT_LT(c.keep_out_margin_m(out), -5.0);
  // The margin is the exact Euclidean distance (not a scaled value): 5 m beyond the z axis' tip.
  EXPECT_NEAR(c.keep_out_margin_m(Vector3d(0.0, 0.0, 20.0)), 5.0, 1e-9);
}

TEST(ApproachZones, ApexOffsetWidensTheCorridorAtThePort) {
  sc::ApproachRules a = zoned();
  a.cone.apex_offset_m = 0.5;  // width at the port: 0.5 tan(10 deg) = 0.0882 m
  const sc::ApproachConstraints c(a, sc::SpacecraftParams{}, 0.0, exact());
  const double w = 0.5 * std::tan(10.0 * kDeg);
  EXPECT_TRUE(c.in_corridor(Vector3d(0.999 * w, -10.0, 0.0)));
  EXPECT_FALSE(c.in_corridor(Vector3d(1.001 * w, -10.0, 0.0)));
  EXPECT_NEAR(c.cone_margin_rad(Vector3d(w, -10.0, 0.0)), 0.0, 1e-12);
  const sc::ApproachConstraints tip(zoned(), sc::SpacecraftParams{}, 0.0, exact());
  EXPECT_FALSE(tip.in_corridor(Vector3d(0.01, -10.0, 0.0))) << "no offset: the tip has no width";
  // Beyond range_m (measured from the port) nothing changes.
  EXPECT_FALSE(c.in_corridor(Vector3d(0.0, -22.01, 0.0)));
  EXPECT_TRUE(c.in_corridor(Vector3d(0.0, -21.99, 0.0)));
}

// The dispersed-drift certificate against sampled velocity errors: whenever it says clear, no
// sampled error (nor the nominal drift) comes closer than the margin; and a state whose sampled
// drifts all stay 2 m clear is certified.
TEST(ApproachZones, VelocityErrorCertificateAgainstSampling) {
  const double n = 0.00113;  // rad/s, about 400 km
  const sc::FreeDrift drift{n};
  const ag::ZoneFrame z(sc::KeepOutZone::ellipsoid(Vector3d::Zero(), Vector3d(20.0, 40.0, 15.0)));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> P(-150.0, 150.0), V(-0.05, 0.05);
  std::normal_distribution<double> G(0.0, 1.0);
  const double H = 1200.0, sigma = 0.005;
  int certified = 0, clear_by_sampling = 0;
  for (int k = 0; k < 40; ++k) {
    const Vector3d r(P(rng), P(rng), 0.3 * P(rng)), v(V(rng), V(rng), V(rng));
    double sampled = 1e300;
    for (int j = 0; j < 14; ++j) {
      Vector3d e(G(rng), G(rng), G(rng));
      e = j == 0 ? Vector3d::Zero() : Vector3d(sigma * e.normalized());
      for (int i = 0; i <= 600; ++i) sampled = std::fmin(sampled, z.signed_distance(drift.position(r, v + e, H * i / 1200)));
    }
    const bool cert = sc::drift_clear(drift, z, r, v, H, 0.0, 0.0, sigma);
    if (cert) {
      ++certified;
      EXPECT_GE(sampled, -1e-6) << "certified but a sampled drift enters, case " << k;
      EXPECT_GE(sc::drift_min_margin(drift, z, r, v, H, 0.0, sigma), -1e-6);
    }
    if (sampled > 2.0) ++clear_by_sampling;
  }
  EXPECT_GT(certified, 0);
  EXPECT_GE(certified, clear_by_sampling / 2) << "the bound should not be hopelessly loose";
  // On its limit in free space (sphere, no error): exact.
  const ag::ZoneFrame s(sc::KeepOutZone::sphere(Vector3d::Zero(), 10.0));
  const sc::FreeDrift line{0.0};
  EXPECT_TRUE(sc::drift_clear(line, s, Vector3d(10.01, -50.0, 0.0), Vector3d(0.0, 0.1, 0.0), 1000.0, 0.0));
  EXPECT_FALSE(sc::drift_clear(line, s, Vector3d(9.99, -50.0, 0.0), Vector3d(0.0, 0.1, 0.0), 1000.0, 0.0));
  // A velocity error of 1 mm/s adds 0.5 m by the closest approach (t = 500 s): a 0.3 m pass is then unsafe, 1.5 m safe.
  EXPECT_FALSE(sc::drift_clear(line, s, Vector3d(10.3, -50.0, 0.0), Vector3d(0.0, 0.1, 0.0), 1000.0, 0.0, 0.0, 0.001));
  EXPECT_TRUE(sc::drift_clear(line, s, Vector3d(11.5, -50.0, 0.0), Vector3d(0.0, 0.1, 0.0), 1000.0, 0.0, 0.0, 0.001));
}

// Passive safety between waypoints: an edge whose end states drift clear of the sphere while
// the drift from its middle crosses it (the free-space fly-around gap of issue 22).
TEST(ApproachZones, PassiveSafetyBetweenWaypoints) {
  sc::ApproachRules a;
  a.enabled = true;
  a.port_position_m = Vector3d(0.0, -2.0, 0.0);
  a.port_axis = Vector3d(0.0, -1.0, 0.0);
  a.keep_out = {true, Vector3d::Zero(), 10.0};
  a.passive_safety = {true, 2000.0};
  const sc::State xa = make_state(Vector3d(12.0, -41.0, 0.0), Vector3d(0.03, 0.1, 0.0));
  const sc::State xb = make_state(Vector3d(11.4, -39.0, 0.0), Vector3d(-0.09, 0.1, 0.0));
  sc::ApproachCheckOptions whole_path = exact();
  whole_path.passive_spacing_s = 1.0;
  const sc::ApproachConstraints c(a, sc::SpacecraftParams{}, 0.0, whole_path);
  ASSERT_TRUE(c.state_valid(xa));
  ASSERT_TRUE(c.state_valid(xb));
  EXPECT_FALSE(c.edge_valid(xa, xb, 20.0)) << "the drift from the edge's middle enters the sphere";
  sc::ApproachCheckOptions waypoints_only = exact();
  waypoints_only.passive_spacing_s = 0.0;
  EXPECT_TRUE(sc::ApproachConstraints(a, sc::SpacecraftParams{}, 0.0, waypoints_only).edge_valid(xa, xb, 20.0));
  // The report's margin is the least over the interior states, below both ends'.
  const sc::ApproachMargins m = c.margins_along({xa, xb}, {sc::Control::Zero()}, {0.0, 20.0});
  EXPECT_LT(m.passive_safety_m, 0.0);
  EXPECT_GT(std::fmin(c.passive_safety_margin_m(xa.segment<3>(sc::kPos), xa.segment<3>(sc::kVel)),
                      c.passive_safety_margin_m(xb.segment<3>(sc::kPos), xb.segment<3>(sc::kVel))),
            5.0);
  // Brute force: drift from the edge's Hermite states every 0.05 s; the report (states 1 s apart)
  // agrees to what 1 s of the edge can change.
  const sc::EdgeHermite h(xa, xb, 20.0);
  double brute = 1e300;
  for (int k = 0; k <= 400; ++k) {
    const Vector3d r = h.position(k / 400.0), v = h.velocity(k / 400.0);
    for (int i = 0; i <= 4000; ++i) brute = std::fmin(brute, (r + v * (2000.0 * i / 4000)).norm() - 10.0);
  }
  EXPECT_NEAR(m.passive_safety_m, brute, 0.25);
  EXPECT_GE(m.passive_safety_m, brute - 0.01);  // brute samples the drift time every 0.5 s
}

}  // namespace
