// The two-body (+J2) truth (sim/two_body.hpp) against closed forms: energy and angular momentum
// of both bodies, the J2 secular drift of the node, the Clohessy-Wiltshire solution at short
// range (the error of the linearisation scaling as range squared), the planner's HCW attitude
// dynamics at the target, an eccentric orbit's period and its leader-follower periodicity, the
// LVLH frame rate, and the state conversions.
#include <gtest/gtest.h>

#include <cmath>

#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/sim/truth.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

constexpr double kDeg = sim::kPi / 180.0;
const double kN400 = sc::Hcw::for_altitude_km(400.0).mean_motion_radps;

sc::State rest_state(const Eigen::Vector3d& r_T, const Eigen::Vector3d& v_T = Eigen::Vector3d::Zero()) {
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = r_T;
  x.segment<3>(sc::kVel) = v_T;
  x[sc::kQuat] = 1.0;
  return x;
}

sim::TwoBodyOptions options(bool j2 = false, double e = 0.0, double inc_deg = 51.6) {
  sim::TwoBodyOptions o;
  o.mean_motion_radps = kN400;
  o.j2 = j2;
  o.target.eccentricity = e;
  o.target.inclination_rad = inc_deg * kDeg;
  return o;
}

double energy(const sim::Gravity& g, const sim::InertialState& s) {
  return 0.5 * s.v_mps.squaredNorm() + g.potential_Jpkg(s.r_m);
}

void coast(sim::TwoBodyPlant& p, double duration_s, double chunk_s = 60.0) {
  for (double t = 0.0; t < duration_s - 1e-9; t += chunk_s) p.advance(sc::Control::Zero(), std::min(chunk_s, duration_s - t));
}

}  // namespace

// Over ten orbits, for both bodies: the energy (with the J2 potential when J2 is on), h_z (J2 is
// symmetric about the Earth's axis) and, without J2, the whole of h. The integration error
// follows the tolerance: drift below 20 times the tolerance at the default and at 1e-12.
TEST(TwoBody, ConservesEnergyAndAngularMomentum) {
  for (double tol : {1e-10, 1e-12}) {
    for (bool j2 : {false, true}) {
      sim::TwoBodyOptions o = options(j2, 0.01);
      o.tolerance = tol;
      sim::TwoBodyPlant p(sc::SpacecraftParams{}, o);
      ASSERT_TRUE(p.ok()) << p.error();
      p.reset(rest_state({100.0, -300.0, 50.0}, {0.05, -0.1, 0.02}), 0.0);
      const sim::Gravity& g = p.gravity();
      const double et0 = energy(g, p.target_inertial()), ec0 = energy(g, p.chaser_inertial());
      const auto h = [](const sim::InertialState& s) { return Eigen::Vector3d(s.r_m.cross(s.v_mps)); };
      const Eigen::Vector3d ht0 = h(p.target_inertial()), hc0 = h(p.chaser_inertial());
      const double period = 2.0 * sim::kPi / kN400;
      coast(p, 10.0 * period);
      ASSERT_TRUE(p.ok());
      const double bound = 20.0 * tol;
      EXPECT_LT(std::fabs(energy(g, p.target_inertial()) / et0 - 1.0), bound) << j2 << " " << tol;
      EXPECT_LT(std::fabs(energy(g, p.chaser_inertial()) / ec0 - 1.0), bound) << j2 << " " << tol;
      const Eigen::Vector3d ht = h(p.target_inertial()), hc = h(p.chaser_inertial());
      EXPECT_LT(std::fabs(ht[2] / ht0[2] - 1.0), bound) << j2 << " " << tol;
      EXPECT_LT(std::fabs(hc[2] / hc0[2] - 1.0), bound) << j2 << " " << tol;
      if (!j2) {
        EXPECT_LT((ht - ht0).norm() / ht0.norm(), bound);
        EXPECT_LT((hc - hc0).norm() / hc0.norm(), bound);
      } else {
        EXPECT_GT((ht - ht0).norm() / ht0.norm(), 1e-3);  // the plane has turned: J2 is on
      }
    }
  }
}

