// The safety supervisor (spacecraft/flight/supervisor.hpp): a plan is certified when the
// predicted closed loop from the estimate is clear, and not when it is not; each fallback is
// chosen when it should be (coast when free drift is clear, an avoidance burn when drift hits and
// a burn clears, hold when nothing clears), and what it flies, replayed on the truth plant, is
// clear.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixtures.hpp"
#include "sbmpo/spacecraft/flight/hazards.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/flight/supervisor.hpp"

namespace sc = sbmpo::spacecraft;
using flight_test::at_rest;
using flight_test::Balls;
using flight_test::Bubble;
using flight_test::BuiltPlan;
using flight_test::thrust;

namespace {

template <class Checker>
struct Scene {
  Checker checker;
  decltype(sc::hazards_of(std::declval<const Checker&>())) hazards;
  sc::SpacecraftParams craft;
  sc::ModelOptions mo;
  sc::SpacecraftModel<sc::NoObstacles, sc::FreeSpace> model{craft, sc::NoObstacles{}, mo};
  explicit Scene(const Checker& c) : checker(c), hazards(sc::hazards_of(checker)) {}
  sc::SafetySupervisor<Checker, decltype(hazards), sc::FreeSpace> supervisor(double period_s) const {
    const sc::TrackingController ctl(craft, sc::tracking_gains(craft, period_s > 0.0 ? period_s : 1.0));
    return sc::SafetySupervisor<Checker, decltype(hazards), sc::FreeSpace>(craft, mo, sc::FreeSpace{}, checker,
                                                                          hazards, ctl, period_s);
  }
};

// 20 s at 1 N along +x from rest, then 10 coasting segments: x from -40 m to -28 m at y = 0.
std::vector<sc::Control> straight_controls() {
  std::vector<sc::Control> u(4, thrust(1.0, 0.0, 0.0));
  for (int k = 0; k < 10; ++k) u.push_back(thrust(0.0, 0.0, 0.0));
  return u;
}

//! Fly the fallback `f` from the true state x for its burn and abort_horizon_s on the plant (no
//! dispersion, the command recomputed every second from the true attitude) and return the lowest
//! clearance of the checker's min_clearance (or -1 at the first invalid state).
template <class S, class Checker>
double fly_fallback(const S& sup, const Checker& checker, const sc::FallbackChoice& f, const sc::State& x0) {
  sc::ModelPlant<sc::FreeSpace> plant(sc::SpacecraftParams{}, sc::ModelOptions{}, sc::FreeSpace{});
  plant.reset(x0, 0.0);
  double worst = 1e300;
  const double total = f.burn_s + sup.options().abort_horizon_s;
  for (double t = 0.0; t < total - 1e-9; t += 1.0) {
    const sc::State x = plant.state();
    const sc::Control u = t < f.burn_s - 1e-9 ? sup.burn_command(x, f.direction_T) : sc::Control::Zero();
    plant.advance(u, 1.0);
    if (!checker.state_valid(plant.state())) return -1.0;
    if constexpr (sbmpo::spacecraft::detail::flight::has_min_clearance<Checker>::value)
      worst = std::fmin(worst, checker.min_clearance(plant.state()));
  }
  return worst;
}

}  // namespace

TEST(Supervisor, CertifiesAClearPlanAndRejectsOneThatHits) {
  Balls far;
  far.add(Eigen::Vector3d(-20.0, 0.0, 0.0), 3.0);
  const Scene<Balls> s(far);
  const BuiltPlan plan(s.model, at_rest(Eigen::Vector3d(-40.0, 0.0, 0.0)), straight_controls(), 5.0);
  ASSERT_NEAR(plan.states.back()[0], -28.0, 1e-9);
  const auto sup = s.supervisor(1.0);
  const sc::Certificate ok = sup.certify(plan.view(), 0.0, plan.states[0]);
  EXPECT_TRUE(ok.ok);
  EXPECT_NEAR(ok.until_s, 70.0, 1e-9) << "to the plan's end (inside the 120 s horizon)";
  // Half-way through the plan, from its own state there: certified to the end.
  EXPECT_TRUE(sup.certify(plan.view(), 35.0, plan.reference_at_time(s.model, 35.0)).ok);

  Balls on_path = far;
  on_path.add(Eigen::Vector3d(-31.0, 0.0, 0.0), 1.0);
  const Scene<Balls> s2(on_path);
  const sc::Certificate bad = s2.supervisor(1.0).certify(plan.view(), 0.0, plan.states[0]);
  EXPECT_FALSE(bad.ok);
  // The chaser reaches x = -32.5 (the ball's 1 m plus the 0.5 m margin) at t = 20 + 5.5 / 0.2 = 47.5 s.
  EXPECT_NEAR(bad.failed_at_s, 47.0, 1.0);
  // A horizon that stops short of the ball certifies the stretch it covers.
  sc::SupervisorOptions shortsighted;
  shortsighted.certify_horizon_s = 30.0;
  const auto sup_short = sc::SafetySupervisor<Balls, decltype(s2.hazards), sc::FreeSpace>(
      s2.craft, s2.mo, sc::FreeSpace{}, s2.checker, s2.hazards, sup.controller(), 1.0, shortsighted);
  EXPECT_TRUE(sup_short.certify(plan.view(), 0.0, plan.states[0]).ok);
}

