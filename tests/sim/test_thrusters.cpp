// The on-off thrusters (sim/thrusters.hpp): the pulse-width modulation's mean force over a period
// is the command, a centred pulse has the command's first moment (so in free space it lands where
// the throttle lands), the minimum impulse is accounted for (accumulated or dropped), saturation
// does not wind up, and the per-pulse noise has the sigma it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "pieces.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/sim/thrusters.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;
using sim_test::fire;
using sim_test::fly;

namespace {

sc::Control thrust(double x, double y, double z) {
  sc::Control u = sc::Control::Zero();
  u[0] = x;
  u[1] = y;
  u[2] = z;
  return u;
}

sim::ThrusterOptions pwm(double min_impulse_Ns, sim::PulseAlignment a = sim::PulseAlignment::Centred,
                         sim::BelowMinimum b = sim::BelowMinimum::Accumulate) {
  sim::ThrusterOptions o;
  o.min_impulse_Ns = min_impulse_Ns;
  o.alignment = a;
  o.below_minimum = b;
  return o;
}

//! First moment of the pieces' thrust about the period's middle, N s².
Eigen::Vector3d first_moment(const sim_test::Flown& p, double period_s) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  double t = 0.0;
  for (int i = 0; i < p.count; ++i) {
    const auto& q = p.piece[i];
    const double mid = t + 0.5 * q.duration_s - 0.5 * period_s;
    m += q.applied_body.head<3>() * q.duration_s * mid;
    t += q.duration_s;
  }
  return m;
}

}  // namespace

TEST(Thrusters, MeanForceIsTheCommandAboveTheMinimumImpulse) {
  sc::SpacecraftParams craft;
  craft.max_thrust_N = Eigen::Vector3d(1.0, 2.0, 0.5);
  for (auto align : {sim::PulseAlignment::Centred, sim::PulseAlignment::Leading}) {
    sim::ThrusterActuator act(pwm(0.01, align), craft, 7);
    const std::vector<sc::Control> commands = {thrust(0.3, -1.5, 0.05), thrust(-1.0, 2.0, -0.5), thrust(0.0, 0.011, 0.2),
                                               thrust(0.999, -0.0051, 0.49)};
    for (const sc::Control& u0 : commands) {
      sc::Control u = u0;
      u[3] = 0.01;  // a wheel torque passes through
      u[5] = -0.02;
      const double period = 2.0;
      const auto p = fire(act, u, period);
      ASSERT_GE(p.count, 1);
      EXPECT_LE(p.count, align == sim::PulseAlignment::Centred ? 7 : 4);
      EXPECT_NEAR(p.duration_s(), period, 1e-14);
      const sc::Control imp = p.impulse();
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(imp[k], u[k] * period, 1e-14) << k;
        for (int i = 0; i < p.count; ++i) {  // on-off: each piece is 0 or the full thrust
          const double f = p.piece[i].applied_body[k];
          EXPECT_TRUE(f == 0.0 || std::fabs(f) == craft.max_thrust_N[k]) << f;
          EXPECT_EQ(p.piece[i].applied_body[3], 0.01);
          EXPECT_EQ(p.piece[i].applied_body[5], -0.02);
        }
      }
      EXPECT_LT(act.carried_impulse_Ns().norm(), 1e-15);
      const Eigen::Vector3d m = first_moment(p, period);
      const bool saturated = (u.head<3>().cwiseAbs() - craft.max_thrust_N).maxCoeff() >= 0.0;
      if (align == sim::PulseAlignment::Centred) {
        EXPECT_LT(m.norm(), 1e-14);
      } else if (!saturated) {
        EXPECT_GT(m.cwiseAbs().maxCoeff(), 1e-3);  // leading pulses sit early
      }
    }
  }
}

// Free space is the double integrator, for which the first moment is all that matters: centred
// pulses end every period exactly where the throttle does, leading ones do not.
TEST(Thrusters, CentredPulsesLandWhereTheThrottleLandsInFreeSpace) {
  const sc::SpacecraftParams craft;
  const sc::ModelOptions mo;
  sc::ModelPlant<sc::FreeSpace> throttle(craft, mo, sc::FreeSpace{}), centred(craft, mo, sc::FreeSpace{}),
      leading(craft, mo, sc::FreeSpace{});
  sc::State x0 = sc::State::Zero();
  x0[sc::kQuat] = 1.0;
  throttle.reset(x0, 0.0);
  centred.reset(x0, 0.0);
  leading.reset(x0, 0.0);
  sim::ThrusterActuator c(pwm(0.01), craft), l(pwm(0.01, sim::PulseAlignment::Leading), craft);
  const double period = 1.0;
  double lead_err = 0.0;
  for (int k = 0; k < 50; ++k) {
    // Above the minimum impulse on every axis (below it the impulse is carried: the next test).
    const sc::Control u = thrust(0.3 + 0.2 * std::sin(0.1 * k), -0.7, 0.2 + 0.1 * std::cos(0.3 * k));
    throttle.advance(u, period);
    fly(centred, c, u, period);
    fly(leading, l, u, period);
    EXPECT_LT((centred.state() - throttle.state()).head<6>().norm(), 1e-12) << k;
    lead_err = std::max(lead_err, (leading.state() - throttle.state()).head<3>().norm());
  }
  EXPECT_GT(lead_err, 1e-4);
}

