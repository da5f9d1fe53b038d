// Tests of attitude.hpp, params.hpp and model.hpp: quaternion algebra against Eigen's own
// implementation, the 6-DOF model against closed-form motions and conservation laws, and the
// order of convergence of the integration.

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <limits>

#include "sbmpo/concepts.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/params.hpp"

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;

namespace {

constexpr double kPi = 3.14159265358979323846;

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Eigen::Vector3d random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

Eigen::Quaterniond to_eigen(const Quat& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

// A physical, non-diagonal inertia: R diag(l) R^T with random R and moments meeting the triangle
// inequality.
Eigen::Matrix3d random_inertia(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(10.0, 18.0);  // 10 + 10 > 18: physical
  const Eigen::Matrix3d r = sc::rotation_matrix(random_quat(rng));
  const Eigen::Vector3d l(u(rng), u(rng), u(rng));
  return r * l.asDiagonal() * r.transpose();
}

State make_state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Quat& q,
                 const Eigen::Vector3d& w) {
  State x;
  x << r, v, q, w;
  return x;
}

struct RejectAll {
  bool state_valid(const State&) const noexcept { return false; }
  bool edge_valid(const State&, const State&, double) const noexcept { return false; }
};

// A checker that rejects edges ending with x > 0 and records nothing else.
struct HalfSpace {
  bool state_valid(const State& x) const noexcept { return x[0] <= 0.0; }
  bool edge_valid(const State&, const State& to, double) const noexcept { return to[0] <= 0.0; }
};

}  // namespace

// ---- attitude.hpp ------------------------------------------------------------------------------

TEST(ScAttitude, ProductAndRotationMatchEigen) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200; ++i) {
    const Quat a = random_quat(rng), b = random_quat(rng);
    const Quat ab = sc::quat_multiply(a, b);
    const Eigen::Quaterniond e = to_eigen(a) * to_eigen(b);
    EXPECT_NEAR(ab[0], e.w(), 1e-14);
    EXPECT_NEAR(ab[1], e.x(), 1e-14);
    EXPECT_NEAR(ab[2], e.y(), 1e-14);
    EXPECT_NEAR(ab[3], e.z(), 1e-14);
    EXPECT_LT((sc::rotation_matrix(a) - to_eigen(a).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((sc::rotation_matrix(ab) - sc::rotation_matrix(a) * sc::rotation_matrix(b)).norm(),
              1e-14);
    const Eigen::Vector3d v = random_vec(rng, -3, 3);
    EXPECT_LT((sc::rotate(a, v) - sc::rotation_matrix(a) * v).norm(), 1e-14);
    EXPECT_LT((sc::quat_multiply(a, sc::quat_conjugate(a)) - sc::quat_identity()).norm(), 1e-15);
  }
}

TEST(ScAttitude, EulerZyxRoundTripAndMatrix) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> ang(-kPi + 1e-3, kPi - 1e-3);
  std::uniform_real_distribution<double> pit(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 500; ++i) {
    const double yaw = ang(rng), pitch = pit(rng), roll = ang(rng);
    const Quat q = sc::quat_from_euler_zyx_rad(yaw, pitch, roll);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    // Independent construction: R = Rz(yaw) Ry(pitch) Rx(roll).
    const Eigen::Matrix3d ref =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_LT((sc::rotation_matrix(q) - ref).norm(), 1e-14);
    const Eigen::Vector3d back = sc::euler_zyx_rad_from_quat(q);
    EXPECT_NEAR(back[0], yaw, 1e-9);
    EXPECT_NEAR(back[1], pitch, 1e-9);
    EXPECT_NEAR(back[2], roll, 1e-9);
    // -q is the same attitude and must give the same angles.
    const Eigen::Vector3d back2 = sc::euler_zyx_rad_from_quat(-q);
    EXPECT_LT((back2 - back).norm(), 1e-9);
  }
  // The paper's start attitude: yaw -45 deg, pitch -25 deg, roll 0. The body x axis points along
  // (cos p cos y, cos p sin y, -sin p) in the target frame.
  const double y = -45.0 * kPi / 180.0, p = -25.0 * kPi / 180.0;
  const Quat q0 = sc::quat_from_euler_zyx_rad(y, p, 0.0);
  const Eigen::Vector3d bx = sc::rotate(q0, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(bx[0], std::cos(p) * std::cos(y), 1e-15);
  EXPECT_NEAR(bx[1], std::cos(p) * std::sin(y), 1e-15);
  EXPECT_NEAR(bx[2], -std::sin(p), 1e-15);
}

TEST(ScAttitude, LogExpAndAngle) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d phi = random_vec(rng, -1.8, 1.8);
    if (phi.norm() >= kPi) phi *= 3.0 / phi.norm();
    const Quat q = sc::quat_from_rotation_vector_rad(phi);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((sc::rotation_vector_rad(q) - phi).norm(), 1e-12);
    EXPECT_LT((sc::rotation_vector_rad(-q) - phi).norm(), 1e-12);
    const Eigen::AngleAxisd aa(to_eigen(q));
    EXPECT_NEAR(aa.angle(), phi.norm(), 1e-12);
    // Error and angle between two random attitudes.
    const Quat a = random_quat(rng), b = random_quat(rng);
    const Eigen::Vector3d err = sc::attitude_error_rad(a, b);
    EXPECT_NEAR(err.norm(), sc::attitude_angle_rad(a, b), 1e-12);
    EXPECT_NEAR(sc::attitude_angle_rad(a, b), to_eigen(a).angularDistance(to_eigen(b)), 1e-12);
    // a = b ⊗ exp(err)
    const Quat rebuilt = sc::quat_multiply(b, sc::quat_from_rotation_vector_rad(err));
    EXPECT_LT(std::fmin((rebuilt - a).norm(), (rebuilt + a).norm()), 1e-12);
  }
  // Tiny angles use the series branches.
  const Eigen::Vector3d tiny(1e-10, -2e-10, 3e-11);
  EXPECT_LT((sc::rotation_vector_rad(sc::quat_from_rotation_vector_rad(tiny)) - tiny).norm(), 1e-20);
  EXPECT_EQ(sc::attitude_angle_rad(sc::quat_identity(), sc::quat_identity()), 0.0);
}