// dOmega/dt = -3/2 n J2 (R_E / p)^2 cos i, against the least-squares slope of the osculating node
// over 30 orbits (the short-period terms average out; the osculating-against-mean difference in
// a, e, i is of order J2, hence the 1 % tolerance). Prograde, retrograde, polar and eccentric.
TEST(TwoBody, J2NodeDriftMatchesTheSecularRate) {
  struct Case {
    double inc_deg, e;
  };
  for (const Case c : {Case{51.6, 0.0}, Case{98.0, 0.0}, Case{28.5, 0.05}, Case{90.0, 0.0}}) {
    sim::TwoBodyPlant p(sc::SpacecraftParams{}, options(true, c.e, c.inc_deg));
    ASSERT_TRUE(p.ok());
    const sim::OrbitElements& el = p.elements();
    const double a = el.semi_major_axis_m, pp = a * (1.0 - c.e * c.e);
    const double n = std::sqrt(sim::kEarthMu_m3ps2 / (a * a * a));
    const double k = sim::kEarthRadius_m / pp;
    const double expected = -1.5 * n * sim::kEarthJ2 * k * k * std::cos(el.inclination_rad);
    const double span = 30.0 * 2.0 * sim::kPi / n;
    double st = 0, so = 0, stt = 0, sto = 0, m = 0, t = 0;
    double prev = sim::raan_rad(p.target_inertial()), unwrap = 0.0;
    for (; t <= span; t += 60.0) {
      if (t > 0.0) p.advance(sc::Control::Zero(), 60.0);
      double om = sim::raan_rad(p.target_inertial());
      if (om - prev > sim::kPi) unwrap -= 2.0 * sim::kPi;
      if (om - prev < -sim::kPi) unwrap += 2.0 * sim::kPi;
      prev = om;
      om += unwrap;
      st += t;
      so += om;
      stt += t * t;
      sto += t * om;
      m += 1.0;
    }
    ASSERT_TRUE(p.ok());
    const double slope = (m * sto - st * so) / (m * stt - st * st);
    if (c.inc_deg == 90.0) {
      EXPECT_LT(std::fabs(slope), 1e-3 * std::fabs(1.5 * n * sim::kEarthJ2 * k * k)) << slope;
    } else {
      EXPECT_NEAR(slope / expected, 1.0, 0.01) << c.inc_deg << " deg: " << slope << " vs " << expected;
    }
  }
  // Without J2 the node stays put.
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, options(false));
  const double om0 = sim::raan_rad(p.target_inertial());
  coast(p, 5.0 * 2.0 * sim::kPi / kN400, 300.0);
  EXPECT_LT(std::fabs(sim::raan_rad(p.target_inertial()) - om0), 1e-11);
}

// A circular two-body orbit against the Clohessy-Wiltshire closed form over one orbit. The
// linearisation's error is of second order in the distance travelled: CW's straight
// along-track axis against the curved orbit alone gives s^2 / (2 a) for an along-track
// excursion s (1 m after an orbit's 3.8 km drift from 100 m below), and a second-order
// energy difference drifts secularly (the V-bar hold: 1.5e-3 m of order, 0.03 m after an
// orbit). So the error stays below 2 (largest range)^2 / a (1 + 3 n t), and ten times the start
// gives about a hundred times it.
TEST(TwoBody, ShortRangeMotionAgreesWithClohessyWiltshire) {
  const sc::Hcw hcw(kN400);
  const double period = 2.0 * sim::kPi / kN400;
  const double a = sim::OrbitElements::semi_major_axis_for_mean_motion_m(kN400);
  const Eigen::Vector3d dirs[3] = {{1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.6, 0.0, 0.8}};
  for (const Eigen::Vector3d& dir : dirs) {
    double err[2] = {0.0, 0.0}, reach[2] = {0.0, 0.0};
    const double range[2] = {10.0, 100.0};
    for (int i = 0; i < 2; ++i) {
      sim::TwoBodyPlant p(sc::SpacecraftParams{}, options(false));
      const Eigen::Vector3d r0 = range[i] * dir;
      const Eigen::Vector3d v0 = 1e-4 * range[i] * Eigen::Vector3d(0.3, -0.5, 0.2);
      p.reset(rest_state(r0, v0), 0.0);
      sc::TranslationState x0;
      x0 << r0, v0;
      for (double t = 60.0; t <= period + 1e-9; t += 60.0) {
        p.advance(sc::Control::Zero(), 60.0);
        const sc::TranslationState cw = hcw.transition(t) * x0;
        err[i] = std::max(err[i], (p.state().segment<3>(sc::kPos) - cw.head<3>()).norm());
        reach[i] = std::max(reach[i], cw.head<3>().norm());
      }
    }
    const double order = reach[1] * reach[1] / a;
    EXPECT_LT(err[1], 2.0 * order * (1.0 + 3.0 * kN400 * period)) << dir.transpose() << ": " << err[1] << " reach " << reach[1];
    EXPECT_GT(err[1], 1e-2 * order) << "the two-body truth is not the linear model";
    EXPECT_NEAR(err[1] / err[0], 100.0, 10.0) << dir.transpose() << ": " << err[0] << " " << err[1];
  }
}

