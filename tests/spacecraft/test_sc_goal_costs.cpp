// Tests of goal.hpp (GoalRegion::contains / errors) and costs.hpp (elapsed time, path length,
// delta-v).

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;

namespace {

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

sc::GoalRegion random_goal(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sc::GoalRegion g;
  g.position_m = 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  g.velocity_mps = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  g.attitude = random_quat(rng);
  g.angular_velocity_radps = 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  g.tolerance.position_m = 0.5;
  g.tolerance.velocity_mps = 0.02;
  g.tolerance.attitude_rad = 0.1;
  g.tolerance.angular_velocity_radps = 0.005;
  return g;
}

}  // namespace

TEST(ScGoal, DefaultsAreThePaperGoal) {
  const sc::GoalRegion g;
  const State s = g.state();
  EXPECT_EQ(s.head<6>().norm(), 0.0);
  EXPECT_EQ(s[sc::kQuat], 1.0);
  EXPECT_EQ(s.tail<3>().norm(), 0.0);
  EXPECT_TRUE(g.contains(s));
  const sc::GoalRegion back = sc::GoalRegion::from_state(s);
  EXPECT_EQ(back.state(), s);
}

TEST(ScGoal, ErrorsOfKnownOffsets) {
  std::mt19937_64 rng(301);
  for (int i = 0; i < 100; ++i) {
    const sc::GoalRegion g = random_goal(rng);
    State x = g.state();
    const sc::GoalErrors zero = sc::errors(g, x);
    EXPECT_EQ(zero.position_m, 0.0);
    EXPECT_EQ(zero.velocity_mps, 0.0);
    EXPECT_LT(zero.attitude_rad, 1e-7);  // atan2 of a rounding-level vector part
    EXPECT_EQ(zero.angular_velocity_radps, 0.0);

    const double dp = 0.3, dv = 0.01, da = 0.07, dw = 0.002;
    x.segment<3>(sc::kPos) += dp * random_unit(rng);
    x.segment<3>(sc::kVel) += dv * random_unit(rng);
    x.segment<4>(sc::kQuat) =
        sc::quat_multiply(g.attitude, sc::quat_from_rotation_vector_rad(da * random_unit(rng)));
    x.segment<3>(sc::kOmega) += dw * random_unit(rng);
    const sc::GoalErrors e = g.errors(x);
    EXPECT_NEAR(e.position_m, dp, 1e-12);
    EXPECT_NEAR(e.velocity_mps, dv, 1e-12);
    EXPECT_NEAR(e.attitude_rad, da, 1e-12);
    EXPECT_NEAR(e.angular_velocity_radps, dw, 1e-12);
    EXPECT_TRUE(g.contains(x));
    // q and -q are the same attitude.
    State flipped = x;
    flipped.segment<4>(sc::kQuat) *= -1.0;
    EXPECT_NEAR(g.errors(flipped).attitude_rad, da, 1e-12);
    EXPECT_TRUE(g.contains(flipped));
  }
}

TEST(ScGoal, EachToleranceIsEnforced) {
  std::mt19937_64 rng(302);
  for (int i = 0; i < 100; ++i) {
    const sc::GoalRegion g = random_goal(rng);
    const auto& t = g.tolerance;
    const double in = 0.99, out = 1.01;
    for (int which = 0; which < 4; ++which) {
      for (double f : {in, out}) {
        State x = g.state();
        const Eigen::Vector3d dir = random_unit(rng);
        switch (which) {
          case 0: x.segment<3>(sc::kPos) += f * t.position_m * dir; break;
          case 1: x.segment<3>(sc::kVel) += f * t.velocity_mps * dir; break;
          case 2:
            x.segment<4>(sc::kQuat) = sc::quat_multiply(
                g.attitude, sc::quat_from_rotation_vector_rad(f * t.attitude_rad * dir));
            break;
          default: x.segment<3>(sc::kOmega) += f * t.angular_velocity_radps * dir; break;
        }
        EXPECT_EQ(g.contains(x), f < 1.0) << "error " << which << " factor " << f;
      }
    }
  }
  sc::GoalRegion g;
  State nan_state = g.state();
  nan_state[0] = std::nan("");
  EXPECT_FALSE(g.contains(nan_state));
}