// ---- params.hpp --------------------------------------------------------------------------------

TEST(ScParams, Table2DefaultsAndValidate) {
  sc::SpacecraftParams p;
  EXPECT_EQ(p.validate(), nullptr);
  EXPECT_DOUBLE_EQ(p.mass_kg, 100.0);
  EXPECT_DOUBLE_EQ(p.inertia_kgm2(1, 1), 16.67);
  EXPECT_DOUBLE_EQ(p.inertia_kgm2(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(p.max_thrust_N[2], 1.0);
  EXPECT_DOUBLE_EQ(p.max_torque_Nm[0], 0.055);
  EXPECT_DOUBLE_EQ(p.size_m[0], 1.0);

  auto bad = [](auto edit) {
    sc::SpacecraftParams q;
    edit(q);
    const char* e = q.validate();
    return e == nullptr ? std::string("null") : std::string(e);
  };
  EXPECT_EQ(bad([](auto& q) { q.mass_kg = 0.0; }), "mass_kg");
  EXPECT_EQ(bad([](auto& q) { q.mass_kg = std::nan(""); }), "mass_kg");
  EXPECT_EQ(bad([](auto& q) { q.inertia_kgm2(0, 1) = 1.0; }), "inertia_kgm2");  // asymmetric
  EXPECT_EQ(bad([](auto& q) { q.inertia_kgm2(2, 2) = -1.0; }), "inertia_kgm2");
  EXPECT_EQ(bad([](auto& q) { q.inertia_kgm2.diagonal() << 1.0, 1.0, 3.0; }), "inertia_kgm2");
  EXPECT_EQ(bad([](auto& q) { q.size_m[1] = 0.0; }), "size_m");
  EXPECT_EQ(bad([](auto& q) { q.max_thrust_N[0] = -1.0; }), "max_thrust_N");
  EXPECT_EQ(bad([](auto& q) { q.max_torque_Nm[2] = 0.0; }), "max_torque_Nm");
  std::mt19937_64 rng(14);
  EXPECT_EQ(bad([&](auto& q) { q.inertia_kgm2 = random_inertia(rng); }), "null");
}

// ---- model.hpp ---------------------------------------------------------------------------------

TEST(ScModel, MeetsPlannerInterfaces) {
  using M = sc::SpacecraftModel<>;
  static_assert(sbmpo::check_interfaces<State, Control, M, sc::MinTimeHeuristic, sc::GoalRegion,
                                        sc::ElapsedTimeCost, sbmpo::UniformBoxSampler<Control>>::value);
  static_assert(sbmpo::check_interfaces<State, Control, sc::SpacecraftModel<HalfSpace>,
                                        sc::MinDistanceHeuristic, sc::GoalRegion,
                                        sc::PathLengthCost, sbmpo::HaltonSampler<Control>>::value);
  static_assert(noexcept(std::declval<const M&>().propagate(std::declval<const State&>(),
                                                            std::declval<const Control&>(), 1.0,
                                                            std::declval<State&>())));
  SUCCEED();
}

TEST(ScModel, PropagateGuardsAndChecker) {
  const State x0 = make_state(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0.5, 0, 0),
                              sc::quat_identity(), Eigen::Vector3d::Zero());
  Control u = Control::Zero();
  State next;

  const sc::SpacecraftModel<> free_model;
  EXPECT_TRUE(free_model.is_valid(x0));
  EXPECT_TRUE(free_model.propagate(x0, u, 1.0, next));
  EXPECT_NEAR(next[0], -0.5, 1e-15);

  const sc::SpacecraftModel<RejectAll> reject;
  EXPECT_FALSE(reject.is_valid(x0));
  EXPECT_FALSE(reject.propagate(x0, u, 1.0, next));

  const sc::SpacecraftModel<HalfSpace> half(sc::SpacecraftParams{}, HalfSpace{});
  EXPECT_TRUE(half.propagate(x0, u, 1.0, next));   // ends at x = -0.5
  EXPECT_FALSE(half.propagate(x0, u, 3.0, next));  // ends at x = +0.5

  // Non-finite guard.
  u[0] = std::nan("");
  EXPECT_FALSE(free_model.propagate(x0, u, 1.0, next));
  sc::ModelOptions no_guard;
  no_guard.check_finite = false;
  EXPECT_TRUE(sc::SpacecraftModel<>(sc::SpacecraftParams{}, sc::NoObstacles{}, no_guard)
                  .propagate(x0, u, 1.0, next));

  // Start-state checks: non-unit quaternion, non-finite entry.
  State bad = x0;
  bad[sc::kQuat] = 1.1;
  EXPECT_FALSE(free_model.is_valid(bad));
  bad = x0;
  bad[12] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(free_model.is_valid(bad));

  // Invalid params make the model refuse everything.
  sc::SpacecraftParams p;
  p.mass_kg = -1.0;
  const sc::SpacecraftModel<> broken(p);
  EXPECT_STREQ(broken.params_error(), "mass_kg");
  EXPECT_FALSE(broken.is_valid(x0));
  EXPECT_FALSE(broken.propagate(x0, Control::Zero(), 1.0, next));
}

TEST(ScModel, QuaternionStaysUnit) {
  std::mt19937_64 rng(21);
  sc::SpacecraftParams p;
  p.inertia_kgm2 = random_inertia(rng);
  sc::ModelOptions fast;  // rates up to 1.4 rad/s: beyond the default rate limit
  fast.max_angular_rate_radps = std::numeric_limits<double>::infinity();
  const sc::SpacecraftModel<> model(p, sc::NoObstacles{}, fast);
  State x = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), random_quat(rng),
                       random_vec(rng, -0.8, 0.8));
  std::uniform_real_distribution<double> uu(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    Control u;
    for (int i = 0; i < 6; ++i) u[i] = uu(rng) * (i < 3 ? 1.0 : 0.055);
    State next;
    ASSERT_TRUE(model.propagate(x, u, 0.5, next));
    x = next;
    worst = std::fmax(worst, std::fabs(x.segment<4>(sc::kQuat).norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(ScModel, PureTorqueSpinAboutPrincipalAxis) {
  std::mt19937_64 rng(22);
  for (int trial = 0; trial < 5; ++trial) {
    sc::SpacecraftParams p;
    p.inertia_kgm2 = random_inertia(rng);
    const sc::SpacecraftModel<> model(p);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia_kgm2);
    const int k = trial % 3;
    const Eigen::Vector3d axis = eig.eigenvectors().col(k);
    const double lambda = eig.eigenvalues()[k];
    const double tau = 0.04;
    const Quat q0 = random_quat(rng);
    State x = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), q0,
                         Eigen::Vector3d::Zero());
    Control u = Control::Zero();
    u.segment<3>(sc::kTorque) = tau * axis;
    const double dt = 1.0;
    for (int s = 1; s <= 60; ++s) {
      x = model.step(x, u, dt, 10);
      const double t = s * dt;
      const double angle = 0.5 * tau / lambda * t * t;
      const Quat expect = sc::quat_multiply(q0, sc::quat_from_rotation_vector_rad(angle * axis));
      EXPECT_LT(sc::attitude_angle_rad(x.segment<4>(sc::kQuat), expect), 1e-9) << "t=" << t;
      EXPECT_LT((x.segment<3>(sc::kOmega) - (tau / lambda * t) * axis).norm(), 1e-12);
    }
    EXPECT_LT(x.head<6>().norm(), 1e-15);  // no translation from pure torque
  }
}