// Commands below the minimum impulse: accumulated, the cumulative impulse never falls behind the
// commanded one by a minimum impulse, and the deficit fires as soon as it reaches it; dropped,
// the impulse is lost.
TEST(Thrusters, MinimumImpulseAccounting) {
  const double imin = 0.01, period = 1.0;
  const sc::Control u = thrust(0.003, -0.0045, 0.0);  // 0.3 and 0.45 of a minimum impulse per period
  sim::ThrusterActuator acc(pwm(imin)), drop(pwm(imin, sim::PulseAlignment::Centred, sim::BelowMinimum::Drop));
  Eigen::Vector3d fired = Eigen::Vector3d::Zero(), dropped = Eigen::Vector3d::Zero();
  std::vector<int> x_fires;
  for (int k = 1; k <= 100; ++k) {
    const auto p = fire(acc, u, period);
    const Eigen::Vector3d i = p.impulse().head<3>();
    if (i[0] != 0.0) x_fires.push_back(k);
    fired += i;
    dropped += fire(drop, u, period).impulse().head<3>();
    const Eigen::Vector3d commanded = k * period * u.head<3>();
    // Fired plus carried is exactly what was commanded.
    EXPECT_LT((fired + acc.carried_impulse_Ns() - commanded).norm(), 1e-15) << k;
    EXPECT_LT(acc.carried_impulse_Ns().cwiseAbs().maxCoeff(), imin) << k;
  }
  // x asks 0.3 of a bit per period: it fires at periods 4 (1.2 bits), 8, 12, ...
  ASSERT_GE(x_fires.size(), 3u);
  EXPECT_EQ(x_fires[0], 4);
  EXPECT_EQ(x_fires[1], 8);
  EXPECT_EQ(dropped, Eigen::Vector3d::Zero());
  // A reversal cancels the deficit instead of firing both ways.
  sim::ThrusterActuator rev(pwm(imin));
  EXPECT_EQ(fire(rev, thrust(0.006, 0, 0), period).impulse()[0], 0.0);
  EXPECT_EQ(fire(rev, thrust(-0.006, 0, 0), period).impulse()[0], 0.0);
  EXPECT_LT(std::fabs(rev.carried_impulse_Ns()[0]), 1e-17);
  // reset() forgets the deficit.
  acc.reset(1);
  EXPECT_EQ(acc.carried_impulse_Ns(), Eigen::Vector3d::Zero());
}

// Round (the default): a sigma-delta modulator. The carry stays within half a minimum impulse,
// fired plus carried is the commanded impulse, and for a steady small command the carry
// averages to zero (Accumulate's lags by about half a minimum impulse).
TEST(Thrusters, RoundingKeepsTheImpulseCentred) {
  const double imin = 0.01, period = 1.0;
  EXPECT_EQ(sim::ThrusterOptions{}.below_minimum, sim::BelowMinimum::Round);
  sim::ThrusterActuator rnd(pwm(imin, sim::PulseAlignment::Centred, sim::BelowMinimum::Round)), acc(pwm(imin));
  const sc::Control u = thrust(0.0037, -0.0061, 0.0002);
  Eigen::Vector3d fired = Eigen::Vector3d::Zero(), mean_rnd = Eigen::Vector3d::Zero(), mean_acc = Eigen::Vector3d::Zero();
  const int n = 1000;
  for (int k = 1; k <= n; ++k) {
    const auto p = fire(rnd, u, period);
    fired += p.impulse().head<3>();
    for (int i = 0; i < p.count; ++i)
      for (int a = 0; a < 3; ++a) {
        const double f = p.piece[i].applied_body[a];
        EXPECT_TRUE(f == 0.0 || std::fabs(f) == 1.0);
      }
    fire(acc, u, period);
    EXPECT_LT((fired + rnd.carried_impulse_Ns() - k * period * u.head<3>()).norm(), 1e-12) << k;  // sums of ~6 N s
    EXPECT_LE(rnd.carried_impulse_Ns().cwiseAbs().maxCoeff(), 0.5 * imin + 1e-15) << k;
    mean_rnd += rnd.carried_impulse_Ns() / n;
    mean_acc += acc.carried_impulse_Ns() / n;
  }
  // Steady commands: Accumulate's carry sits near +-I_min / 2 in the command's direction (the
  // demand ramps from 0 to I_min), Round's near zero.
  EXPECT_GT(mean_acc[0], 0.3 * imin);
  EXPECT_LT(mean_acc[1], -0.3 * imin);
  EXPECT_LT(std::fabs(mean_rnd[0]), 0.1 * imin);
  EXPECT_LT(std::fabs(mean_rnd[1]), 0.1 * imin);
  // A demand of exactly half a bit fires a whole one; just below it, nothing.
  sim::ThrusterActuator half(pwm(imin, sim::PulseAlignment::Centred, sim::BelowMinimum::Round));
  EXPECT_NEAR(fire(half, thrust(0.005, 0.0049, 0.0), period).impulse()[0], imin, 1e-16);
  EXPECT_NEAR(half.carried_impulse_Ns()[0], -0.005, 1e-16);
  EXPECT_NEAR(half.carried_impulse_Ns()[1], 0.0049, 1e-16);
}

