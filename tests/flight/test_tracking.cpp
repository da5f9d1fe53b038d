// The tracking law (spacecraft/flight/tracking.hpp): gains from the vehicle, convergence at the
// designed bandwidth, per-axis saturation, and a dispersed run that tracks its plan with it.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixtures.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/flight/hazards.hpp"
#include "sbmpo/spacecraft/flight/tracking.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
using flight_test::at_rest;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

//! Fly the controller about the reference `ref` (fixed, at rest: zero feed-forward) for
//! seconds_s at 1 Hz on the free-space plant; returns the end state; counts saturated cycles.
sc::State regulate(const sc::TrackingController& ctl, const sc::State& x0, const sc::State& ref, int seconds_s,
                   int* saturated = nullptr, double* max_thrust_N = nullptr) {
  sc::ModelPlant<sc::FreeSpace> plant(ctl.craft(), sc::ModelOptions{}, sc::FreeSpace{});
  plant.reset(x0, 0.0);
  for (int k = 0; k < seconds_s; ++k) {
    bool sat = false;
    const sc::Control u = ctl.command(plant.state(), ref, sc::Control::Zero(), &sat);
    if (saturated && sat) ++*saturated;
    if (max_thrust_N) *max_thrust_N = std::fmax(*max_thrust_N, u.segment<3>(sc::kThrust).cwiseAbs().maxCoeff());
    plant.advance(u, 1.0);
  }
  return plant.state();
}
}  // namespace

TEST(Tracking, GainsComeFromTheVehicle) {
  const sc::SpacecraftParams t2;  // Table 2
  const sc::TrackingGains g = sc::tracking_gains(t2, 1.0);
  EXPECT_NEAR(g.bandwidth_radps, std::sqrt(0.5 * 0.01 / 1.0), 1e-12);
  EXPECT_NEAR(g.attitude_bandwidth_radps, std::sqrt(0.5 * (0.055 / 16.67) / 0.1), 1e-9);
  EXPECT_NEAR(g.kp_per_s2, g.bandwidth_radps * g.bandwidth_radps, 1e-15);
  EXPECT_NEAR(g.kd_per_s, 2.0 * g.bandwidth_radps, 1e-15);
  // Ten times the mass: a sqrt(10) slower loop. A 10 s control period caps w T at 0.2.
  sc::SpacecraftParams heavy = t2;
  heavy.mass_kg = 1000.0;
  EXPECT_NEAR(sc::tracking_gains(heavy, 1.0).bandwidth_radps, g.bandwidth_radps / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(sc::tracking_gains(t2, 10.0).bandwidth_radps, 0.02, 1e-12);
  EXPECT_NEAR(sc::tracking_gains(t2, 10.0).attitude_bandwidth_radps, 0.02, 1e-12);
}

TEST(Tracking, ConvergesAtTheDesignedBandwidth) {
  const sc::SpacecraftParams craft;
  const sc::TrackingGains g = sc::tracking_gains(craft, 1.0);
  const sc::TrackingController ctl(craft, g);
  const sc::State ref = at_rest(Eigen::Vector3d::Zero());
  sc::State x0 = at_rest(Eigen::Vector3d(1.0, 0.0, 0.0));
  x0.segment<4>(sc::kQuat) = sc::quat_from_rotation_vector_rad(Eigen::Vector3d(0.0, 0.0, 5.0 * kDeg));
  int sat = 0;
  // At 30 s a critically damped loop has (1 + w t) exp(-w t) of the error left.
  const sc::State x30 = regulate(ctl, x0, ref, 30, &sat);
  const double w = g.bandwidth_radps, left = (1.0 + w * 30.0) * std::exp(-w * 30.0);
  EXPECT_NEAR(x30[0], left, 0.05 * left);
  EXPECT_EQ(sat, 0) << "a 1 m error is inside the design: no axis saturates";
  const sc::State x300 = regulate(ctl, x0, ref, 300);
  EXPECT_LT(x300.segment<3>(sc::kPos).norm(), 1e-3);
  EXPECT_LT(x300.segment<3>(sc::kVel).norm(), 1e-4);
  EXPECT_LT(sc::attitude_angle_rad(x300.segment<4>(sc::kQuat), sc::quat_identity()), 0.01 * kDeg);
}

TEST(Tracking, SaturatesPerAxisAndStillConverges) {
  const sc::SpacecraftParams craft;
  const sc::TrackingController ctl(craft, sc::tracking_gains(craft, 1.0));
  const sc::State ref = at_rest(Eigen::Vector3d::Zero());
  // One command: 50 m off in x and 0.2 m off in y: x clipped at the 1 N limit, y not.
  const sc::Control u = ctl.command(at_rest(Eigen::Vector3d(50.0, 0.2, 0.0)), ref, sc::Control::Zero());
  EXPECT_DOUBLE_EQ(u[sc::kThrust], -1.0);
  EXPECT_NEAR(u[sc::kThrust + 1], -100.0 * 0.005 * 0.2, 1e-12) << "the unsaturated axis keeps its law";
  int sat = 0;
  double peak = 0.0;
  const sc::State end = regulate(ctl, at_rest(Eigen::Vector3d(50.0, 0.2, 0.0)), ref, 1500, &sat, &peak);
  EXPECT_GT(sat, 10);
  EXPECT_LE(peak, 1.0);
  EXPECT_LT(end.segment<3>(sc::kPos).norm(), 0.05);
}

TEST(Tracking, ADispersedRunTracksItsPlan) {
  // The paper's plan flown without replanning from a dispersed start with dispersed thrusters:
  // the plan's controls as they are miss the goal by metres; the tracking law brings it in when
  // the plan leaves it authority (planned with 90 % of the thrust the vehicle has: a minimum-time
  // plan is otherwise at full thrust on its axes from end to end, and the feedback can only
  // reduce thrust there).
  sc::RendezvousPlanner<> planner;
  sc::RendezvousSettings s;
  sc::SpacecraftParams planned;
  planned.max_thrust_N *= 0.9;
  s.max_iterations = 20000;
  s.time_budget_s = 0.0;
  ASSERT_EQ(planner.configure(planned, sc::paper_goal(), sc::NoObstacles{}, s), sbmpo::Status::Ok);
  const auto nominal = planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(planner);
  sc::ClosedLoopOptions opt;
  opt.dispersions.start_position_m = 1.0;
  opt.dispersions.start_velocity_mps = 0.005;
  opt.dispersions.thrust_scale = 0.02;
  opt.dispersions.thrust_misalignment_rad = 0.5 * kDeg;
  opt.dispersions.navigation_position_m = 0.05;
  opt.dispersions.navigation_velocity_mps = 0.0005;
  opt.replan_every_s = 1e9;  // no replan: the plan made before the flight, tracked
  opt.supervise = false;
  double fed = 0.0, open = 0.0;
  for (int k = 0; k < 3; ++k) {
    opt.control_rate_hz = 1.0;
    const sc::RunOutcome c = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                              sc::paper_goal(), s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt,
                                              sc::run_seed(9, k), k);
    opt.control_rate_hz = 0.0;
    const sc::RunOutcome o = sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{},
                                              sc::paper_goal(), s.model, sc::FreeSpace{}, sc::NoObstacles{}, opt,
                                              sc::run_seed(9, k), k);
    EXPECT_EQ(c.replans, 0);
    EXPECT_TRUE(c.in_goal) << "run " << k << ": " << c.final_errors.position_m << " m";
    fed = std::fmax(fed, c.final_errors.position_m);
    open = std::fmax(open, o.final_errors.position_m);
  }
  EXPECT_LT(fed, 0.5);
  EXPECT_GT(open, 2.0);
}