TEST(ScModel, ConstantBodyThrustFixedAttitudeIsParabola) {
  std::mt19937_64 rng(23);
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  for (int trial = 0; trial < 20; ++trial) {
    const Quat q = random_quat(rng);
    const Eigen::Vector3d r0 = random_vec(rng, -50, 50), v0 = random_vec(rng, -0.3, 0.3);
    const Eigen::Vector3d thrust = random_vec(rng, -1, 1);
    Control u = Control::Zero();
    u.head<3>() = thrust;
    State x = make_state(r0, v0, q, Eigen::Vector3d::Zero());
    const Eigen::Vector3d a = sc::rotation_matrix(q) * thrust / p.mass_kg;
    for (int s = 1; s <= 30; ++s) {
      State next;
      ASSERT_TRUE(model.propagate(x, u, 2.0, next));
      x = next;
    }
    const double t = 60.0;
    EXPECT_LT((x.segment<3>(sc::kPos) - (r0 + v0 * t + 0.5 * a * t * t)).norm(), 1e-10);
    EXPECT_LT((x.segment<3>(sc::kVel) - (v0 + a * t)).norm(), 1e-12);
    EXPECT_LT(sc::attitude_angle_rad(x.segment<4>(sc::kQuat), q), 1e-15);
  }
}

