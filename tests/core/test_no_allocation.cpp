// plan() allocates nothing on the heap, on the first call and when the planner is reused:
// global operator new is replaced in this binary and its calls are counted during plan().
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sbmpo/models/unicycle.hpp"
#include "test_fixtures.hpp"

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

using namespace fixtures;

TEST(NoAllocation, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2) << "the replaced operator new must be in effect";
}

TEST(NoAllocation, PlanAllocatesNothingAndPlannerIsReusable) {
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), di3_params());
  const auto goal = di3_goal();
  for (int round = 0; round < 3; ++round) {
    DI3::State s = di3_start();
    s[0] += round;  // a different problem each round
    g_allocations = 0;
    g_counting = true;
    const auto& r = planner.plan(s, goal);
    g_counting = false;
    EXPECT_TRUE(r.solved()) << round;
    EXPECT_GT(r.nodes, 100);
    EXPECT_EQ(g_allocations.load(), 0) << "round " << round;
  }
}

TEST(NoAllocation, FailedAndLimitedPlansAllocateNothingEither) {
  auto p = di3_params();
  p.max_iterations = 50;
  Planner3<> planner(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
  g_allocations = 0;
  g_counting = true;
  const auto first = planner.plan(di3_start(), di3_goal()).status;
  DI3::State bad = di3_start();
  bad[0] = NAN;
  const auto st = planner.plan(bad, di3_goal()).status;
  g_counting = false;
  EXPECT_EQ(first, sbmpo::Status::IterationLimit);
  EXPECT_EQ(st, sbmpo::Status::InvalidStart);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(NoAllocation, UnicyclePlanAllocatesNothing) {
  using namespace sbmpo::models;
  const Table1Scenario sc;
  sbmpo::Params p;
  p.step_s = sc.step_s;
  p.samples_per_expansion = 8;
  p.max_nodes = 100000;
  p.grid(0, 0, 0.1).grid(1, 1, 0.1).grid(2, 2, 0.2);
  using S = sbmpo::UniformBoxSampler<Unicycle::Control>;
  sbmpo::Planner<Unicycle::State, Unicycle::Control, Unicycle, PlanarDistanceHeuristic, PlanarDiscGoal,
                 PlanarPathLength, S>
      planner(sc.model, {sc.goal.goal_x_m, sc.goal.goal_y_m, sc.goal.goal_radius_m}, {},
              S(Unicycle::Control(0, -1), Unicycle::Control(1, 1)), p);
  g_allocations = 0;
  g_counting = true;
  const bool ok = planner.plan(sc.start, sc.goal).solved();
  g_counting = false;
  EXPECT_TRUE(ok);
  EXPECT_EQ(g_allocations.load(), 0);
}