TEST(ScCosts, ElapsedTimeAndDeltaV) {
  const State a = State::Zero(), b = State::Ones();
  Control u;
  u << 0.5, -1.0, 0.25, 0.05, 0.05, 0.05;  // torque must not count
  EXPECT_DOUBLE_EQ(sc::ElapsedTimeCost{}(a, u, b, 2.5), 2.5);
  EXPECT_DOUBLE_EQ(sc::DeltaVCost(100.0)(a, u, b, 2.0), 1.75 * 2.0 / 100.0);
  EXPECT_DOUBLE_EQ(sc::DeltaVCost(100.0, sc::DeltaVCost::Norm::L2)(a, u, b, 2.0),
                   std::sqrt(0.25 + 1.0 + 0.0625) * 2.0 / 100.0);
  EXPECT_EQ(sc::DeltaVCost(100.0)(a, Control::Zero(), b, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(sc::DeltaVL1Cost(100.0)(a, u, b, 2.0), sc::DeltaVCost(100.0)(a, u, b, 2.0));
  EXPECT_DOUBLE_EQ(sc::DeltaVL2Cost(100.0)(a, u, b, 2.0),
                   sc::DeltaVCost(100.0, sc::DeltaVNorm::L2)(a, u, b, 2.0));
}

TEST(ScCosts, PathLengthChordAndHermite) {
  // Constant body thrust at a fixed attitude: the edge is a parabola, and the Hermite curve
  // through its end states is that parabola. Chord <= Hermite polyline <= arc, and the polyline
  // converges to the arc.
  std::mt19937_64 rng(303);
  const sc::SpacecraftModel<> model;
  for (int i = 0; i < 50; ++i) {
    State x0 = State::Zero();
    x0.segment<3>(sc::kVel) = 0.3 * random_unit(rng);
    x0.segment<4>(sc::kQuat) = random_quat(rng);
    Control u = Control::Zero();
    u.head<3>() = random_unit(rng);  // |u| = 1 N fits the box
    const double dt = 40.0;          // long enough for the velocity to turn
    const State x1 = model.step(x0, u, dt, 1);
    double arc = 0.0;
    State s = x0;
    for (int k = 0; k < 4096; ++k) {  // nested with the 64-segment polyline
      const State n = model.step(s, u, dt / 4096, 1);
      arc += (n.head<3>() - s.head<3>()).norm();
      s = n;
    }
    const double chord = sc::PathLengthCost::chord()(x0, u, x1, dt);
    const double h8 = sc::PathLengthCost(8)(x0, u, x1, dt);
    const double h64 = sc::PathLengthCost(64)(x0, u, x1, dt);
    const double exact = sc::PathLengthCost{}(x0, u, x1, dt);  // default: Arc
    EXPECT_DOUBLE_EQ(chord, (x1.head<3>() - x0.head<3>()).norm());
    EXPECT_LE(chord, h8 * (1.0 + 1e-12));
    EXPECT_LE(h8, h64 * (1.0 + 1e-12));
    EXPECT_LE(h64, arc * (1.0 + 1e-9));
    EXPECT_NEAR(h64, arc, 1e-3 * arc);
    // The closed-form arc is the arc (the 4096-segment polyline is below it by ~1e-7).
    EXPECT_LE(arc, exact * (1.0 + 1e-12));
    EXPECT_NEAR(exact, arc, 1e-6 * arc);
  }
  EXPECT_EQ(sc::PathLengthCost(0).segments(), 1);
  EXPECT_EQ(sc::PathLengthCost(0).mode(), sc::PathLengthCost::Mode::Chord);
  EXPECT_EQ(sc::PathLengthCost{}.mode(), sc::PathLengthCost::Mode::Arc);
  EXPECT_EQ(sc::PathLengthCost(8).mode(), sc::PathLengthCost::Mode::Polyline);
}

TEST(ScCosts, ArcLengthClosedFormInEveryRegime) {
  // Against composite Gauss-Legendre on |v0 + a t| split at the time of least speed and graded
  // towards it (the integrand is smooth on each side), in long double.
  auto reference = [](const Eigen::Vector3d& v0, const Eigen::Vector3d& a, double h) {
    const double a2 = a.squaredNorm();
    const double ts = a2 > 0.0 ? -v0.dot(a) / a2 : -1.0;
    const long double gx[5] = {-0.9061798459386640L, -0.5384693101056831L, 0.0L,
                               0.5384693101056831L, 0.9061798459386640L};
    const long double gw[5] = {0.2369268850561891L, 0.4786286704993665L, 0.5688888888888889L,
                               0.4786286704993665L, 0.2369268850561891L};
    auto panel = [&](long double a0, long double a1) {
      long double sum = 0.0L;
      for (int i = 0; i < 5; ++i) {
        const long double t = 0.5L * (a0 + a1) + 0.5L * (a1 - a0) * gx[i];
        long double q = 0.0L;
        for (int j = 0; j < 3; ++j) {
          const long double c = static_cast<long double>(v0[j]) + static_cast<long double>(a[j]) * t;
          q += c * c;
        }
        sum += 0.5L * (a1 - a0) * gw[i] * std::sqrt(q);
      }
      return sum;
    };
    // Panels graded geometrically towards the end `kink` (the time of least speed, where the
    // integrand bends on the scale p / A), 40 uniform panels per octave.
    auto piece = [&](long double lo, long double hi, bool kink_at_lo) {
      long double sum = 0.0L;
      for (int j = 0; j < 70; ++j) {
        const long double f0 = std::ldexp(1.0L, -j - 1), f1 = std::ldexp(1.0L, -j);
        for (int k = 0; k < 40; ++k) {
          const long double g0 = f0 + (f1 - f0) * k / 40, g1 = f0 + (f1 - f0) * (k + 1) / 40;
          sum += kink_at_lo ? panel(lo + (hi - lo) * g0, lo + (hi - lo) * g1)
                            : panel(hi - (hi - lo) * g1, hi - (hi - lo) * g0);
        }
      }
      return sum;
    };
    if (ts > 0.0 && ts < h) return static_cast<double>(piece(0.0L, ts, false) + piece(ts, h, true));
    if (ts >= h) return static_cast<double>(piece(0.0L, h, false));
    return static_cast<double>(piece(0.0L, h, true));
  };
  std::mt19937_64 rng(304);
  std::normal_distribution<double> n01(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d v0(n01(rng), n01(rng), n01(rng)), a(n01(rng), n01(rng), n01(rng));
    a *= 0.02;
    const double h = 5.0 * std::exp(2.0 * n01(rng));
    switch (i % 5) {
      case 1: v0 = -a * (0.5 * h) + 1e-6 * v0; break;  // nearly through zero mid-step
      case 2: v0 = -a * (0.3 * h); break;               // exactly through zero
      case 3: a *= 1e-9; break;                         // almost no acceleration
      case 4: v0 *= 1e-9; break;                        // starts almost at rest
      default: break;
    }
    const double ref = reference(v0, a, h);
    const double got = sc::constant_acceleration_arc_length_m(v0, a, h);
    const double e = std::fabs(got - ref) / ref;
    worst = std::fmax(worst, e);
    EXPECT_LT(e, 1e-12) << "case " << i % 5;
  }
  EXPECT_EQ(sc::constant_acceleration_arc_length_m(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 3.0), 0.0);
  EXPECT_DOUBLE_EQ(sc::constant_acceleration_arc_length_m(Eigen::Vector3d(3, 4, 0), Eigen::Vector3d::Zero(), 2.0), 10.0);
  // Straight braking from 1 m/s at 0.1 m/s² over 20 s: out 5 m and back 5 m.
  EXPECT_NEAR(sc::constant_acceleration_arc_length_m(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.1, 0, 0), 20.0), 10.0, 1e-14);
  std::printf("closed-form arc length vs quadrature: worst relative error %.2e\n", worst);
}
