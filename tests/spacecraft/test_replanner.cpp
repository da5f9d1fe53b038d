// Receding-horizon replanning (replanner.hpp): the rest of the plan being flown warm-starts the
// next plan. From a state on the plan, the warm start is valid to the goal and becomes the first
// incumbent; from a perturbed state the chain still seeds the search, which reaches the goal.
// replan() allocates nothing (operator new is counted in this binary).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sbmpo/spacecraft/replanner.hpp"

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

namespace {

sc::RendezvousSettings search_settings() {
  sc::RendezvousSettings s;
  s.analytic_connection = false;  // the warm start, not the connector, must carry the plan
  s.guided_samples = 6;
  s.samples_per_expansion = 12;
  s.corner_samples = 4;
  s.heuristic_weight = 2.0;
  s.max_iterations = 20000;
  s.time_budget_s = 0.0;
  return s;
}

//! The plan's state at time t: integrate its controls from the row before t.
sc::State state_at(const sc::Replanner<>& rp, const sc::SpacecraftModel<>& model, double t) {
  const auto& ts = rp.times_s();
  std::size_t i = 0;
  while (i + 1 < ts.size() && ts[i + 1] <= t) ++i;
  if (i + 1 >= ts.size()) return rp.states().back();
  return model.step(rp.states()[i], rp.controls()[i], t - ts[i]);
}

}  // namespace

TEST(Replanner, WarmStartFromThePlanIsTheFirstIncumbent) {
  sc::RendezvousPlanner<> planner;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{},
                              search_settings()),
            sbmpo::Status::Ok);
  sc::Replanner<> rp(planner);
  const auto& first = rp.plan(sc::paper_start_state());
  ASSERT_TRUE(first.solved());
  const double remaining = first.times_s.back() - 30.0;
  const sc::SpacecraftModel<> model;
  const sc::State x30 = state_at(rp, model, 30.0);
  g_allocations = 0;
  g_counting = true;
  const auto& r = rp.replan(x30, 30.0, 0.0);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "replan() must not allocate";
  ASSERT_TRUE(r.solved());
  EXPECT_TRUE(r.warm_started);
  EXPECT_GT(r.warm_start_vertices, 10);
  EXPECT_LE(r.times_s.back(), remaining + 1e-6) << "never worse than the rest of the old plan";
  EXPECT_DOUBLE_EQ(rp.plan_time_offset_s(), 30.0);
  EXPECT_NEAR(rp.end_time_s(), 30.0 + r.times_s.back(), 1e-9);
}

TEST(Replanner, PerturbedStateStillReachesTheGoal) {
  sc::RendezvousPlanner<> planner;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{},
                              search_settings()),
            sbmpo::Status::Ok);
  sc::Replanner<> rp(planner);
  ASSERT_TRUE(rp.plan(sc::paper_start_state()).solved());
  const sc::SpacecraftModel<> model;
  sc::State x = state_at(rp, model, 60.0);
  x[sc::kPos] += 0.8;       // a navigation / execution error
  x[sc::kVel + 1] += 0.01;
  g_allocations = 0;
  g_counting = true;
  const auto& r = rp.replan(x, 60.0, 0.0);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  ASSERT_TRUE(r.solved());
  EXPECT_GT(r.warm_start_vertices, 0);
  EXPECT_TRUE(sc::paper_goal().contains(r.states.back()));
  EXPECT_EQ(r.states.front(), x) << "the new plan starts where the chaser is";
  // The adopted plan's control at the replan time is the new plan's first control.
  sc::Control u;
  ASSERT_TRUE(rp.control_at(60.0, u));
  EXPECT_EQ(u, r.controls.front());
}