// Constant body thrust with the body held at rest in T (isotropic inertia, omega = 0): the
// forced CW response cw::forced_response, and the planner's own HCW model, to the nonlinear order.
TEST(TwoBody, ForcedMotionAgreesWithTheForcedCwResponse) {
  const sc::Hcw hcw(kN400);
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, options(false));
  sc::ModelPlant<sc::Hcw> m(sc::SpacecraftParams{}, sc::ModelOptions{}, hcw);
  const sc::State x0 = rest_state({-20.0, 30.0, 0.0});
  p.reset(x0, 0.0);
  m.reset(x0, 0.0);
  sc::Control u = sc::Control::Zero();
  u[0] = 0.4;
  u[1] = -0.7;
  u[2] = 0.2;
  for (int k = 0; k < 60; ++k) {
    p.advance(u, 5.0);
    m.advance(u, 5.0);
  }
  sc::TranslationState x0t;
  x0t << x0.segment<3>(sc::kPos), Eigen::Vector3d::Zero();
  const sc::TranslationState cw = sc::cw::forced_response(hcw, x0t, u.head<3>() / 100.0, 300.0);
  const sc::State s = p.state();
  // Second order in the reach (about 330 m here): below reach^2 / a, and n reach^2 / a.
  const double a = sim::OrbitElements::semi_major_axis_for_mean_motion_m(kN400);
  const double order = cw.head<3>().squaredNorm() / a;
  EXPECT_LT((s.segment<3>(sc::kPos) - cw.head<3>()).norm(), order);
  EXPECT_LT((s.segment<3>(sc::kVel) - cw.tail<3>()).norm(), kN400 * order);
  EXPECT_GT((s.segment<3>(sc::kPos) - cw.head<3>()).norm(), 1e-3 * order);
  EXPECT_LT((m.state().segment<3>(sc::kPos) - cw.head<3>()).norm(), 1e-8);
  // The attitude stayed at rest in T: the body's inertial rate is the frame's (0, 0, n).
  EXPECT_LT(sc::attitude_angle_rad(s.segment<4>(sc::kQuat), sc::quat_identity()), 1e-10);
  EXPECT_LT(s.segment<3>(sc::kOmega).norm(), 1e-12);
  EXPECT_NEAR(p.inertial_rate_body_radps()[2], kN400, 1e-15);
}