TEST(ScModel, TorqueFreeConservesMomentumAndEnergy) {
  std::mt19937_64 rng(24);
  for (int trial = 0; trial < 4; ++trial) {
    sc::SpacecraftParams p;
    p.inertia_kgm2 = random_inertia(rng);
    const sc::SpacecraftModel<> model(p);
    const Eigen::Matrix3d& jm = p.inertia_kgm2;
    State x = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), random_quat(rng),
                         random_vec(rng, -0.5, 0.5));
    auto momentum = [&](const State& s) {
      return Eigen::Vector3d(sc::rotation_matrix(s.segment<4>(sc::kQuat)) * jm *
                             s.segment<3>(sc::kOmega));
    };
    auto energy = [&](const State& s) {
      const Eigen::Vector3d w = s.segment<3>(sc::kOmega);
      return 0.5 * w.dot(jm * w);
    };
    const Eigen::Vector3d h0 = momentum(x);
    const double e0 = energy(x);
    const Control u = Control::Zero();
    for (int s = 0; s < 400; ++s) x = model.step(x, u, 0.25, 1);  // 100 s, |w| dt <~ 0.2
    EXPECT_LT((momentum(x) - h0).norm() / h0.norm(), 1e-7);
    EXPECT_LT(std::fabs(energy(x) - e0) / e0, 1e-7);
    // The rate actually changed (non-trivial tumbling), so the test exercises ω × Jω.
    EXPECT_GT((x.segment<3>(sc::kOmega) - Eigen::Vector3d(0, 0, 0)).norm(), 0.0);
  }
}

TEST(ScModel, Rk4FourthOrderConvergenceOnFullModel) {
  std::mt19937_64 rng(25);
  sc::SpacecraftParams p;
  p.inertia_kgm2 = random_inertia(rng);
  const sc::SpacecraftModel<> model(p);
  const State x0 = make_state(Eigen::Vector3d(3, -2, 1), Eigen::Vector3d(0.1, 0.2, -0.1),
                              random_quat(rng), Eigen::Vector3d(0.3, -0.2, 0.4));
  Control u;
  u << 0.7, -0.4, 0.9, 0.05, -0.03, 0.04;
  const double T = 10.0;
  const State ref = model.step(x0, u, T, 4096);
  double err[4];
  const int ns[4] = {10, 20, 40, 80};
  for (int i = 0; i < 4; ++i) err[i] = (model.step(x0, u, T, ns[i]) - ref).norm();
  for (int i = 0; i + 1 < 4; ++i) {
    const double ratio = err[i] / err[i + 1];
    EXPECT_GT(ratio, 13.0) << "n=" << ns[i];
    EXPECT_LT(ratio, 19.0) << "n=" << ns[i];
  }
  std::printf("RK4 errors (n=10,20,40,80): %.3e %.3e %.3e %.3e\n", err[0], err[1], err[2], err[3]);
}

