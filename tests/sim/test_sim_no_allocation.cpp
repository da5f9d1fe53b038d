// The truth's stepping allocates nothing on the heap: global operator new is replaced in this
// binary and its calls are counted while the plants advance, the thrusters modulate and the
// navigation samples.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "sbmpo/spacecraft/sim/navigation.hpp"
#include "sbmpo/spacecraft/sim/thrusters.hpp"
#include "sbmpo/spacecraft/sim/truth.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load()) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

TEST(SimNoAllocation, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2) << "the replaced operator new must be in effect";
}

TEST(SimNoAllocation, FlyingAllocatesNothing) {
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0, true);
  sim::TruthOptions t;
  t.model = sim::TruthModel::TwoBody;
  t.two_body.j2 = true;
  t.two_body.target.eccentricity = 0.01;
  sim::ThrusterOptions thr;
  thr.min_impulse_Ns = 0.01;
  thr.noise = 0.02;
  sim::NavigationOptions nav;
  nav.position_m = 0.1;
  nav.set_correlation_s(60.0);
  nav.bias = true;
  sc::State x0 = sc::State::Zero();
  x0[sc::kQuat] = 1.0;
  x0[sc::kPos + 1] = -200.0;
  for (sim::TruthModel m : {sim::TruthModel::TwoBody, sim::TruthModel::Planner}) {
    t.model = m;
    const long allocations = [&](auto&& plant) {
      sim::ThrusterActuator act(thr, sc::SpacecraftParams{}, 3);
      sim::GaussMarkovNavigation g(nav, 4);
      sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
      g_allocations = 0;
      g_counting = true;
      plant.reset(x0, 0.0);
      sc::Control u = sc::Control::Zero();
      for (int k = 0; k < 200; ++k) {
        const sc::State est = g.estimate(plant.state(), plant.time_s());
        u[0] = -0.01 * est[sc::kPos] - 0.5 * est[sc::kVel];
        u[1] = 0.003;
        u[3] = 1e-3;
        sim::fly_period(plant, act, u, 1.0, pieces);
      }
      act.reset(5);
      g.reset(6);
      g_counting = false;
      EXPECT_TRUE(plant.state().allFinite());
      return g_allocations.load();
    }(sim::TruthPlant<sc::Hcw>(t, sc::SpacecraftParams{}, sc::ModelOptions{}, hcw));
    EXPECT_EQ(allocations, 0) << sim::truth_model_name(m);
  }
}
