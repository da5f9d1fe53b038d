#pragma once
//! @file concepts.hpp
//! The extension points of the planner, documented in one place and checked at compile time.
//!
//! `sbmpo::Planner<State, Control, Model, Heuristic, Goal, Cost, Sampler, Connector, GridPolicy>`
//! (or `sbmpo::PlannerFor<Traits>`, with the types as members of one traits struct) is a
//! template. Every
//! user-supplied type is called directly (no virtual calls). Each requirement below is checked
//! by a `static_assert` in `Planner` whose message names the requirement, e.g.
//! "Model must provide: bool propagate(const State&, const Control&, double, State&) const".
//!
//! ### State and Control
//! Any copyable, default-constructible, trivially destructible type. The planner never does arithmetic on them. It reads
//! the state dimensions chosen for the implicit grid through `state[i]` (any type convertible to
//! `double`). `Eigen::Matrix<double, N, 1>` and `std::array<double, N>` both qualify.
//!
//! ### Model
//! @code
//! struct MyModel {
//!   // Integrate one planning step of dt_s seconds from `x` with `u` held constant, and write the
//!   // resulting state to `next`. Return false when the edge is invalid anywhere along the step
//!   // (collision, state bounds, imminent collision). Must not throw or allocate.
//!   bool propagate(const State& x, const Control& u, double dt_s, State& next) const;
//!   // True when `x` itself is admissible (used for the start state).
//!   bool is_valid(const State& x) const;
//!   // Optional: used instead of propagate() for the edges of an analytic connection (Connector),
//!   // e.g. to skip rules that only concern vertices still to be expanded.
//!   bool propagate_connection(const State& x, const Control& u, double dt_s, State& next) const;
//! };
//! @endcode
//!
//! ### Heuristic
//! @code
//! struct MyHeuristic {
//!   // Estimate of the cost-to-go from `x` to the goal, in the units of the Cost. Must be >= 0.
//!   // An admissible (never overestimating) heuristic keeps A* optimal over the sampled graph.
//!   double operator()(const State& x) const;
//!   // Optional: called by Planner::set_goal() with the goal every plan aims at.
//!   void set_goal(const Goal& goal);
//!   // Optional: called at the start of every plan() with its start, inside the timed part and
//!   // before the first estimate (to precompute for this plan; must not allocate or throw).
//!   void prepare(const State& start) noexcept;
//! };
//! @endcode
//!
//! ### Goal
//! @code
//! struct MyGoal {
//!   bool contains(const State& x) const;  // true inside the goal region
//! };
//! @endcode
//!
//! ### Cost (default: sbmpo::ElapsedTimeCost)
//! @code
//! struct MyCost {
//!   // Non-negative cost of the edge from `from` to `to` under control `u` over dt_s seconds.
//!   double operator()(const State& from, const Control& u, const State& to, double dt_s) const;
//! };
//! @endcode
//!
//! ### Sampler (default: sbmpo::UniformBoxSampler)
//! @code
//! struct MySampler {
//!   // Restart the sample sequence. The same seed must give the same sequence.
//!   void reset(std::uint64_t seed);
//!   // Write the k-th of n controls (0 <= k < n) for expanding vertex `node_id` at state `from`.
//!   void operator()(const State& from, std::uint32_t node_id, int k, int n, Control& out);
//!   // Or, instead, also choose the edge's duration (s, > 0; the planner's step_s otherwise):
//!   void operator()(const State& from, std::uint32_t node_id, int k, int n, Control& out,
//!                   double& dt_s);
//! };
//! @endcode
//!
//! ### Connector (optional; default sbmpo::NoConnector)
//! The analytic expansion of Hybrid A* and kinodynamic A*: from a selected vertex, propose a
//! short open-loop control sequence that reaches the goal directly. The planner integrates it
//! through Model::propagate (so validity and the returned states stay the model's own), accepts
//! it only if every edge is valid and the final state is in the goal, and then stops.
//! @code
//! struct MyConnector {
//!   // Write up to `capacity` (control, duration) pairs taking `from` to the goal; return how many
//!   // were written, or 0 to decline (e.g. too far from the goal). Durations are in seconds, > 0.
//!   int operator()(const State& from, Control* controls, double* durations_s, int capacity);
//!   // Optional: called at the start of every plan (so a plan depends only on its inputs).
//!   void reset(std::uint64_t seed);
//!   // Optional: called by Planner::set_goal().
//!   void set_goal(const Goal& goal);
//! };
//! @endcode
//!
//! ### GridPolicy (optional; default sbmpo::UniformGrid)
//! Chooses the implicit grid's resolution per state: a state at level L is keyed on cells 2^L
//! times the configured size (and cells of different levels never merge), e.g. coarse far from
//! the goal and fine near it.
//! @code
//! struct MyGridPolicy {
//!   int level(const State& x) const;  // 0 (finest) to 30
//! };
//! @endcode