TEST(ScModel, SingleSubstepAccuracyForTable2Vehicle) {
  // The default of one RK4 sub-step per planning step, measured against 256 sub-steps, for the
  // paper's vehicle at full thrust and torque, after the rates a long manoeuvre can build up.
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  Control u;
  u << 1.0, -1.0, 1.0, 0.055, 0.055, -0.055;
  double worst_pos = 0.0, worst_att = 0.0;
  for (double w0 : {0.0, 0.05, 0.2}) {
    for (double dt : {1.0, 5.0}) {
      const State x = make_state(Eigen::Vector3d(-100, -80, -110), Eigen::Vector3d(0.2, 0.1, 0),
                                 sc::quat_from_euler_zyx_rad(-0.785, -0.436, 0.0),
                                 Eigen::Vector3d(w0, -w0, 0.5 * w0));
      const State a = model.step(x, u, dt, 1), b = model.step(x, u, dt, 256);
      const double ep = (a.head<3>() - b.head<3>()).norm();
      const double ea = sc::attitude_angle_rad(a.segment<4>(sc::kQuat), b.segment<4>(sc::kQuat));
      std::printf("w0=%.2f rad/s dt=%.0f s: 1-substep position err %.2e m, attitude err %.2e rad\n",
                  w0, dt, ep, ea);
      if (w0 <= 0.05 && dt <= 1.0) {
        worst_pos = std::fmax(worst_pos, ep);
        worst_att = std::fmax(worst_att, ea);
      }
    }
  }
  // Measured: 2.6e-8 m and 1.2e-8 rad per 1 s step at |w| ~ 0.05 rad/s.
  EXPECT_LT(worst_pos, 1e-7);
  EXPECT_LT(worst_att, 1e-7);
}

// The rate limit: an edge may not spin the body up beyond max_angular_rate_radps, but an edge
// that slows a faster body down is valid (a tumbling start can be recovered).
TEST(ScModel, RateLimitRejectsSpinUpButNotSpinDown) {
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);  // default limit 0.2 rad/s
  State x = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), sc::quat_identity(),
                       Eigen::Vector3d(0.199, 0.0, 0.0));
  Control spin_up = Control::Zero(), spin_down = Control::Zero();
  spin_up[sc::kTorque] = 0.055;
  spin_down[sc::kTorque] = -0.055;
  State next;
  EXPECT_FALSE(model.propagate(x, spin_up, 5.0, next));
  EXPECT_TRUE(model.propagate(x, spin_down, 5.0, next));
  x[sc::kOmega] = 0.5;  // tumbling faster than the limit
  EXPECT_TRUE(model.propagate(x, spin_down, 5.0, next));
  EXPECT_LT(next[sc::kOmega], 0.5);
  EXPECT_FALSE(model.propagate(x, spin_up, 5.0, next));
}

// Sub-steps follow the body rate: a fast spin is integrated with more RK4 sub-steps, and the
// result matches a converged integration far better than a single sub-step would.
TEST(ScModel, SubstepsFollowTheRate) {
  const sc::SpacecraftParams p;
  sc::ModelOptions o;
  o.max_angular_rate_radps = std::numeric_limits<double>::infinity();
  const sc::SpacecraftModel<> model(p, sc::NoObstacles{}, o);
  const State slow = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                sc::quat_identity(), Eigen::Vector3d(0.001, 0.0, 0.0));
  const State fast = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                sc::quat_identity(), Eigen::Vector3d(0.25, 0.0, 0.1));
  EXPECT_EQ(model.substeps_for(slow, 1.0), 1);
  EXPECT_GE(model.substeps_for(fast, 5.0), 13);  // 0.27 rad/s x 5 s / 0.1 rad
  Control u = Control::Zero();
  u[sc::kThrust] = 1.0;
  u[sc::kThrust + 1] = -1.0;
  const State adaptive = model.step(fast, u, 5.0);
  const State converged = model.step(fast, u, 5.0, 512);
  const State single = model.step(fast, u, 5.0, 1);
  const double e_adaptive = (adaptive.segment<3>(sc::kPos) - converged.segment<3>(sc::kPos)).norm();
  const double e_single = (single.segment<3>(sc::kPos) - converged.segment<3>(sc::kPos)).norm();
  EXPECT_LT(e_adaptive, 1e-7);
  EXPECT_LT(e_adaptive, 1e-3 * e_single);
}
