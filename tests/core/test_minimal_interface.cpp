// Instantiates the planner with stand-in types that have exactly the documented interface of
// concepts.hpp and nothing more (no Eigen, no arithmetic on State or Control).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "sbmpo/planner.hpp"

namespace {

// State: position on a line [m] and a step counter; only operator[] is needed by the planner.
struct MinState {
  std::array<double, 2> v{};
  double operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
};
struct MinControl {
  double a = 0.0;
};

struct MinModel {
  bool propagate(const MinState& x, const MinControl& u, double dt_s, MinState& next) const {
    next.v[0] = x.v[0] + u.a * dt_s;
    next.v[1] = x.v[1] + 1.0;
    return next.v[0] > -5.0;  // a wall at -5 m
  }
  bool is_valid(const MinState& x) const { return x.v[0] > -5.0; }
};
struct MinHeuristic {
  double target;
  double operator()(const MinState& x) const {
    const double d = target - x.v[0];
    return d > 0 ? d : -d;
  }
};
struct MinGoal {
  double target;
  bool contains(const MinState& x) const { return x[0] > target - 0.25 && x[0] < target + 0.25; }
};
struct MinCost {
  double operator()(const MinState& a, const MinControl&, const MinState& b, double) const {
    const double d = b.v[0] - a.v[0];
    return d > 0 ? d : -d;
  }
};
struct MinSampler {
  std::uint64_t s = 0;
  void reset(std::uint64_t seed) { s = seed; }
  void operator()(const MinState&, std::uint32_t, int k, int, MinControl& out) {
    out.a = (k == 0) ? 1.0 : -1.0;
  }
};

}  // namespace

TEST(MinimalInterface, PlansWithOnlyTheDocumentedInterface) {
  sbmpo::Params p;
  p.step_s = 0.5;
  p.samples_per_expansion = 2;
  p.max_nodes = 1000;
  p.grid(0, 0, 0.1);
  sbmpo::Planner<MinState, MinControl, MinModel, MinHeuristic, MinGoal, MinCost, MinSampler> planner(
      MinModel{}, MinHeuristic{3.0}, MinCost{}, MinSampler{}, p);
  const MinGoal goal{3.0};
  const auto& r = planner.plan(MinState{}, goal);
  ASSERT_EQ(r.status, sbmpo::Status::Solved);
  EXPECT_NEAR(r.cost, 3.0, 1e-12);
  ASSERT_EQ(r.states.size(), 7u);
  EXPECT_TRUE(goal.contains(r.states.back()));
  for (const auto& u : r.controls) EXPECT_EQ(u.a, 1.0);
}

TEST(MinimalInterface, TraitsRejectTypesMissingARequirement) {
  struct NoValid {
    bool propagate(const MinState&, const MinControl&, double, MinState&) const { return true; }
  };
  struct NoPropagate {
    bool is_valid(const MinState&) const { return true; }
  };
  struct NoReset {
    void operator()(const MinState&, std::uint32_t, int, int, MinControl&) {}
  };
  static_assert(!sbmpo::detail::has_is_valid<NoValid, MinState>::value, "");
  static_assert(!sbmpo::detail::has_propagate<NoPropagate, MinState, MinControl>::value, "");
  static_assert(sbmpo::detail::has_propagate<MinModel, MinState, MinControl>::value, "");
  static_assert(!sbmpo::detail::has_reset<NoReset>::value, "");
  static_assert(sbmpo::detail::has_sample<MinSampler, MinState, MinControl>::value, "");
  static_assert(!sbmpo::detail::has_contains<MinHeuristic, MinState>::value, "");
  static_assert(sbmpo::detail::has_edge_cost<MinCost, MinState, MinControl>::value, "");
  static_assert(!sbmpo::detail::has_subscript<MinControl>::value, "");
  SUCCEED();
}