TEST(Thrusters, SaturationAndThrottle) {
  sim::ThrusterActuator act(pwm(0.01));
  const auto p = fire(act, thrust(3.0, -2.0, 0.5), 2.0);  // beyond the 1 N thrusters on x, y
  EXPECT_NEAR(p.impulse()[0], 2.0, 1e-15);
  EXPECT_NEAR(p.impulse()[1], -2.0, 1e-15);
  EXPECT_NEAR(p.impulse()[2], 1.0, 1e-15);
  EXPECT_EQ(act.carried_impulse_Ns(), Eigen::Vector3d::Zero());  // no wind-up
  // min_impulse_Ns = 0: the throttle, one piece, the command itself.
  sim::ThrusterActuator thr(pwm(0.0));
  sc::Control u = thrust(0.123, -0.0001, 0.9);
  u[4] = 0.05;
  const auto q = fire(thr, u, 5.0);
  ASSERT_EQ(q.count, 1);
  EXPECT_EQ(q.piece[0].duration_s, 5.0);
  EXPECT_EQ(q.piece[0].applied_body, u);
  // A zero command: one piece of nothing.
  const auto z = fire(act, sc::Control::Zero(), 1.0);
  ASSERT_EQ(z.count, 1);
  EXPECT_EQ(z.piece[0].applied_body, sc::Control::Zero());
  // Non-finite command or period: no thrust, no crash.
  EXPECT_EQ(fire(act, thrust(std::nan(""), 0.5, 0.0), 1.0).impulse()[0], 0.0);
  const auto bad = fire(act, thrust(0.5, 0.5, 0.0), -1.0);
  ASSERT_EQ(bad.count, 1);
  EXPECT_EQ(bad.impulse(), sc::Control::Zero());
}