#include <cstdint>

#include "sbmpo/config.hpp"
#include <type_traits>
#include <utility>

namespace sbmpo {
namespace detail {

template <class...>
using void_t = void;

template <class M, class S, class C, class = void>
struct has_propagate : std::false_type {};
template <class M, class S, class C>
struct has_propagate<M, S, C,
                     void_t<decltype(std::declval<const M&>().propagate(
                         std::declval<const S&>(), std::declval<const C&>(), 0.0,
                         std::declval<S&>()))>>
    : std::is_convertible<decltype(std::declval<const M&>().propagate(
                              std::declval<const S&>(), std::declval<const C&>(), 0.0,
                              std::declval<S&>())),
                          bool> {};

template <class M, class S, class C, class = void>
struct has_propagate_connection : std::false_type {};
template <class M, class S, class C>
struct has_propagate_connection<M, S, C,
                                void_t<decltype(std::declval<const M&>().propagate_connection(
                                    std::declval<const S&>(), std::declval<const C&>(), 0.0,
                                    std::declval<S&>()))>> : std::true_type {};

template <class M, class S, class = void>
struct has_is_valid : std::false_type {};
template <class M, class S>
struct has_is_valid<M, S, void_t<decltype(std::declval<const M&>().is_valid(std::declval<const S&>()))>>
    : std::is_convertible<decltype(std::declval<const M&>().is_valid(std::declval<const S&>())),
                          bool> {};

template <class H, class S, class = void>
struct has_estimate : std::false_type {};
template <class H, class S>
struct has_estimate<H, S, void_t<decltype(std::declval<const H&>()(std::declval<const S&>()))>>
    : std::is_convertible<decltype(std::declval<const H&>()(std::declval<const S&>())), double> {};

template <class G, class S, class = void>
struct has_contains : std::false_type {};
template <class G, class S>
struct has_contains<G, S, void_t<decltype(std::declval<const G&>().contains(std::declval<const S&>()))>>
    : std::is_convertible<decltype(std::declval<const G&>().contains(std::declval<const S&>())),
                          bool> {};

template <class F, class S, class C, class = void>
struct has_edge_cost : std::false_type {};
template <class F, class S, class C>
struct has_edge_cost<F, S, C,
                     void_t<decltype(std::declval<const F&>()(
                         std::declval<const S&>(), std::declval<const C&>(),
                         std::declval<const S&>(), 0.0))>>
    : std::is_convertible<decltype(std::declval<const F&>()(std::declval<const S&>(),
                                                            std::declval<const C&>(),
                                                            std::declval<const S&>(), 0.0)),
                          double> {};

template <class Sm, class = void>
struct has_reset : std::false_type {};
template <class Sm>
struct has_reset<Sm, void_t<decltype(std::declval<Sm&>().reset(std::uint64_t{0}))>> : std::true_type {};

template <class Sm, class S, class C, class = void>
struct has_sample : std::false_type {};
template <class Sm, class S, class C>
struct has_sample<Sm, S, C,
                  void_t<decltype(std::declval<Sm&>()(std::declval<const S&>(), std::uint32_t{0}, 0,
                                                      0, std::declval<C&>()))>> : std::true_type {};

template <class Cn, class S, class C, class = void>
struct has_connect : std::false_type {};
template <class Cn, class S, class C>
struct has_connect<Cn, S, C,
                   void_t<decltype(std::declval<Cn&>()(std::declval<const S&>(),
                                                       std::declval<C*>(), std::declval<double*>(),
                                                       0))>>
    : std::is_convertible<decltype(std::declval<Cn&>()(std::declval<const S&>(),
                                                       std::declval<C*>(),
                                                       std::declval<double*>(), 0)),
                          int> {};

template <class Sm, class S, class C, class = void>
struct has_sample_duration : std::false_type {};
template <class Sm, class S, class C>
struct has_sample_duration<Sm, S, C,
                           void_t<decltype(std::declval<Sm&>()(std::declval<const S&>(),
                                                               std::uint32_t{0}, 0, 0,
                                                               std::declval<C&>(),
                                                               std::declval<double&>()))>>
    : std::true_type {};

template <class T, class G, class = void>
struct has_set_goal : std::false_type {};
template <class T, class G>
struct has_set_goal<T, G, void_t<decltype(std::declval<T&>().set_goal(std::declval<const G&>()))>>
    : std::true_type {};

template <class T, class S, class = void>
struct has_prepare : std::false_type {};
template <class T, class S>
struct has_prepare<T, S, void_t<decltype(std::declval<T&>().prepare(std::declval<const S&>()))>>
    : std::true_type {};

template <class Gp, class S, class = void>
struct has_level : std::false_type {};
template <class Gp, class S>
struct has_level<Gp, S, void_t<decltype(static_cast<int>(std::declval<const Gp&>().level(std::declval<const S&>())))>>
    : std::true_type {};

template <class S, class = void>
struct has_subscript : std::false_type {};
template <class S>
struct has_subscript<S, void_t<decltype(static_cast<double>(std::declval<const S&>()[0]))>>
    : std::true_type {};

}  // namespace detail

//! The default Connector: never connects.
struct NoConnector {
  template <class State, class Control>
  int operator()(const State&, Control*, double*, int) noexcept {
    return 0;
  }
};

//! The default GridPolicy: every state at level 0 (one resolution everywhere).
struct UniformGrid {
  template <class State>
  int level(const State&) const noexcept {
    return 0;
  }
};

namespace detail {
template <class T, class = void>
struct connector_type {
  using type = NoConnector;
};
template <class T>
struct connector_type<T, void_t<typename T::Connector>> {
  using type = typename T::Connector;
};
template <class T, class = void>
struct grid_policy_type {
  using type = UniformGrid;
};
template <class T>
struct grid_policy_type<T, void_t<typename T::GridPolicy>> {
  using type = typename T::GridPolicy;
};
template <class T>
using connector_of_t = typename connector_type<T>::type;
template <class T>
using grid_policy_of_t = typename grid_policy_type<T>::type;
}  // namespace detail

//! Compile-time check of every documented requirement; instantiated by Planner.
template <class State, class Control, class Model, class Heuristic, class Goal, class Cost,
          class Sampler, class Connector = NoConnector, class GridPolicy = UniformGrid>
struct check_interfaces {
  static_assert(std::is_copy_assignable<State>::value && std::is_default_constructible<State>::value,
                "State must be default-constructible and copy-assignable");
  static_assert(std::is_copy_assignable<Control>::value &&
                    std::is_default_constructible<Control>::value,
                "Control must be default-constructible and copy-assignable");
  static_assert(detail::has_subscript<State>::value,
                "State must provide: state[i] convertible to double (read for the implicit grid)");
  static_assert(detail::has_propagate<Model, State, Control>::value,
                "Model must provide: bool propagate(const State&, const Control&, double dt_s, "
                "State& next) const");
  static_assert(detail::has_is_valid<Model, State>::value,
                "Model must provide: bool is_valid(const State&) const");
  static_assert(detail::has_estimate<Heuristic, State>::value,
                "Heuristic must provide: double operator()(const State&) const");
  static_assert(detail::has_contains<Goal, State>::value,
                "Goal must provide: bool contains(const State&) const");
  static_assert(detail::has_edge_cost<Cost, State, Control>::value,
                "Cost must provide: double operator()(const State& from, const Control&, const "
                "State& to, double dt_s) const");
  static_assert(std::is_trivially_destructible<State>::value &&
                    std::is_trivially_destructible<Control>::value,
                "State and Control must be trivially destructible (fixed-size vectors are)");
  static_assert(detail::has_reset<Sampler>::value,
                "Sampler must provide: void reset(std::uint64_t seed)");
  static_assert(detail::has_sample<Sampler, State, Control>::value ||
                    detail::has_sample_duration<Sampler, State, Control>::value,
                "Sampler must provide: void operator()(const State&, std::uint32_t node_id, int k, "
                "int n, Control& out) (or the same with a last argument double& dt_s)");
  static_assert(detail::has_connect<Connector, State, Control>::value,
                "Connector must provide: int operator()(const State& from, Control* controls, "
                "double* durations_s, int capacity)");
  static_assert(detail::has_level<GridPolicy, State>::value,
                "GridPolicy must provide: int level(const State&) const");
  static constexpr bool value = true;
};

}  // namespace sbmpo