TEST(Tracking, APlumeRuleMasksTheThrustersAimedAtThePort) {
  // A port at the origin with axis -y, the plume rule within 20 m and 30 deg; the chaser 10 m out
  // on the axis, body aligned with T. Thrust +y (toward the port) exhausts along -y, away from it:
  // allowed; thrust -y (braking away) exhausts along +y, straight at the port: masked.
  sc::ApproachRules rules;
  rules.enabled = true;
  rules.port_position_m = Eigen::Vector3d::Zero();
  rules.port_axis = -Eigen::Vector3d::UnitY();
  rules.plume.enabled = true;
  rules.plume.range_m = 20.0;
  rules.plume.half_angle_rad = 30.0 * kDeg;
  const sc::ApproachConstraints a(rules, sc::SpacecraftParams{}, 0.0);
  const sc::State x = at_rest(Eigen::Vector3d(0.0, -10.0, 0.0));
  const sc::ThrustMask m = sc::thrust_mask_of(a, x);
  EXPECT_TRUE(m.allowed[1][0]);
  EXPECT_FALSE(m.allowed[1][1]);
  EXPECT_TRUE(m.allowed[0][0] && m.allowed[0][1] && m.allowed[2][0] && m.allowed[2][1]) << "sideways: 90 deg";
  EXPECT_TRUE(sc::thrust_mask_of(a, at_rest(Eigen::Vector3d(0.0, -30.0, 0.0))).all()) << "out of the plume range";
  // The tracking law then does not fire it: a reference 1 m farther out wants -y thrust.
  const sc::SpacecraftParams craft;
  const sc::TrackingController ctl(craft, sc::tracking_gains(craft, 1.0));
  const sc::State ref = at_rest(Eigen::Vector3d(0.3, -11.0, 0.0));
  const sc::Control free_u = ctl.command(x, ref, sc::Control::Zero());
  const sc::Control masked = ctl.command(x, ref, sc::Control::Zero(), nullptr, m);
  EXPECT_LT(free_u[sc::kThrust + 1], 0.0);
  EXPECT_EQ(masked[sc::kThrust + 1], 0.0);
  EXPECT_EQ(masked[sc::kThrust], free_u[sc::kThrust]) << "the allowed axes keep their law";
}