// Per-pulse noise: the impulse of each pulse is relative-Gaussian with the given sigma, and the
// sequence is a function of the seed.
TEST(Thrusters, PulseNoiseHasItsSigmaAndTheSeedFixesIt) {
  sim::ThrusterOptions o = pwm(0.01);
  o.noise = 0.05;
  sim::ThrusterActuator act(o, sc::SpacecraftParams{}, 42);
  const int n = 20000;
  double s = 0.0, s2 = 0.0;
  const sc::Control u = thrust(0.5, -0.2, 0.0);
  for (int k = 0; k < n; ++k) {
    const double r = fire(act, u, 1.0).impulse()[0] / 0.5 - 1.0;
    s += r;
    s2 += r * r;
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_LT(std::fabs(mean), 5.0 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 5.0 * 0.05 / std::sqrt(2.0 * n));
  sim::ThrusterActuator a(o, sc::SpacecraftParams{}, 9), b(o, sc::SpacecraftParams{}, 9), c(o, sc::SpacecraftParams{}, 10);
  bool differs = false;
  for (int k = 0; k < 10; ++k) {
    const sc::Control ia = fire(a, u, 1.0).impulse(), ib = fire(b, u, 1.0).impulse(), ic = fire(c, u, 1.0).impulse();
    EXPECT_EQ(ia, ib);
    differs = differs || ia != ic;
  }
  EXPECT_TRUE(differs);
  a.reset(9);
  sim::ThrusterActuator d(o, sc::SpacecraftParams{}, 9);
  EXPECT_EQ(fire(a, u, 1.0).impulse(), fire(d, u, 1.0).impulse());
}

TEST(Thrusters, BadSettingsNameTheKey) {
  sim::ThrusterOptions o = pwm(-1.0);
  EXPECT_STREQ(o.validate(), "closed_loop.thrusters.min_impulse_Ns");
  o = pwm(0.01);
  o.noise = 0.7;
  EXPECT_STREQ(o.validate(), "closed_loop.thrusters.noise");
  o = pwm(0.01);
  o.thrust_N = Eigen::Vector3d(1.0, -2.0, 0.0);
  EXPECT_STREQ(o.validate(), "closed_loop.thrusters.thrust_N");
  // A minimum impulse that does not fit in a period at full thrust.
  o = pwm(2.0);
  EXPECT_EQ(o.validate_for(sc::SpacecraftParams{}, 5.0), nullptr);
  EXPECT_STREQ(o.validate_for(sc::SpacecraftParams{}, 1.0), "closed_loop.thrusters.min_impulse_Ns");
  EXPECT_STREQ(o.validate_for(sc::SpacecraftParams{}, 0.0), "closed_loop.control_period_s");
}

// min_impulse_Ns = 0 and no noise: the throttle with the run's hardware dispersions, which is
// the simulator's default actuator (DispersedActuator) bit for bit, draws included.
TEST(Thrusters, ThrottleIsTheDispersedActuatorBitForBit) {
  sc::SpacecraftParams craft;
  const sc::DispersedActuator hw(0.02, 0.5 * 3.14159265358979 / 180.0, 0.03);
  sim::ThrusterActuator thr(pwm(0.0), craft, hw);
  sc::DispersedActuator ref = hw;
  for (std::uint64_t seed : {1, 77, 123456789}) {
    thr.reset(seed);
    ref.reset(seed);
    EXPECT_EQ(thr.draws().thrust_scale, ref.draws().thrust_scale);
    EXPECT_EQ(thr.draws().thrust_misalignment, ref.draws().thrust_misalignment);
    EXPECT_EQ(thr.draws().torque_scale, ref.draws().torque_scale);
    for (int k = 0; k < 20; ++k) {
      sc::Control u = thrust(0.3 * std::sin(k), -0.2, 0.01 * k);
      u[4] = 0.002 * k;
      const auto a = fire(thr, u, 0.7);
      const auto b = fire(ref, u, 0.7);
      ASSERT_EQ(a.count, 1);
      ASSERT_EQ(b.count, 1);
      EXPECT_EQ(a.piece[0].duration_s, b.piece[0].duration_s);
      EXPECT_EQ(a.piece[0].applied_body, b.piece[0].applied_body);
    }
  }
}

// On-off with hardware dispersions: each period's impulse is the modulated one, scaled per axis
// and turned by the run's misalignment (the dispersions act on every pulse).
TEST(Thrusters, DispersionsActOnEveryPulse) {
  sc::SpacecraftParams craft;
  const sc::DispersedActuator hw(0.05, 2.0 * 3.14159265358979 / 180.0, 0.0);
  sim::ThrusterActuator disp(pwm(0.01), craft, hw), ideal(pwm(0.01), craft);
  disp.reset(5);
  ideal.reset(5);
  EXPECT_NE(disp.draws().thrust_scale, Eigen::Vector3d::Ones());
  for (int k = 0; k < 30; ++k) {
    const sc::Control u = thrust(0.4 * std::cos(0.2 * k), 0.0031 * k, -0.25);
    const auto a = fire(disp, u, 1.0);
    const auto b = fire(ideal, u, 1.0);
    ASSERT_EQ(a.count, b.count);
    const sc::Control expect = sc::DispersedActuator(hw).applied(b.impulse());  // identity draws
    sc::DispersedActuator drawn = hw;
    drawn.reset(5);
    const sc::Control want = drawn.applied(b.impulse());
    EXPECT_LT((a.impulse() - want).norm(), 1e-14) << k;
    EXPECT_GT((a.impulse() - expect).head<3>().norm(), 0.0) << k;
  }
}

// Two axes whose pulses are nearly as wide (x at 0.999 N, z a rounding below it: their centred
// switching times 5e-17 s apart) make no sliver piece: every piece lasts at least 1e-9 periods
// (a shorter one would end at the time it starts on the flight clock), and the impulse stays
// within 1e-9 N s of the command's.
TEST(Thrusters, NearlyEqualPulsesMakeNoSliverPiece) {
  sim::ThrusterActuator act(pwm(0.01));
  for (double period : {1.0, 0.37, 5.0}) {
    const sc::Control u = thrust(-0.999, 0.5, -0.99899999999999989);
    const auto p = fire(act, u, period);
    for (int i = 0; i < p.count; ++i) EXPECT_GE(p.piece[i].duration_s, 1e-9 * period) << i;
    EXPECT_NEAR(p.duration_s(), period, 1e-14);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.impulse()[k], u[k] * period, 1e-9 * period) << k;
  }
}
