// The truth models of a closed-loop run (spacecraft/flight/): the default plant integrates the
// scenario's dynamics finer than the planner, the default actuator applies its per-run
// dispersions in one piece, the default navigation perturbs the truth; each draws from its own
// stream of the run seed, so one model's draws shift no other's.
#include <gtest/gtest.h>

#include <cmath>

#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

sc::State moving_state() {
  sc::State x = sc::paper_start_state();
  x.segment<3>(sc::kVel) << 0.1, -0.05, 0.02;
  x.segment<3>(sc::kOmega) << 0.01, 0.02, -0.01;
  return x;
}

sc::Control some_control() {
  sc::Control u;
  u << 0.7, -0.3, 1.0, 0.02, -0.05, 0.01;
  return u;
}

}  // namespace

static_assert(sc::check_plant<sc::ModelPlant<sc::Hcw>>::value, "the default plant has the Plant interface");
static_assert(sc::check_actuator<sc::DispersedActuator>::value, "the default actuator has the Actuator interface");
static_assert(sc::check_navigation<sc::WhiteNoiseNavigation>::value, "the default navigation has its interface");
static_assert(!sc::check_plant<sc::DispersedActuator>::value, "an actuator is not a plant");

TEST(FlightModels, ModelPlantIsTheModelFourTimesFiner) {
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0);
  const sc::SpacecraftParams craft;
  const sc::ModelOptions mo;
  sc::ModelPlant<sc::Hcw> plant(craft, mo, hcw, 4);
  const sc::SpacecraftModel<sc::NoObstacles, sc::Hcw> model(craft, sc::NoObstacles{}, mo, hcw);
  const sc::State x0 = moving_state();
  plant.reset(x0, 12.5);
  EXPECT_EQ(plant.time_s(), 12.5);
  plant.advance(some_control(), 5.0);
  EXPECT_DOUBLE_EQ(plant.time_s(), 17.5);
  const sc::State expect = model.step(x0, some_control(), 5.0, 4 * model.substeps_for(x0, 5.0));
  EXPECT_EQ(plant.state(), expect);
  // And it converges: against 256 sub-steps, within 1e-6 m.
  const sc::State fine = model.step(x0, some_control(), 5.0, 256);
  EXPECT_LT((plant.state().segment<3>(sc::kPos) - fine.segment<3>(sc::kPos)).norm(), 1e-6);
  // A refinement below 4 is raised to 4; a zero step does nothing.
  EXPECT_EQ(sc::ModelPlant<sc::Hcw>(craft, mo, hcw, 1).refinement(), 4);
  const sc::State before = plant.state();
  plant.advance(some_control(), 0.0);
  EXPECT_EQ(plant.state(), before);
}

TEST(FlightModels, DispersedActuatorAppliesItsDrawsInOnePiece) {
  sc::DispersedActuator perfect;
  perfect.reset(7);
  sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
  ASSERT_EQ(perfect.apply(some_control(), 0.8, pieces), 1);
  EXPECT_EQ(pieces[0].duration_s, 0.8);
  EXPECT_LT((pieces[0].applied_body - some_control()).norm(), 1e-15) << "no dispersion: the command itself";

  sc::DispersedActuator a(0.02, 0.5 * 3.14159265358979323846 / 180.0, 0.02);
  a.reset(7);
  ASSERT_EQ(a.apply(some_control(), 1.0, pieces), 1);
  const sc::ActuatorDraws& d = a.draws();
  // The applied thrust: scaled per axis, then turned by the misalignment (norm kept).
  const Eigen::Vector3d scaled = d.thrust_scale.cwiseProduct(some_control().segment<3>(sc::kThrust));
  EXPECT_NEAR(pieces[0].applied_body.segment<3>(sc::kThrust).norm(), scaled.norm(), 1e-12);
  EXPECT_GT((pieces[0].applied_body.segment<3>(sc::kThrust) - scaled).norm(), 1e-6) << "misaligned";
  EXPECT_TRUE(pieces[0].applied_body.segment<3>(sc::kTorque).isApprox(
      d.torque_scale.cwiseProduct(some_control().segment<3>(sc::kTorque))));
  EXPECT_NE(d.thrust_scale, Eigen::Vector3d::Ones());
  // Reproducible from the seed, different for another.
  sc::DispersedActuator b(0.02, 0.5 * 3.14159265358979323846 / 180.0, 0.02);
  b.reset(7);
  EXPECT_EQ(b.draws().thrust_scale, d.thrust_scale);
  b.reset(8);
  EXPECT_NE(b.draws().thrust_scale, d.thrust_scale);
}

