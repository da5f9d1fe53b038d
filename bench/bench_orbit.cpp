// What an analytic connection attempt costs in free space and under HCW at 400 km, measured in
// one run (issue 19 section 1): the connector's proposal from each of 64 seeded vertices of the
// paper's approach to its goal, and that proposal flown through the planner's own model, as
// Planner::try_connect() does (RendezvousConnector + SpacecraftModel::propagate_connection).
// Also one closed-form CW step against one RK4 step of the same edge.
//
//   build/bench/bench_orbit [--benchmark_filter=Connect]
//
// The vertices: on the line from the paper's start (-101, -87.5, -111.2) m to the origin at
// 10-90 % of the way, 10 m of scatter, moving toward the goal at up to 0.4 m/s (plus 0.1 m/s of
// scatter), any attitude, rates up to 1 deg/s; the goal is the paper's (origin, at rest,
// aligned, standard tolerance).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sbmpo/params.hpp"
#include "sbmpo/rng.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using sbmpo::kMaxConnectSegments;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::vector<sc::State> vertices(std::size_t n, std::uint64_t seed) {
  sbmpo::Rng rng(seed);
  auto u = [&](double a) { return a * (2.0 * rng.uniform01() - 1.0); };
  const Eigen::Vector3d start = sc::paper_start_state().segment<3>(sc::kPos);
  std::vector<sc::State> out(n);
  for (auto& x : out) {
    const double f = 0.1 + 0.8 * rng.uniform01();
    const Eigen::Vector3d r = f * start + Eigen::Vector3d(u(10.0), u(10.0), u(10.0));
    const Eigen::Vector3d v = -r.normalized() * (0.4 * rng.uniform01()) +
                              Eigen::Vector3d(u(0.1), u(0.1), u(0.1));
    x.segment<3>(sc::kPos) = r;
    x.segment<3>(sc::kVel) = v;
    x.segment<4>(sc::kQuat) = sc::quat_normalized(sc::Quat(u(1.0), u(1.0), u(1.0), u(1.0)));
    for (int i = 0; i < 3; ++i) x[sc::kOmega + i] = u(1.0 * kDeg);
  }
  return out;
}

sc::Control g_u[kMaxConnectSegments];
double g_dt[kMaxConnectSegments];

template <class Dynamics>
Dynamics orbit();
template <>
sc::FreeSpace orbit<sc::FreeSpace>() {
  return sc::FreeSpace{};
}
template <>
sc::Hcw orbit<sc::Hcw>() {
  return sc::Hcw::for_altitude_km(400.0);
}

//! One connection attempt per iteration, cycling over the vertices; `replay` also flies the
//! proposal through the model as the planner does. Counters: connected fraction, segments.
template <class Dynamics>
void connect_attempt(benchmark::State& state, sc::Objective objective, bool replay) {
  const Dynamics dyn = orbit<Dynamics>();
  const sc::SpacecraftParams craft;
  const sc::GoalRegion goal = sc::paper_goal(sc::standard_tolerance());
  sc::ConnectorOptions co;
  co.objective = objective;
  co.segment_s = 5.0;  // the facade's step
  sc::RendezvousConnector<Dynamics> conn(craft, goal, co, sc::ModelOptions{}, dyn);
  const sc::SpacecraftModel<sc::NoObstacles, Dynamics> model(craft, sc::NoObstacles{},
                                                             sc::ModelOptions{}, dyn);
  const std::vector<sc::State> xs = vertices(64, 7);
  std::size_t i = 0;
  std::int64_t connected = 0, segments = 0;
  for (auto _ : state) {
    const sc::State& x0 = xs[i++ & 63u];
    const int n = conn(x0, g_u, g_dt, kMaxConnectSegments);
    if (replay && n > 0) {
      sc::State x = x0, next;
      for (int k = 0; k < n; ++k) {
        if (!model.propagate_connection(x, g_u[k], g_dt[k], next)) break;
        x = next;
      }
      benchmark::DoNotOptimize(x);
    }
    connected += n > 0;
    segments += n;
  }
  state.counters["connected"] = static_cast<double>(connected) / static_cast<double>(state.iterations());
  state.counters["segments"] = static_cast<double>(segments) / static_cast<double>(state.iterations());
}

void BM_ConnectFreeSpace_MinTime(benchmark::State& s) { connect_attempt<sc::FreeSpace>(s, sc::Objective::MinTime, false); }
void BM_ConnectHcw_MinTime(benchmark::State& s) { connect_attempt<sc::Hcw>(s, sc::Objective::MinTime, false); }
void BM_ConnectFreeSpace_MinDistance(benchmark::State& s) { connect_attempt<sc::FreeSpace>(s, sc::Objective::MinDistance, false); }
void BM_ConnectHcw_MinDistance(benchmark::State& s) { connect_attempt<sc::Hcw>(s, sc::Objective::MinDistance, false); }
void BM_ConnectFreeSpace_MinFuel(benchmark::State& s) { connect_attempt<sc::FreeSpace>(s, sc::Objective::MinFuel, false); }
void BM_ConnectHcw_MinFuel(benchmark::State& s) { connect_attempt<sc::Hcw>(s, sc::Objective::MinFuel, false); }
void BM_ConnectAndReplayFreeSpace_MinTime(benchmark::State& s) { connect_attempt<sc::FreeSpace>(s, sc::Objective::MinTime, true); }
void BM_ConnectAndReplayHcw_MinTime(benchmark::State& s) { connect_attempt<sc::Hcw>(s, sc::Objective::MinTime, true); }
BENCHMARK(BM_ConnectFreeSpace_MinTime);
BENCHMARK(BM_ConnectHcw_MinTime);
BENCHMARK(BM_ConnectFreeSpace_MinDistance);
BENCHMARK(BM_ConnectHcw_MinDistance);
BENCHMARK(BM_ConnectFreeSpace_MinFuel);
BENCHMARK(BM_ConnectHcw_MinFuel);
BENCHMARK(BM_ConnectAndReplayFreeSpace_MinTime);
BENCHMARK(BM_ConnectAndReplayHcw_MinTime);

//! One 60 s constant-thrust edge at a held attitude: closed form (Φ, Γ) against RK4.
void BM_CwForcedResponse60s(benchmark::State& state) {
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0);
  sc::TranslationState x;
  x << 10.0, -200.0, 5.0, 0.01, 0.02, -0.01;
  const Eigen::Vector3d a(1e-3, -2e-3, 5e-4);
  for (auto _ : state) benchmark::DoNotOptimize(sc::cw::forced_response(hcw, x, a, 60.0));
}
void BM_Rk4HcwEdge60s(benchmark::State& state) {
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0);
  const sc::SpacecraftModel<sc::NoObstacles, sc::Hcw> model(sc::SpacecraftParams{}, sc::NoObstacles{},
                                                            sc::ModelOptions{}, hcw);
  sc::State x = sc::State::Zero();
  x << 10.0, -200.0, 5.0, 0.01, 0.02, -0.01, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  sc::Control u = sc::Control::Zero();
  u << 0.1, -0.2, 0.05, 0.0, 0.0, 0.0;
  sc::State next;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.propagate(x, u, 60.0, next));
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK(BM_CwForcedResponse60s);
BENCHMARK(BM_Rk4HcwEdge60s);

}  // namespace

BENCHMARK_MAIN();