TEST(Supervisor, TheFeedbackIsPartOfWhatIsCertified) {
  // A ball 2.2 m beside the path (radius 1, margin 0.5): the plan keeps 1.2 m. From an estimate
  // 0.8 m toward the ball, the plan's controls flown as they are keep 0.4 m (< margin): rejected;
  // with the tracking law the error has decayed to 8 cm when the ball is passed: certified.
  Balls beside;
  beside.add(Eigen::Vector3d(-30.0, 2.2, 0.0), 1.0);
  const Scene<Balls> s(beside);
  const BuiltPlan plan(s.model, at_rest(Eigen::Vector3d(-40.0, 0.0, 0.0)), straight_controls(), 5.0);
  ASSERT_TRUE(s.supervisor(1.0).certify(plan.view(), 0.0, plan.states[0]).ok);
  const sc::State est = at_rest(Eigen::Vector3d(-40.0, 0.8, 0.0));
  EXPECT_FALSE(s.supervisor(0.0).certify(plan.view(), 0.0, est).ok) << "open loop: the offset stays";
  EXPECT_TRUE(s.supervisor(1.0).certify(plan.view(), 0.0, est).ok) << "closed loop: the offset decays";
}

//! One ball of radius 3 m at `center`, and the chaser at the origin drifting at 0.2 m/s along +x.
Balls one_ball(const Eigen::Vector3d& center) {
  Balls b;
  b.add(center, 3.0);
  return b;
}
sc::State drifting_along_x() {
  sc::State x = at_rest(Eigen::Vector3d::Zero());
  x[sc::kVel] = 0.2;
  return x;
}