TEST(FlightModels, WhiteNoiseNavigationPerturbsWithItsSigmas) {
  sc::WhiteNoiseNavigation exact;
  exact.reset(1);
  const sc::State x = moving_state();
  EXPECT_LT((exact.estimate(x, 0.0) - x).norm(), 1e-15);
  sc::WhiteNoiseNavigation nav(sc::StateSigmas{0.05, 0.0005, 0.001, 0.0001});
  nav.reset(1);
  double sum2 = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const sc::State e = nav.estimate(x, i);
    EXPECT_NEAR(e.segment<4>(sc::kQuat).norm(), 1.0, 1e-12);
    sum2 += (e.segment<3>(sc::kPos) - x.segment<3>(sc::kPos)).squaredNorm();
  }
  // Three axes of sigma 0.05 m: E|dr|^2 = 3 sigma^2 (within 10 % for 2000 draws).
  EXPECT_NEAR(sum2 / n, 3 * 0.05 * 0.05, 0.1 * 3 * 0.05 * 0.05);
}

TEST(FlightModels, TheStreamsOfARunAreSeparate) {
  const std::uint64_t seed = sc::run_seed(1, 5);
  EXPECT_EQ(sc::stream_seed(seed, sc::RandomStream::Start), seed);
  EXPECT_NE(sc::stream_seed(seed, sc::RandomStream::Actuator), sc::stream_seed(seed, sc::RandomStream::Navigation));
  EXPECT_NE(sc::stream_seed(seed, sc::RandomStream::Actuator), seed);
  // run_seed is the campaign's documented mix (a fixed value: campaigns stay reproducible).
  EXPECT_EQ(sc::run_seed(1, 0), sc::run_seed(1, 0));
  EXPECT_NE(sc::run_seed(1, 0), sc::run_seed(1, 1));
  EXPECT_NE(sc::run_seed(1, 0), sc::run_seed(2, 0));
}

// A whole run: drawing more navigation numbers (a navigation model with other sigmas draws the
// same count, so use one that draws twice per call) does not move the start or the actuators.
namespace {
struct DoubleDrawNavigation {
  sc::WhiteNoiseNavigation inner{sc::StateSigmas{0.05, 0.0005, 0.001, 0.0001}};
  void reset(std::uint64_t s) noexcept { inner.reset(s); }
  sc::State estimate(const sc::State& x, double t) noexcept {
    (void)inner.estimate(x, t);
    return inner.estimate(x, t);
  }
};
}  // namespace

TEST(FlightModels, AnotherNavigationModelShiftsNoOtherDraw) {
  sc::RendezvousPlanner<> planner;
  sc::RendezvousSettings s;
  s.max_iterations = 20000;
  s.time_budget_s = 0.0;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s), sbmpo::Status::Ok);
  const auto nominal = planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  sc::Replanner<> rp(planner);
  sc::ClosedLoopOptions opt;
  opt.dispersions.start_position_m = 1.0;
  opt.dispersions.thrust_scale = 0.02;
  opt.dispersions.navigation_position_m = 0.05;
  opt.replan_every_s = 30.0;
  opt.replan_budget_s = 0.0;
  const std::uint64_t seed = sc::run_seed(4, 2);
  sc::ModelPlant<sc::FreeSpace> plant(sc::SpacecraftParams{}, s.model, sc::FreeSpace{});
  sc::DispersedActuator act = opt.dispersions.actuator();
  sc::WhiteNoiseNavigation nav = opt.dispersions.navigation_model();
  const sc::RunOutcome a =
      sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, opt, seed, 2, plant, act, nav);
  DoubleDrawNavigation nav2;
  const sc::RunOutcome b =
      sc::simulate_run(rp, nominal, sc::paper_start_state(), sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, opt, seed, 2, plant, act, nav2);
  EXPECT_EQ(a.draws.start, b.draws.start);
  EXPECT_EQ(a.draws.thrust_scale, b.draws.thrust_scale);
  EXPECT_EQ(a.states.front(), b.states.front());
  EXPECT_GT(a.replans, 0);
}