// At the target (r = 0) on a circular orbit the HCW attitude equations with the gravity-gradient
// torque are exact, so the planner's model and the two-body truth must agree for an asymmetric
// body tumbling slowly: this checks the omega convention (rate relative to T) and the torque.
TEST(TwoBody, AttitudeAtTheTargetMatchesTheHcwModel) {
  sc::SpacecraftParams craft;
  craft.inertia_kgm2 = Eigen::Vector3d(10.0, 16.0, 21.0).asDiagonal();
  craft.inertia_kgm2(0, 1) = craft.inertia_kgm2(1, 0) = 0.8;
  const sc::Hcw hcw(kN400, true);
  sim::TwoBodyOptions o = options(false);
  o.gravity_gradient = true;
  o.tolerance = 1e-12;
  sim::TwoBodyPlant p(craft, o);
  sc::ModelPlant<sc::Hcw> m(craft, sc::ModelOptions{}, hcw, 16);
  sc::State x0 = rest_state(Eigen::Vector3d::Zero());
  x0.segment<4>(sc::kQuat) = sc::quat_from_euler_zyx_rad(0.7, -0.4, 0.3);
  x0.segment<3>(sc::kOmega) = Eigen::Vector3d(2e-3, -1e-3, 1.5e-3);
  p.reset(x0, 0.0);
  m.reset(x0, 0.0);
  sc::Control u = sc::Control::Zero();
  u[3] = 1e-4;
  u[5] = -5e-5;
  double worst_q = 0.0, worst_w = 0.0;
  for (int k = 0; k < 300; ++k) {
    p.advance(u, 10.0);
    m.advance(u, 10.0);
    worst_q = std::max(worst_q, sc::attitude_angle_rad(p.state().segment<4>(sc::kQuat), m.state().segment<4>(sc::kQuat)));
    worst_w = std::max(worst_w, (p.state().segment<3>(sc::kOmega) - m.state().segment<3>(sc::kOmega)).norm());
  }
  EXPECT_LT(worst_q, 1e-8);
  EXPECT_LT(worst_w, 1e-11);
  // The chaser stays at the target's centre (it is the same point).
  EXPECT_LT(p.state().segment<3>(sc::kPos).norm(), 1e-6);
  // Without the gradient torque in the truth, the attitudes part: the torque is there to test.
  sim::TwoBodyPlant q(craft, options(false));
  q.reset(x0, 0.0);
  for (int k = 0; k < 300; ++k) q.advance(u, 10.0);
  EXPECT_GT(sc::attitude_angle_rad(q.state().segment<4>(sc::kQuat), m.state().segment<4>(sc::kQuat)), 1e-5);
}

// e = 0.1: the target's period is 2 pi sqrt(a^3 / mu), its perigee and apogee radii a (1 -+ e),
// the frame rate h / r^2 varies by ((1 + e) / (1 - e))^2, and a chaser on the same orbit a little
// ahead (the same a: the same period) comes back to its relative state after one period.
TEST(TwoBody, EccentricOrbitSanity) {
  const double e = 0.1;
  sim::TwoBodyOptions o = options(false, e, 40.0);
  o.target.semi_major_axis_m = 7.5e6;
  o.target.arg_perigee_rad = 0.3;
  o.target.raan_rad = -1.1;
  o.tolerance = 1e-12;
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, o);
  ASSERT_TRUE(p.ok()) << p.error();
  const double a = 7.5e6, period = 2.0 * sim::kPi * std::sqrt(a * a * a / sim::kEarthMu_m3ps2);
  // The chaser: the same elements 2e-5 rad of true anomaly later (about 130 m ahead).
  sim::OrbitElements el2 = p.elements();
  el2.true_anomaly_rad += 2e-5;
  const sim::InertialState c = sim::state_from_elements(el2);
  const sim::InertialState t0 = p.target_inertial();
  EXPECT_NEAR(t0.r_m.norm(), a * (1.0 - e), 1e-6);
  // The chaser's relative state in T, written out here from the definitions.
  const Eigen::Vector3d xh = t0.r_m.normalized(), zh = t0.r_m.cross(t0.v_mps).normalized(), yh = zh.cross(xh);
  Eigen::Matrix3d rit;
  rit << xh, yh, zh;
  const double w = t0.r_m.cross(t0.v_mps).norm() / t0.r_m.squaredNorm();
  const Eigen::Vector3d r_T = rit.transpose() * (c.r_m - t0.r_m);
  const Eigen::Vector3d v_T = rit.transpose() * (c.v_mps - t0.v_mps) - Eigen::Vector3d(0, 0, w).cross(r_T);
  p.reset(rest_state(r_T, v_T), 0.0);
  EXPECT_LT((p.chaser_inertial().r_m - c.r_m).norm(), 1e-7);
  EXPECT_LT((p.chaser_inertial().v_mps - c.v_mps).norm(), 1e-10);
  const double w_perigee = p.frame().omega_T_radps[2];
  EXPECT_NEAR(w_perigee, w, 1e-18);
  coast(p, 0.5 * period, 0.5 * period / 40.0);
  EXPECT_NEAR(p.target_inertial().r_m.norm(), a * (1.0 + e), 1e-3);
  EXPECT_NEAR(w_perigee / p.frame().omega_T_radps[2], std::pow((1.0 + e) / (1.0 - e), 2), 1e-8);
  const double range_apogee = p.state().segment<3>(sc::kPos).norm();
  EXPECT_GT(std::fabs(range_apogee / r_T.norm() - 1.0), 0.1);  // not a trivial hold
  coast(p, 0.5 * period, 0.5 * period / 40.0);
  EXPECT_LT((p.target_inertial().r_m - t0.r_m).norm(), 1e-3);
  EXPECT_LT((p.state().segment<3>(sc::kPos) - r_T).norm(), 1e-6);
  EXPECT_LT((p.state().segment<3>(sc::kVel) - v_T).norm(), 1e-9);
}

