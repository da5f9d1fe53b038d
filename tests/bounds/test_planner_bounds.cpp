// The flight-software review's blockers on the library (issue 18), each with a test:
//  - bad settings are never reported as success: NaN / negative time weights, a NaN quaternion
//    tolerance, an objective outside the enumeration, model.substeps beyond the bound, a goal
//    handed to set_goal() that its validate() refuses;
//  - the Replanner never adopts part of a plan and reports solved();
//  - the injectable clock is the one plan() reads;
//  - sizes of the public planner types, and plan() / the core's set_params() + plan() on a
//    32 KiB thread stack;
//  - the root node's control is initialised (Control::Zero()): same plan as before.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>

#include <pthread.h>

#include "../core/test_fixtures.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"
#include "sbmpo/spacecraft/replanner.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

sc::RendezvousSettings quick() {
  sc::RendezvousSettings s;
  s.max_iterations = 20000;
  s.time_budget_s = 0.0;
  return s;
}

const char* configure_error(const sc::RendezvousSettings& s) {
  static sc::RendezvousPlanner<> p;  // large-ish: reused
  const sbmpo::Status st = p.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s);
  return st == sbmpo::Status::Ok ? nullptr : p.invalid_parameter();
}

//! The sanitizers pad every stack frame with red zones (several times the frame itself), so the
//! 32 KiB bound is the Release build's; under AddressSanitizer the same code gets 8x the stack.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kSanitizerStackScale = 8;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::size_t kSanitizerStackScale = 8;
#else
constexpr std::size_t kSanitizerStackScale = 1;
#endif
#else
constexpr std::size_t kSanitizerStackScale = 1;
#endif

//! Runs `f` on a thread whose whole stack is `bytes` (scaled under the sanitizers, see above).
template <class F>
bool on_small_stack(std::size_t bytes, F f) {
  bytes *= kSanitizerStackScale;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  if (pthread_attr_setstacksize(&attr, bytes) != 0) return false;
  pthread_t th;
  struct Box {
    F* f;
  } box{&f};
  const auto entry = [](void* p) -> void* {
    (*static_cast<Box*>(p)->f)();
    return nullptr;
  };
  if (pthread_create(&th, &attr, entry, &box) != 0) return false;
  pthread_join(th, nullptr);
  pthread_attr_destroy(&attr);
  return true;
}

}  // namespace

TEST(PlannerBounds, BadSettingsAreNeverOk) {
  EXPECT_EQ(configure_error(quick()), nullptr);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*set)(sc::RendezvousSettings&);
    const char* field;
  };
  const Case cases[] = {
      {[](sc::RendezvousSettings& s) { s.distance_time_weight_mps = std::numeric_limits<double>::quiet_NaN(); },
       "distance_time_weight_mps"},
      {[](sc::RendezvousSettings& s) { s.distance_time_weight_mps = -1.0; }, "distance_time_weight_mps"},
      {[](sc::RendezvousSettings& s) { s.fuel_time_weight_mps2 = std::numeric_limits<double>::quiet_NaN(); },
       "fuel_time_weight_mps2"},
      {[](sc::RendezvousSettings& s) { s.fuel_time_weight_mps2 = -1e-4; }, "fuel_time_weight_mps2"},
      {[](sc::RendezvousSettings& s) { s.model.quat_norm_tolerance = std::numeric_limits<double>::quiet_NaN(); },
       "model.quat_norm_tolerance"},
      {[](sc::RendezvousSettings& s) { s.objective = static_cast<sc::Objective>(7); }, "objective"},
      {[](sc::RendezvousSettings& s) { s.model.substeps = INT_MAX; }, "model.substeps"},
      {[](sc::RendezvousSettings& s) { s.model.substeps = sc::limits::kMaxModelSubsteps + 1; }, "model.substeps"},
  };
  (void)nan;
  for (const Case& c : cases) {
    sc::RendezvousSettings s = quick();
    c.set(s);
    const char* e = configure_error(s);
    ASSERT_NE(e, nullptr) << c.field;
    EXPECT_STREQ(e, c.field);
  }
}

TEST(PlannerBounds, UnusableGoalGivenToSetGoalIsRefusedByPlan) {
  sc::RendezvousPlanner<> p;
  ASSERT_EQ(p.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, quick()), sbmpo::Status::Ok);
  sc::GoalRegion bad = sc::paper_goal();
  bad.position_m[0] = std::numeric_limits<double>::quiet_NaN();
  p.set_goal(bad);
  const auto& r = p.plan(sc::paper_start_state());
  EXPECT_EQ(r.status, sbmpo::Status::InvalidParameters);
  ASSERT_NE(r.invalid_parameter, nullptr);
  EXPECT_STREQ(r.invalid_parameter, bad.validate());
  p.set_goal(sc::paper_goal());  // a usable goal again: plans again
  EXPECT_TRUE(p.plan(sc::paper_start_state()).solved());
}

