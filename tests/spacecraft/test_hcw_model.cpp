// Tests of the Hcw policy (hcw.hpp) inside SpacecraftModel<NoObstacles, Hcw> (model.hpp): free
// drift and constant thrust against the closed forms of cw.hpp at the default planning step,
// the attitude of a body at rest in the rotating frame (with the holding torque an anisotropic
// body needs), conservation of the inertial angular momentum, the gravity-gradient torque,
// two-impulse and minimum-energy transfers flown through the model, and what a free-space plan
// misses when it is flown in orbit.

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
namespace cw = sbmpo::spacecraft::cw;
using sc::Control;
using sc::Quat;
using sc::State;
using sc::TranslationState;

namespace {

constexpr double kPi = 3.14159265358979323846;
const sc::Hcw kHcw400 = sc::Hcw::for_altitude_km(400.0);
using HcwModel = sc::SpacecraftModel<sc::NoObstacles, sc::Hcw>;
constexpr double kStep = 5.0;  // RendezvousSettings{}.step_s, the default planning step

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
Eigen::Vector3d random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}
Eigen::Matrix3d random_inertia(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(10.0, 18.0);  // 10 + 10 > 18: physical
  const Eigen::Matrix3d r = sc::rotation_matrix(random_quat(rng));
  return r * Eigen::Vector3d(u(rng), u(rng), u(rng)).asDiagonal() * r.transpose();
}
State make_state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Quat& q,
                 const Eigen::Vector3d& w) {
  State x;
  x << r, v, q, w;
  return x;
}
TranslationState translation(const State& x) { return x.head<6>(); }
// Rotation of T relative to inertial space after t seconds: v_I = Rz(n t) v_T.
Eigen::Matrix3d frame_to_inertial(double n, double t) {
  const double c = std::cos(n * t), s = std::sin(n * t);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
int orbit_steps(double n) { return static_cast<int>(std::lround(2.0 * kPi / n / kStep)); }

}  // namespace

TEST(HcwPolicy, ValidateConstantsAndNaturalTerms) {
  EXPECT_EQ(sc::Hcw().validate(), std::string("mean_motion_rad_s"));
  EXPECT_EQ(sc::Hcw(-1e-3).validate(), std::string("mean_motion_rad_s"));
  EXPECT_EQ(sc::Hcw(0.02).validate(), std::string("mean_motion_rad_s"));
  EXPECT_EQ(sc::Hcw(std::nan("")).validate(), std::string("mean_motion_rad_s"));
  EXPECT_EQ(sc::Hcw(1e-3).validate(), nullptr);
  // The same Earth as problem.hpp.
  EXPECT_EQ(sc::Hcw::kEarthMuKm3ps2, sc::kEarthMuKm3ps2);
  EXPECT_EQ(sc::Hcw::kEarthRadiusKm, sc::kEarthRadiusKm);
  EXPECT_DOUBLE_EQ(kHcw400.mean_motion_radps, sc::mean_motion_for_altitude_radps(400.0));
  EXPECT_NEAR(kHcw400.mean_motion_radps, 1.1314e-3, 1e-7);
  EXPECT_FALSE(kHcw400.gravity_gradient);
  EXPECT_TRUE(sc::Hcw::for_altitude_km(400.0, true).gravity_gradient);
  const double n = 1e-3;
  const sc::Hcw h(n);
  EXPECT_EQ(h.frame_rate_T_radps(), Eigen::Vector3d(0, 0, n));
  const Eigen::Vector3d r(10, -20, 30), v(0.1, 0.2, -0.3);
  const Eigen::Vector3d a = h.natural_acceleration_mps2(r, v);
  EXPECT_DOUBLE_EQ(a[0], 3 * n * n * 10 + 2 * n * 0.2);
  EXPECT_DOUBLE_EQ(a[1], -2 * n * 0.1);
  EXPECT_DOUBLE_EQ(a[2], -n * n * 30);
  // The natural acceleration is the Coriolis, centrifugal and tidal terms.
  const Eigen::Vector3d c = h.frame_rate_T_radps();
  const Eigen::Vector3d tidal = n * n * Eigen::Vector3d(2 * r[0], -r[1], -r[2]);
  EXPECT_LT((a - (-2.0 * c.cross(v) - c.cross(c.cross(r)) + tidal)).norm(), 1e-18);
  // The bound holds on random samples and is attained at r along x, v along y.
  std::mt19937_64 rng(1);
  for (int k = 0; k < 10000; ++k) {
    const Eigen::Vector3d rr = random_vec(rng, -500, 500), vv = random_vec(rng, -2, 2);
    EXPECT_LE(h.natural_acceleration_mps2(rr, vv).norm(),
              h.natural_acceleration_bound_mps2(rr.norm(), vv.norm()) * (1 + 1e-15));
  }
  EXPECT_DOUBLE_EQ(h.natural_acceleration_mps2(Eigen::Vector3d(7, 0, 0), Eigen::Vector3d(0, 0.3, 0)).norm(),
                   h.natural_acceleration_bound_mps2(7.0, 0.3));
  // An invalid policy makes the model refuse every state.
  const HcwModel bad(sc::SpacecraftParams{}, sc::NoObstacles{}, sc::ModelOptions{}, sc::Hcw());
  EXPECT_EQ(bad.params_error(), std::string("mean_motion_rad_s"));
  EXPECT_FALSE(bad.is_valid(make_state({0, 0, 0}, {0, 0, 0}, sc::quat_identity(), {0, 0, 0})));
}