// With J2 the orbit plane turns: the frame rate's x component (r (a . z) / |h|) against a
// finite difference of the LVLH axes along the integrated orbit.
TEST(TwoBody, LvlhFrameRateWithJ2MatchesTheAxesMotion) {
  sim::TwoBodyOptions o = options(true, 0.02);
  o.tolerance = 1e-13;
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, o);
  coast(p, 1234.0);
  const double dt = 0.5;
  const Eigen::Matrix3d r0 = p.frame().r_it;
  p.advance(sc::Control::Zero(), dt);
  const sim::LvlhFrame mid = p.frame();
  p.advance(sc::Control::Zero(), dt);
  const Eigen::Matrix3d r2 = p.frame().r_it;
  // omega^ = R^T dR/dt in T, by the central difference.
  const Eigen::Matrix3d w = mid.r_it.transpose() * (r2 - r0) / (2.0 * dt);
  const Eigen::Vector3d fd(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1)));
  EXPECT_GT(std::fabs(mid.omega_T_radps[0]), 1e-7);  // J2 turns the plane: not zero
  EXPECT_NEAR(fd[0], mid.omega_T_radps[0], 1e-4 * std::fabs(mid.omega_T_radps[0]));
  EXPECT_NEAR(fd[1], 0.0, 1e-12);
  EXPECT_NEAR(fd[2], mid.omega_T_radps[2], 1e-7 * mid.omega_T_radps[2]);  // (dt n)^2 / 6: 6e-8
}

TEST(TwoBody, StateRoundTripsAndResetAtALaterTime) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, options(true, 0.05));
  sc::State x = rest_state({12.0, -340.0, 7.0}, {0.01, 0.02, -0.03});
  x.segment<4>(sc::kQuat) = sc::quat_from_euler_zyx_rad(-0.8, 0.4, 2.0);
  x.segment<3>(sc::kOmega) = Eigen::Vector3d(0.01, -0.02, 0.005);
  p.reset(x, 0.0);
  const sc::State y = p.state();
  EXPECT_LT((y.head<6>() - x.head<6>()).norm(), 1e-9);
  EXPECT_LT(sc::attitude_angle_rad(y.segment<4>(sc::kQuat), x.segment<4>(sc::kQuat)), 1e-12);
  EXPECT_LT((y.segment<3>(sc::kOmega) - x.segment<3>(sc::kOmega)).norm(), 1e-15);
  EXPECT_GE(y[sc::kQuat], 0.0);
  // reset at t = 1000 s puts the target where 1000 s of its orbit has it.
  sim::TwoBodyPlant q(sc::SpacecraftParams{}, options(true, 0.05));
  q.advance(sc::Control::Zero(), 400.0);
  q.advance(sc::Control::Zero(), 600.0);
  p.reset(x, 1000.0);
  EXPECT_EQ(p.time_s(), 1000.0);
  EXPECT_LT((p.target_inertial().r_m - q.target_inertial().r_m).norm(), 1e-4);
  EXPECT_LT((p.state() - y).head<6>().norm(), 1e-9);
}