TEST(PlannerBounds, ReplannerNeverAdoptsATruncatedPlan) {
  sc::RendezvousPlanner<> p;
  ASSERT_EQ(p.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, quick()), sbmpo::Status::Ok);
  sc::Replanner<> small(p, 5);
  const auto& r = small.plan(sc::paper_start_state());
  ASSERT_TRUE(r.solved());
  ASSERT_GT(r.controls.size(), 5u);
  EXPECT_FALSE(small.last_adopted());
  EXPECT_FALSE(small.solved()) << "a plan of " << r.controls.size() << " controls adopted in 5";
  EXPECT_TRUE(small.controls().empty());
  sc::Replanner<> big(p);
  big.plan(sc::paper_start_state());
  EXPECT_TRUE(big.solved());
  EXPECT_TRUE(big.last_adopted());
  EXPECT_EQ(big.controls().size(), p.plan(sc::paper_start_state()).controls.size());
}

namespace {
double g_fake_now_s = 0.0;
double fake_clock(void*) { return g_fake_now_s += 1.0; }  // one second per call
}  // namespace

TEST(PlannerBounds, TheInjectedClockIsTheOnePlanReads) {
  fixtures::Planner3<> p(fixtures::DI3{}, fixtures::di3_heuristic(), sbmpo::ElapsedTimeCost{}, fixtures::di3_sampler(),
                         fixtures::di3_params());
  sbmpo::Params params = fixtures::di3_params();
  params.time_budget_s = 10.0;  // ten fake seconds: about ten expansions
  ASSERT_EQ(p.set_params(params), sbmpo::Status::Ok);
  p.set_goal(fixtures::di3_goal());
  p.set_clock(&fake_clock);
  const auto& r = p.plan(fixtures::di3_start());
  EXPECT_EQ(r.status, sbmpo::Status::TimeLimit);
  EXPECT_LE(r.iterations, 12);
  EXPECT_GE(r.planning_time_s, 10.0);
}

TEST(PlannerBounds, SizesOfThePublicPlannerTypes) {
  using R = sc::RendezvousPlanner<>;
  using Core = fixtures::Planner3<>;
  std::printf("sizeof: core Planner (3-axis double integrator) %zu B, RendezvousPlanner %zu B, its PlannerT %zu B "
              "(ApproachConnector %zu B of it), Replanner %zu B, Result %zu B\n",
              sizeof(Core), sizeof(R), sizeof(R::PlannerT<R::TimeHeuristic, sbmpo::ElapsedTimeCost>),
              sizeof(sc::ApproachConnector<sc::FreeSpace>), sizeof(sc::Replanner<>), sizeof(R::ResultType));
  // The documented bounds (README, "Flight code"): the connector's fixed arrays live in its
  // object (guidance/approach_connector.hpp); RendezvousPlanner holds its planners on the heap.
  EXPECT_LE(sizeof(Core), 4096u);
  EXPECT_LE(sizeof(R), 2048u);
  EXPECT_LE(sizeof(sc::Replanner<>), 512u);
}

TEST(PlannerBounds, CorePlannerConfiguresAndPlansOn32KiBStack) {
  bool solved = false;
  ASSERT_TRUE(on_small_stack(32 * 1024, [&] {
    fixtures::Planner3<> p(fixtures::DI3{}, fixtures::di3_heuristic(), sbmpo::ElapsedTimeCost{},
                           fixtures::di3_sampler(), fixtures::di3_params());
    if (p.set_params(fixtures::di3_params()) != sbmpo::Status::Ok) return;
    p.set_goal(fixtures::di3_goal());
    solved = p.plan(fixtures::di3_start()).solved();
  }));
  EXPECT_TRUE(solved);
}

TEST(PlannerBounds, RendezvousPlanRunsOn32KiBStack) {
  sc::RendezvousPlanner<> p;  // configured here: configure() needs more (the connector, see README)
  ASSERT_EQ(p.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, quick()), sbmpo::Status::Ok);
  const double expect = p.plan(sc::paper_start_state()).cost;
  double cost = -1.0;
  ASSERT_TRUE(on_small_stack(32 * 1024, [&] { cost = p.plan(sc::paper_start_state()).cost; }));
  EXPECT_EQ(cost, expect);
}