TEST(HcwModel, FreeDriftMatchesCwStmOverOneOrbitAtDefaultStep) {
  // Default ModelOptions: the model picks its own sub-steps (for the Table 2 vehicle at rest,
  // two per 5 s step: the rotation cap counts what full torque could add). Target: relative
  // error <= 1e-9 over one orbit.
  std::mt19937_64 rng(2);
  const HcwModel model(sc::SpacecraftParams{}, sc::NoObstacles{}, sc::ModelOptions{}, kHcw400);
  const int steps = orbit_steps(kHcw400.mean_motion_radps);
  double worst_r = 0.0, worst_v = 0.0;
  int substeps = 0;
  for (int k = 0; k < 20; ++k) {
    State x = make_state(random_vec(rng, -5000, 5000), random_vec(rng, -3, 3), random_quat(rng),
                         Eigen::Vector3d::Zero());
    const TranslationState x0 = translation(x);
    substeps = model.substeps_for(x, kStep);
    const Control u = Control::Zero();
    for (int s = 0; s < steps; ++s) {
      State next;
      ASSERT_TRUE(model.propagate(x, u, kStep, next));
      x = next;
    }
    const TranslationState ref = kHcw400.transition(steps * kStep) * x0;
    const double er = (x.head<3>() - ref.head<3>()).norm() / ref.head<3>().norm();
    const double ev = (x.segment<3>(3) - ref.tail<3>()).norm() / ref.tail<3>().norm();
    worst_r = std::fmax(worst_r, er);
    worst_v = std::fmax(worst_v, ev);
  }
  std::printf("HCW free drift, one orbit (%d steps of %.0f s), %d RK4 sub-steps per step: worst "
              "relative error position %.2e, velocity %.2e\n",
              steps, kStep, substeps, worst_r, worst_v);
  EXPECT_LE(worst_r, 1e-9);
  EXPECT_LE(worst_v, 1e-9);
  // One sub-step per 5 s step (rotation cap off) still meets it: the translation error of RK4
  // on HCW is of order (n h)^4 n t / 120 ~ 5e-11 over an orbit at n h = 5.7e-3.
  sc::ModelOptions one;
  one.max_rotation_per_substep_rad = std::numeric_limits<double>::infinity();
  const HcwModel coarse(sc::SpacecraftParams{}, sc::NoObstacles{}, one, kHcw400);
  State x = make_state({-1200, 3000, 800}, {0.8, -1.1, 0.4}, sc::quat_identity(), {0, 0, 0});
  const TranslationState x0 = translation(x);
  ASSERT_EQ(coarse.substeps_for(x, kStep), 1);
  for (int s = 0; s < steps; ++s) x = coarse.step(x, Control::Zero(), kStep);
  const TranslationState ref = kHcw400.transition(steps * kStep) * x0;
  const double e1 = (translation(x) - ref).norm() / ref.norm();
  std::printf("  with exactly 1 sub-step per step: relative error %.2e\n", e1);
  EXPECT_LE(e1, 1e-9);
}