TEST(TwoBody, BadSettingsNameTheKey) {
  sim::TwoBodyOptions o = options();
  o.target.eccentricity = 0.95;
  EXPECT_STREQ(o.validate(), "closed_loop.truth.eccentricity");
  o = options();
  o.tolerance = 0.0;
  EXPECT_STREQ(o.validate(), "closed_loop.truth.tolerance");
  o = options();
  o.mean_motion_radps = 0.0;
  EXPECT_STREQ(o.validate(), "dynamics.mean_motion_rad_s");
  o = options();
  o.target.semi_major_axis_m = 6.0e6;  // below the surface
  EXPECT_STREQ(o.validate(), "closed_loop.truth.semi_major_axis_m");
  o = options();
  o.target.inclination_rad = -0.1;
  EXPECT_STREQ(o.validate(), "closed_loop.truth.inclination_deg");
  sim::TwoBodyPlant bad(sc::SpacecraftParams{}, o);
  EXPECT_FALSE(bad.ok());
  EXPECT_STREQ(bad.error(), "closed_loop.truth.inclination_deg");
  bad.advance(sc::Control::Zero(), 10.0);  // no crash, nothing integrated
  EXPECT_FALSE(bad.state().allFinite());
  sc::SpacecraftParams no_mass;
  no_mass.mass_kg = 0.0;
  EXPECT_STREQ(sim::TwoBodyPlant(no_mass, options()).error(), "mass_kg");
  // The truth choice: two_body needs orbital dynamics.
  sim::TruthOptions t;
  t.model = sim::TruthModel::TwoBody;
  EXPECT_STREQ(t.validate(false, 0.0), "closed_loop.truth.model");
  EXPECT_EQ(t.validate(true, kN400), nullptr);
  t.two_body.tolerance = 1.0;
  EXPECT_STREQ(t.validate(true, kN400), "closed_loop.truth.tolerance");
  // A negative step is refused, not integrated backwards.
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, options());
  p.advance(sc::Control::Zero(), -1.0);
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.status(), sbmpo::AdaptiveStatus::BadInput);
  p.reset(rest_state({1.0, 0.0, 0.0}), 0.0);
  EXPECT_TRUE(p.ok());
}

// TruthPlant flies the plant the options name (two_body only under HCW).
TEST(TwoBody, TruthChoiceBuildsThePlant) {
  sim::TruthOptions t;
  const sc::Hcw hcw(kN400);
  EXPECT_EQ(sim::TruthPlant<sc::Hcw>(t, sc::SpacecraftParams{}, sc::ModelOptions{}, hcw).model(), sim::TruthModel::Planner);
  t.model = sim::TruthModel::TwoBody;
  sim::TruthPlant<sc::Hcw> p(t, sc::SpacecraftParams{}, sc::ModelOptions{}, hcw);
  EXPECT_EQ(p.model(), sim::TruthModel::TwoBody);
  EXPECT_EQ(sim::TruthPlant<sc::FreeSpace>(t, sc::SpacecraftParams{}, sc::ModelOptions{}, sc::FreeSpace{}).model(),
            sim::TruthModel::Planner);
  // The wrapper is the two-body plant: same states, bit for bit.
  sc::State x0 = sc::State::Zero();
  x0[sc::kQuat] = 1.0;
  x0[sc::kPos + 1] = -150.0;
  sim::TwoBodyPlant direct(sc::SpacecraftParams{}, sim::two_body_options_for(t, hcw));
  p.reset(x0, 0.0);
  direct.reset(x0, 0.0);
  sc::Control u = sc::Control::Zero();
  u[1] = 0.2;
  p.advance(u, 30.0);
  direct.advance(u, 30.0);
  EXPECT_EQ(p.state(), direct.state());
  EXPECT_TRUE(p.ok());
}
