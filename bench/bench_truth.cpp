//! The cost of the truth (include/sbmpo/spacecraft/sim/): one second of flight in each plant
//! (the planner's model at 4x refinement, the two-body truth with and without J2, at its default
//! tolerance), one PWM modulation, one navigation sample, and one control period flown through
//! the thrusters in the two-body truth.
//!
//!   build/bench/bench_truth [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include "sbmpo/spacecraft/sim/sim.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

const sc::Hcw kHcw = sc::Hcw::for_altitude_km(400.0);

sc::State start() {
  sc::State x = sc::State::Zero();
  x[sc::kQuat] = 1.0;
  x.segment<3>(sc::kPos) = Eigen::Vector3d(2.0, -200.0, 1.0);
  x.segment<3>(sc::kVel) = Eigen::Vector3d(0.0, 0.05, 0.0);
  x.segment<3>(sc::kOmega) = Eigen::Vector3d(0.001, 0.002, -0.001);
  return x;
}

sc::Control command() {
  sc::Control u = sc::Control::Zero();
  u << 0.3, -0.7, 0.05, 0.01, -0.02, 0.005;
  return u;
}

sim::TwoBodyOptions two_body(bool j2) {
  sim::TwoBodyOptions o;
  o.mean_motion_radps = kHcw.mean_motion_radps;
  o.j2 = j2;
  return o;
}

// Steps of 1 s in a row (the step size carries over), restarted every 600 s.
template <class Plant>
void advance_seconds(benchmark::State& state, Plant& p) {
  const sc::Control u = command();
  p.reset(start(), 0.0);
  int k = 0;
  for (auto _ : state) {
    p.advance(u, 1.0);
    benchmark::DoNotOptimize(p);
    if (++k == 600) {
      state.PauseTiming();
      p.reset(start(), 0.0);
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetLabel("one 1 s advance");
}

void BM_ModelPlantHcw1s(benchmark::State& state) {
  sc::ModelPlant<sc::Hcw> p(sc::SpacecraftParams{}, sc::ModelOptions{}, kHcw, 4);
  advance_seconds(state, p);
}
BENCHMARK(BM_ModelPlantHcw1s);

void BM_TwoBody1s(benchmark::State& state) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, two_body(false));
  advance_seconds(state, p);
}
BENCHMARK(BM_TwoBody1s);

void BM_TwoBodyJ21s(benchmark::State& state) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, two_body(true));
  advance_seconds(state, p);
}
BENCHMARK(BM_TwoBodyJ21s);

void BM_TwoBodyJ2State(benchmark::State& state) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, two_body(true));
  p.reset(start(), 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(p.state());
}
BENCHMARK(BM_TwoBodyJ2State);

void BM_ThrusterApply(benchmark::State& state) {
  sim::ThrusterOptions o;
  o.min_impulse_Ns = 0.01;
  o.noise = 0.02;
  sim::ThrusterActuator act(o, sc::SpacecraftParams{}, 1);
  const sc::Control u = command();
  sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
  for (auto _ : state) {
    benchmark::DoNotOptimize(act.apply(u, 1.0, pieces));
    benchmark::DoNotOptimize(pieces);
  }
}
BENCHMARK(BM_ThrusterApply);

void BM_NavigationEstimate(benchmark::State& state) {
  sim::NavigationOptions o;
  o.position_m = 0.05;
  o.velocity_mps = 5e-4;
  o.attitude_rad = 1e-3;
  o.angular_velocity_radps = 1e-4;
  o.set_correlation_s(60.0);
  o.bias = true;
  sim::GaussMarkovNavigation nav(o, 1);
  const sc::State x = start();
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nav.estimate(x, t));
    t += 1.0;
  }
}
BENCHMARK(BM_NavigationEstimate);

// One 1 s control period: modulation, then every piece flown in the two-body truth with J2.
void BM_FlyPeriodTwoBodyJ2Pwm(benchmark::State& state) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, two_body(true));
  sim::ThrusterOptions o;
  o.min_impulse_Ns = 0.01;
  sim::ThrusterActuator act(o, sc::SpacecraftParams{}, 1);
  const sc::Control u = command();
  p.reset(start(), 0.0);
  int k = 0;
  sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::fly_period(p, act, u, 1.0, pieces));
    if (++k == 600) {
      state.PauseTiming();
      p.reset(start(), 0.0);
      k = 0;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_FlyPeriodTwoBodyJ2Pwm);

}  // namespace

BENCHMARK_MAIN();