TEST(HcwModel, ConstantThrustAttitudeHeldMatchesForcedResponse) {
  std::mt19937_64 rng(3);
  const sc::SpacecraftParams p;  // isotropic J: an attitude at rest in T stays (zero torque)
  const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, kHcw400);
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Quat q = random_quat(rng);
    State x = make_state(random_vec(rng, -1000, 1000), random_vec(rng, -1, 1), q, Eigen::Vector3d::Zero());
    Control u = Control::Zero();
    u.head<3>() = random_vec(rng, -1, 1);
    const Eigen::Vector3d a_T = sc::rotate(q, u.head<3>()) / p.mass_kg;
    const TranslationState x0 = translation(x);
    const int steps = 240;  // 20 minutes
    for (int s = 0; s < steps; ++s) x = model.step(x, u, kStep);
    const TranslationState ref = cw::forced_response(kHcw400, x0, a_T, steps * kStep);
    const double e = (translation(x) - ref).norm() / ref.norm();
    worst = std::fmax(worst, e);
    EXPECT_LT(sc::attitude_angle_rad(x.segment<4>(sc::kQuat), q), 1e-12);
  }
  std::printf("HCW constant thrust, 20 min at 5 s steps: worst relative error %.2e\n", worst);
  EXPECT_LE(worst, 1e-9);
}

TEST(HcwModel, BodyAtRestInTheTargetFrameStaysThere) {
  const HcwModel::DynamicsType& dyn = kHcw400;
  const int steps = orbit_steps(dyn.mean_motion_radps);
  // Isotropic J (Table 2): zero torque holds it.
  {
    const sc::SpacecraftParams p;
    const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, dyn);
    const Quat q = sc::quat_from_euler_zyx_rad(0.3, -0.4, 1.1);
    State x = make_state({10, 20, 30}, {0, 0, 0}, q, {0, 0, 0});
    for (int s = 0; s < steps; ++s) x = model.step(x, Control::Zero(), kStep);
    EXPECT_LT(x.segment<3>(sc::kOmega).norm(), 1e-16);
    EXPECT_LT(sc::attitude_angle_rad(x.segment<4>(sc::kQuat), q), 1e-13);
  }
  // Anisotropic J: the body turns with T at omega_I = R^T c, so Euler's equation needs the
  // torque omega_I × J omega_I (constant in body axes while the attitude in T is constant).
  std::mt19937_64 rng(4);
  for (int k = 0; k < 5; ++k) {
    sc::SpacecraftParams p;
    p.inertia_kgm2 = random_inertia(rng);
    const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, dyn);
    const Quat q = random_quat(rng);
    const Eigen::Vector3d wi = sc::rotation_matrix(q).transpose() * dyn.frame_rate_T_radps();
    Control hold = Control::Zero();
    hold.tail<3>() = wi.cross(p.inertia_kgm2 * wi);
    EXPECT_GT(hold.tail<3>().norm(), 1e-7);  // a real torque (~1e-6 N m), not a no-op
    State held = make_state({0, 0, 0}, {0, 0, 0}, q, {0, 0, 0});
    State free = held;
    for (int s = 0; s < steps; ++s) {
      held = model.step(held, hold, kStep);
      free = model.step(free, Control::Zero(), kStep);
    }
    EXPECT_LT(held.segment<3>(sc::kOmega).norm(), 1e-15);
    EXPECT_LT(sc::attitude_angle_rad(held.segment<4>(sc::kQuat), q), 1e-12);
    // Without it the body does not stay at rest in T.
    EXPECT_GT(sc::attitude_angle_rad(free.segment<4>(sc::kQuat), q), 1e-3);
  }
}