TEST(Supervisor, CoastWhenFreeDriftIsClear) {
  const Scene<Balls> s(one_ball(Eigen::Vector3d(20.0, 6.0, 0.0)));
  const auto sup = s.supervisor(1.0);
  const sc::State x = drifting_along_x();
  const sc::FallbackChoice f = sup.choose_fallback(x, Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_EQ(f.mode, sc::FlightMode::Coast);
  EXPECT_NEAR(f.predicted_clearance_m, 3.0, 0.01) << "the drift passes 6 m from a 3 m ball's centre";
  const double flown = fly_fallback(sup, s.checker, f, x);
  EXPECT_GE(flown, s.checker.margin_m) << "the coast flown on the truth stays clear";
}

TEST(Supervisor, AvoidWhenDriftHitsAndABurnClears) {
  const Scene<Balls> s(one_ball(Eigen::Vector3d(20.0, 0.0, 0.0)));
  const auto sup = s.supervisor(1.0);
  const sc::State x = drifting_along_x();
  ASSERT_FALSE(sup.predict(x, Eigen::Vector3d::Zero(), 0.0, nullptr)) << "free drift hits the ball";
  const sc::FallbackChoice f = sup.choose_fallback(x, Eigen::Vector3d(-1.0, 0.0, 0.0));
  ASSERT_EQ(f.mode, sc::FlightMode::Avoid);
  EXPECT_GT(f.candidates_clear, 0);
  // The chosen burn keeps the largest worst clearance of every clear candidate.
  const Eigen::Vector3d dirs[] = {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                  Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (const Eigen::Vector3d& d : dirs)
    for (double burn : sup.options().avoid_burn_s) {
      double c = 0.0;
      if (sup.predict(x, d, burn, &c)) EXPECT_LE(c, f.predicted_clearance_m + 1e-12);
    }
  // Away from the ball (-x) for 30 s reverses the 0.2 m/s: the best.
  EXPECT_EQ(f.direction, sc::AvoidDirection::AwayFromHazard);
  EXPECT_NEAR(f.direction_T.dot(-Eigen::Vector3d::UnitX()), 1.0, 1e-6);
  EXPECT_EQ(f.burn_s, 30.0);
  EXPECT_GT(f.predicted_clearance_m, 10.0);
  const double flown = fly_fallback(sup, s.checker, f, x);
  EXPECT_GE(flown, s.checker.margin_m) << "the burn and drift flown on the truth stay clear";
  // The burn is the box's largest thrust along the direction (here one axis at its limit).
  const sc::Control u = sup.burn_command(x, f.direction_T);
  EXPECT_NEAR(u[sc::kThrust], -1.0, 1e-12);
  EXPECT_NEAR(u.segment<3>(sc::kTorque).norm(), 0.0, 1e-15);
}

TEST(Supervisor, HoldWhenNoDriftOrBurnClears) {
  const Scene<Bubble> s(Bubble{3.0});
  const auto sup = s.supervisor(1.0);
  sc::State x = at_rest(Eigen::Vector3d(0.5, 0.0, 0.0));
  x[sc::kVel] = 0.05;
  const sc::FallbackChoice f = sup.choose_fallback(x, Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_EQ(f.mode, sc::FlightMode::Hold);
  EXPECT_EQ(f.candidates_clear, 0);
  EXPECT_TRUE(f.verified) << "braking and keeping station stays in the bubble";
  EXPECT_TRUE(sup.predict_hold(x).clear);
  // The hold law brakes (0.05 m/s at 0.01 m/s^2: 5 s, 0.125 m), then keeps station there.
  sc::ModelPlant<sc::FreeSpace> plant(s.craft, s.mo, sc::FreeSpace{});
  plant.reset(x, 0.0);
  bool station = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  for (int k = 0; k < 300; ++k) {
    const sc::State xt = plant.state();
    if (!station && xt.segment<3>(sc::kVel).norm() < sup.options().hold_speed_mps) {
      station = true;
      point = xt.segment<3>(sc::kPos);
    }
    plant.advance(sup.hold_command(xt, station, point), 1.0);
    ASSERT_TRUE(s.checker.state_valid(plant.state())) << "t = " << k + 1;
  }
  ASSERT_TRUE(station);
  EXPECT_NEAR(point[0], 0.5 + 0.125, 0.02);
  EXPECT_LT(plant.state().segment<3>(sc::kVel).norm(), 1e-3);
  EXPECT_LT((plant.state().segment<3>(sc::kPos) - point).norm(), 0.02);
}

namespace {
//! Valid only on the near side of the plane x = 10 m (no min_clearance).
struct Wall {
  bool state_valid(const sc::State& x) const noexcept { return x[sc::kPos] < 10.0; }
  bool edge_valid(const sc::State&, const sc::State& b, double) const noexcept { return state_valid(b); }
};
}  // namespace

TEST(Supervisor, WhenNothingIsVerifiedTheLongestClear) {
  // 0.5 m/s toward a wall 10 m ahead: the coast hits it in 20 s, braking at 0.01 m/s² needs
  // 12.5 m; nothing is clear for the horizon, and the choice is what stays clear the longest.
  const Scene<Wall> s(Wall{});
  const auto sup = s.supervisor(1.0);
  sc::State x = at_rest(Eigen::Vector3d::Zero());
  x[sc::kVel] = 0.5;
  const auto coast = sup.predict(x, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_FALSE(coast.clear);
  EXPECT_NEAR(coast.clear_for_s, 18.0, 1e-9) << "the last 2 s prediction step before the wall";
  EXPECT_FALSE(sup.predict_hold(x).clear);
  const sc::FallbackChoice f = sup.choose_fallback(x, Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_FALSE(f.verified);
  EXPECT_EQ(f.candidates_clear, 0);
  // Braking (hold, or a 30 s burn back along x) reaches the wall at 27.6 s.
  EXPECT_NEAR(f.clear_for_s, 26.0, 1e-9);
  EXPECT_GT(f.clear_for_s, coast.clear_for_s);
  EXPECT_TRUE(f.mode == sc::FlightMode::Hold ||
              (f.mode == sc::FlightMode::Avoid && f.direction_T.dot(Eigen::Vector3d::UnitX()) < -0.99));
}
