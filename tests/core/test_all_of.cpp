// sbmpo::AllOf: a checker made of checkers. Minimal stand-ins with exactly the documented
// interface (and nothing more) prove what is required; counters prove the short-circuit order
// and the fallbacks; the spacecraft model proves the control-aware overload reaches a part.
#include <gtest/gtest.h>

#include "sbmpo/constraints.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::State;

// Exactly the two required members.
struct Minimal {
  bool ok = true;
  mutable int states = 0, edges = 0;
  bool state_valid(const State&) const noexcept {
    ++states;
    return ok;
  }
  bool edge_valid(const State&, const State&, double) const noexcept {
    ++edges;
    return ok;
  }
};

// The required members plus every optional one, each counted.
struct Full {
  mutable int edges = 0, edges_u = 0, free = 0, free_u = 0;
  bool state_valid(const State&) const noexcept { return true; }
  bool edge_valid(const State&, const State&, double) const noexcept {
    ++edges;
    return true;
  }
  bool edge_valid(const State&, const Control& u, const State&, double) const noexcept {
    ++edges_u;
    return u[0] >= 0.0;  // a "plume" rule: no thrust along -x
  }
  bool edge_collision_free(const State&, const State&, double) const noexcept {
    ++free;
    return true;
  }
  bool edge_collision_free(const State&, const Control& u, const State&, double) const noexcept {
    ++free_u;
    return u[0] >= 0.0;
  }
};

State rest() {
  State x = State::Zero();
  x[sc::kQuat] = 1.0;
  return x;
}

TEST(AllOf, EveryPartMustAgreeAndTheFirstNoStops) {
  sbmpo::AllOf<Minimal, Minimal, Minimal> all;
  all.get<1>().ok = false;
  const State x = rest();
  EXPECT_FALSE(all.state_valid(x));
  EXPECT_EQ(all.get<0>().states, 1);
  EXPECT_EQ(all.get<1>().states, 1);
  EXPECT_EQ(all.get<2>().states, 0) << "short-circuit: the third is never asked";
  EXPECT_FALSE(all.edge_valid(x, x, 1.0));
  EXPECT_EQ(all.get<2>().edges, 0);
  all.get<1>().ok = true;
  EXPECT_TRUE(all.state_valid(x));
  EXPECT_TRUE(all.edge_valid(x, x, 1.0));
  EXPECT_EQ(all.get<2>().edges, 1);
  EXPECT_TRUE(sbmpo::AllOf<>{}.state_valid(x));  // no parts: everything is valid
  static_assert(decltype(all)::size() == 3);
  // Copies and moves are copies and moves, also with one part.
  sbmpo::AllOf<Minimal> one{Minimal{}};
  sbmpo::AllOf<Minimal> copy = one;
  sbmpo::AllOf<Minimal> moved(std::move(copy));
  EXPECT_TRUE(moved.state_valid(x));
}

TEST(AllOf, OptionalMembersFallBackAsDocumented) {
  sbmpo::AllOf<Minimal, Full> all;
  const State x = rest();
  Control u = Control::Zero();
  // The control-aware edge: Full's own overload, Minimal's 3-argument one.
  EXPECT_TRUE(all.edge_valid(x, u, x, 1.0));
  EXPECT_EQ(all.get<0>().edges, 1);
  EXPECT_EQ(all.get<1>().edges_u, 1);
  EXPECT_EQ(all.get<1>().edges, 0);
  // Collision-free: Full's, and Minimal's edge_valid.
  EXPECT_TRUE(all.edge_collision_free(x, x, 1.0));
  EXPECT_EQ(all.get<1>().free, 1);
  EXPECT_EQ(all.get<0>().edges, 2);
  EXPECT_TRUE(all.edge_collision_free(x, u, x, 1.0));
  EXPECT_EQ(all.get<1>().free_u, 1);
  u[0] = -1.0;
  EXPECT_FALSE(all.edge_valid(x, u, x, 1.0));
  EXPECT_FALSE(all.edge_collision_free(x, u, x, 1.0));
}

// The spacecraft model asks a composite through the control-aware overloads: a rule that needs
// the edge's control works inside propagate() and propagate_connection().
TEST(AllOf, TheModelPassesTheControl) {
  using Checker = sbmpo::AllOf<Minimal, Full>;
  static_assert(sc::detail::has_edge_valid_u<Checker>::value);
  static_assert(sc::detail::has_edge_collision_free_u<Checker>::value);
  const sc::SpacecraftModel<Checker> model(sc::SpacecraftParams{}, Checker{});
  State next;
  Control push = Control::Zero(), back = Control::Zero();
  push[0] = 1.0;
  back[0] = -1.0;
  EXPECT_TRUE(model.propagate(rest(), push, 1.0, next));
  EXPECT_FALSE(model.propagate(rest(), back, 1.0, next));
  EXPECT_FALSE(model.propagate_connection(rest(), back, 1.0, next));
  EXPECT_EQ(model.checker().get<1>().edges_u, 2);
  EXPECT_EQ(model.checker().get<1>().free_u, 1);
  EXPECT_TRUE(model.is_valid(rest()));
  // A plain checker without the overload still works through the model (3-argument call).
  const sc::SpacecraftModel<Minimal> plain(sc::SpacecraftParams{}, Minimal{});
  EXPECT_TRUE(plain.propagate(rest(), back, 1.0, next));
  EXPECT_EQ(plain.checker().edges, 1);
}

}  // namespace