TEST(HcwModel, TorqueFreeInertialAngularMomentumIsConserved) {
  std::mt19937_64 rng(5);
  const double n = kHcw400.mean_motion_radps;
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    sc::SpacecraftParams p;
    p.inertia_kgm2 = random_inertia(rng);
    const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, kHcw400);
    State x = make_state({0, 0, 0}, {0, 0, 0}, random_quat(rng), random_vec(rng, -0.05, 0.05));
    auto h_inertial = [&](const State& s, double t) {
      const Eigen::Matrix3d r = sc::rotation_matrix(s.segment<4>(sc::kQuat));
      const Eigen::Vector3d wi = s.segment<3>(sc::kOmega) + r.transpose() * kHcw400.frame_rate_T_radps();
      return Eigen::Vector3d(frame_to_inertial(n, t) * r * p.inertia_kgm2 * wi);
    };
    const Eigen::Vector3d h0 = h_inertial(x, 0.0);
    const int steps = orbit_steps(n);
    for (int s = 0; s < steps; ++s) x = model.step(x, Control::Zero(), kStep);
    const double e = (h_inertial(x, steps * kStep) - h0).norm() / h0.norm();
    worst = std::fmax(worst, e);
  }
  std::printf("HCW torque-free tumbling, one orbit at 5 s steps: worst relative drift of the "
              "inertial angular momentum %.2e\n",
              worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(HcwModel, GravityGradientTorqueMatchesHandComputation) {
  const double n = 1e-3, k = 3.0 * n * n;
  const sc::Hcw gg(n, true), off(n, false);
  const Eigen::Matrix3d j = Eigen::Vector3d(10.0, 20.0, 30.0).asDiagonal();
  const Eigen::Vector3d r(5, 6, 7);
  const double deg = kPi / 180.0;
  // 30 deg about z: r̂_B = (cos 30, -sin 30, 0); r̂ × J r̂ = (0, 0, r̂x r̂y (Jy - Jx)).
  {
    const Quat q = sc::quat_from_euler_zyx_rad(30 * deg, 0, 0);
    const double c = std::cos(30 * deg), s = std::sin(30 * deg);
    const Eigen::Vector3d hand(0, 0, k * c * (-s) * (20.0 - 10.0));
    EXPECT_LT((gg.natural_torque_Nm(r, q, j) - hand).norm(), 1e-20);
    EXPECT_EQ(off.natural_torque_Nm(r, q, j), Eigen::Vector3d::Zero());
  }
  // 20 deg about y: r̂_B = (cos 20, 0, sin 20); r̂ × J r̂ = (0, r̂z r̂x (Jx - Jz), 0).
  {
    const Quat q = sc::quat_from_euler_zyx_rad(0, 20 * deg, 0);
    const double c = std::cos(20 * deg), s = std::sin(20 * deg);
    const Eigen::Vector3d hand(0, k * s * c * (10.0 - 30.0), 0);
    EXPECT_LT((gg.natural_torque_Nm(r, q, j) - hand).norm(), 1e-20);
  }
  // Zero for an isotropic body and for a principal axis along the radial direction.
  EXPECT_LT(gg.natural_torque_Nm(r, sc::quat_from_euler_zyx_rad(0.3, 0.2, 0.1), 16.67 * Eigen::Matrix3d::Identity()).norm(), 1e-20);
  EXPECT_EQ(gg.natural_torque_Nm(r, sc::quat_identity(), j), Eigen::Vector3d::Zero());
  // In the model: the minimum axis radial and the maximum axis along the orbit normal is the
  // gravity-gradient equilibrium (rest in T, no control) ...
  sc::SpacecraftParams p;
  p.inertia_kgm2 = j;
  const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, gg);
  State x = make_state({0, 0, 0}, {0, 0, 0}, sc::quat_identity(), {0, 0, 0});
  for (int s = 0; s < 1000; ++s) x = model.step(x, Control::Zero(), kStep);
  EXPECT_LT(sc::attitude_angle_rad(x.segment<4>(sc::kQuat), sc::quat_identity()), 1e-12);
  // ... and the model applies the torque: from a tilted attitude the rate starts as J⁻¹ tau_gg.
  const Quat q = sc::quat_from_euler_zyx_rad(30 * deg, 0, 0);
  const State x0 = make_state({0, 0, 0}, {0, 0, 0}, q, {0, 0, 0});
  const Eigen::Vector3d wi = sc::rotation_matrix(q).transpose() * gg.frame_rate_T_radps();
  const Eigen::Vector3d expected =
      j.inverse() * (gg.natural_torque_Nm(x0.head<3>(), q, j) - wi.cross(j * wi));
  EXPECT_LT((model.derivative(x0, Control::Zero()).segment<3>(sc::kOmega) - expected).norm(), 1e-22);
}

TEST(HcwModel, TwoImpulseTransferFlownThroughTheModelLands) {
  std::mt19937_64 rng(6);
  const sc::SpacecraftParams p;
  const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, kHcw400);
  double worst = 0.0;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d r0 = random_vec(rng, -1000, 1000), v0 = random_vec(rng, -0.2, 0.2);
    const Eigen::Vector3d rf = random_vec(rng, -20, 20), vf = Eigen::Vector3d::Zero();
    const int steps = 200 + 30 * k;  // 1000 s to 2350 s: n T from 1.1 to 2.7 rad, none singular
    const double T = steps * kStep;
    const cw::TwoImpulse tr = cw::two_impulse(kHcw400, r0, v0, rf, vf, T);
    ASSERT_EQ(tr.status, cw::TransferStatus::Ok) << T;
    // Impulses as velocity jumps, drift through the model.
    State x = make_state(r0, v0 + tr.dv1_mps, sc::quat_identity(), {0, 0, 0});
    for (int s = 0; s < steps; ++s) x = model.step(x, Control::Zero(), kStep);
    x.segment<3>(sc::kVel) += tr.dv2_mps;
    const double e = (x.head<3>() - rf).norm() / r0.norm();
    worst = std::fmax(worst, e);
    EXPECT_LT(e, 1e-9);
    EXPECT_LT((x.segment<3>(sc::kVel) - vf).norm() / v0.norm(), 1e-9);
  }
  std::printf("two-impulse through the HCW model (impulses as velocity jumps, drift at 5 s "
              "steps): worst landing error %.2e (relative to |r0|)\n",
              worst);
}

TEST(HcwModel, MinimumEnergyZohControlFlownThroughTheModelLands) {
  std::mt19937_64 rng(7);
  const sc::SpacecraftParams p;
  const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, kHcw400);
  std::vector<Eigen::Vector3d> a(400);
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < 10; ++k) {
    TranslationState x0, xf;
    x0 << random_vec(rng, -1000, 1000), random_vec(rng, -0.3, 0.3);
    xf << random_vec(rng, -10, 10), Eigen::Vector3d::Zero();
    const int N = 100 + 30 * k;
    const double T = N * kStep;
    const cw::MinEnergy me = cw::min_energy_controls(kHcw400, x0, xf, T, N, a.data(), 400);
    ASSERT_EQ(me.status, cw::MinEnergyStatus::Ok);
    peak = std::fmax(peak, me.peak_accel_mps2);
    State x = make_state(x0.head<3>(), x0.tail<3>(), sc::quat_identity(), {0, 0, 0});
    for (int i = 0; i < N; ++i) {
      Control u = Control::Zero();
      u.head<3>() = p.mass_kg * a[i];  // body axes = T axes at the identity attitude
      x = model.step(x, u, me.segment_s);
    }
    const double e = (translation(x) - xf).norm() / x0.norm();
    worst = std::fmax(worst, e);
    EXPECT_LT(e, 1e-9);
  }
  std::printf("min-energy ZOH control through the HCW model: worst landing error %.2e "
              "(relative to |x0|), peak acceleration %.4f m/s^2\n",
              worst, peak);
}

TEST(HcwModel, FreeSpacePlanReplayedInOrbitMissesTheGoal) {
  // The paper's start, a plan made with the library defaults in free space (the paper's model),
  // then the same controls flown under HCW at 400 km.
  sc::RendezvousPlanner<> planner;
  const sc::GoalRegion goal = sc::paper_goal();
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, goal, sc::NoObstacles{}, sc::RendezvousSettings{}),
            sbmpo::Status::Ok);
  const auto& plan = planner.plan(sc::paper_start_state());
  ASSERT_TRUE(plan.solved());
  const HcwModel orbit(sc::SpacecraftParams{}, sc::NoObstacles{}, sc::RendezvousSettings{}.model, kHcw400);
  State x = plan.states.front();
  for (std::size_t i = 0; i < plan.controls.size(); ++i) {
    State next;
    ASSERT_TRUE(orbit.propagate(x, plan.controls[i], plan.times_s[i + 1] - plan.times_s[i], next));
    x = next;
  }
  const sc::GoalErrors free_end = goal.errors(plan.states.back());
  const sc::GoalErrors orbit_end = goal.errors(x);
  std::printf("free-space plan (%.1f s, %zu edges) flown under HCW at 400 km (n = %.4e rad/s): "
              "miss %.2f m, velocity error %.4f m/s (free space: %.3f m, %.4f m/s)\n",
              plan.times_s.back(), plan.controls.size(), kHcw400.mean_motion_radps,
              orbit_end.position_m, orbit_end.velocity_mps, free_end.position_m, free_end.velocity_mps);
  EXPECT_GT(orbit_end.position_m, 10.0);
}
