#pragma once
//! @file constraints.hpp
//! Composable constraint checkers for models that ask a Checker about states and edges (the
//! spacecraft model, spacecraft/dynamics/model.hpp): `sbmpo::AllOf<C1, C2, ...>` is a checker
//! made of checkers. Generic: it knows nothing about the state it is asked about.

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace sbmpo {

namespace detail::constraints {
template <class C, class S, class = void>
struct has_state_valid : std::false_type {};
template <class C, class S>
struct has_state_valid<C, S, std::void_t<decltype(static_cast<bool>(
                                 std::declval<const C&>().state_valid(std::declval<const S&>())))>>
    : std::true_type {};
template <class C, class S, class = void>
struct has_edge_valid : std::false_type {};
template <class C, class S>
struct has_edge_valid<C, S, std::void_t<decltype(static_cast<bool>(std::declval<const C&>().edge_valid(
                                std::declval<const S&>(), std::declval<const S&>(), 0.0)))>>
    : std::true_type {};
template <class C, class S, class U, class = void>
struct has_edge_valid_u : std::false_type {};
template <class C, class S, class U>
struct has_edge_valid_u<C, S, U, std::void_t<decltype(static_cast<bool>(std::declval<const C&>().edge_valid(
                                     std::declval<const S&>(), std::declval<const U&>(),
                                     std::declval<const S&>(), 0.0)))>> : std::true_type {};
template <class C, class S, class = void>
struct has_collision_free : std::false_type {};
template <class C, class S>
struct has_collision_free<C, S, std::void_t<decltype(static_cast<bool>(std::declval<const C&>().edge_collision_free(
                                    std::declval<const S&>(), std::declval<const S&>(), 0.0)))>>
    : std::true_type {};
template <class C, class S, class U, class = void>
struct has_collision_free_u : std::false_type {};
template <class C, class S, class U>
struct has_collision_free_u<
    C, S, U, std::void_t<decltype(static_cast<bool>(std::declval<const C&>().edge_collision_free(
                 std::declval<const S&>(), std::declval<const U&>(), std::declval<const S&>(), 0.0)))>>
    : std::true_type {};

template <class C, class S>
constexpr void check_checker() noexcept {
  static_assert(has_state_valid<C, S>::value,
                "AllOf: every checker must provide bool state_valid(const State&) const");
  static_assert(has_edge_valid<C, S>::value,
                "AllOf: every checker must provide bool edge_valid(const State& from, const State& "
                "to, double dt_s) const");
}

// One checker's answer to each question, with the documented fallbacks.
template <class C, class S>
bool edge_valid(const C& c, const S& from, const S& to, double dt) noexcept {
  return static_cast<bool>(c.edge_valid(from, to, dt));
}
template <class C, class S, class U>
bool edge_valid(const C& c, const S& from, const U& u, const S& to, double dt) noexcept {
  if constexpr (has_edge_valid_u<C, S, U>::value) {
    return static_cast<bool>(c.edge_valid(from, u, to, dt));
  } else {
    return static_cast<bool>(c.edge_valid(from, to, dt));
  }
}
template <class C, class S>
bool collision_free(const C& c, const S& from, const S& to, double dt) noexcept {
  if constexpr (has_collision_free<C, S>::value) {
    return static_cast<bool>(c.edge_collision_free(from, to, dt));
  } else {
    return static_cast<bool>(c.edge_valid(from, to, dt));
  }
}
template <class C, class S, class U>
bool collision_free(const C& c, const S& from, const U& u, const S& to, double dt) noexcept {
  if constexpr (has_collision_free_u<C, S, U>::value) {
    return static_cast<bool>(c.edge_collision_free(from, u, to, dt));
  } else if constexpr (has_collision_free<C, S>::value) {
    return static_cast<bool>(c.edge_collision_free(from, to, dt));
  } else {
    return edge_valid(c, from, u, to, dt);
  }
}
}  // namespace detail::constraints

//! A checker made of checkers: a state or an edge is valid when every part says so. The parts
//! are asked in order and the first "no" ends the question (put the cheap, selective ones first).
//!
//! Each part `C` must provide, callable on a const object (checked by static_assert when the
//! composite is first asked):
//! @code
//! struct MyChecker {
//!   bool state_valid(const State& x) const noexcept;
//!   bool edge_valid(const State& from, const State& to, double dt_s) const noexcept;
//!   // optional, each with its fallback when absent:
//!   bool edge_collision_free(const State& from, const State& to, double dt_s) const noexcept;
//!       // -> edge_valid(from, to, dt_s). The test without search-pruning rules (eq. 10).
//!   bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept;
//!       // -> edge_valid(from, to, dt_s). For rules that need the edge's control (plumes).
//!   bool edge_collision_free(const State& from, const Control& u, const State& to,
//!                            double dt_s) const noexcept;
//!       // -> edge_collision_free(from, to, dt_s) -> edge_valid(from, u, to, dt_s).
//! };
//! @endcode
//! AllOf itself provides all five, so a model calls the control-aware ones whenever it can
//! (SpacecraftModel does). The parts are held by value: a part that owns large data should be
//! a cheap handle to it (ObstacleField is). Every call is noexcept: a part that throws ends the
//! program, as flight code requires. AllOf<> (no parts) accepts everything.
template <class... Checkers>
class AllOf {
 public:
  AllOf() = default;
  //! One argument per part, in order (copied or moved into place).
  template <class First, class... Rest,
            class = std::enable_if_t<1 + sizeof...(Rest) == sizeof...(Checkers) &&
                                     !std::is_same_v<std::decay_t<First>, AllOf>>>
  explicit AllOf(First&& first, Rest&&... rest)
      : parts_(std::forward<First>(first), std::forward<Rest>(rest)...) {}

  template <std::size_t I>
  const auto& get() const noexcept {
    return std::get<I>(parts_);
  }
  template <std::size_t I>
  auto& get() noexcept {
    return std::get<I>(parts_);
  }
  static constexpr std::size_t size() noexcept { return sizeof...(Checkers); }

  template <class State>
  bool state_valid(const State& x) const noexcept {
    (detail::constraints::check_checker<Checkers, State>(), ...);
    return std::apply(
        [&](const auto&... c) noexcept { return (static_cast<bool>(c.state_valid(x)) && ...); }, parts_);
  }
  template <class State>
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    (detail::constraints::check_checker<Checkers, State>(), ...);
    return std::apply(
        [&](const auto&... c) noexcept {
          return (detail::constraints::edge_valid(c, from, to, dt_s) && ...);
        },
        parts_);
  }
  template <class State, class Control>
  bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    (detail::constraints::check_checker<Checkers, State>(), ...);
    return std::apply(
        [&](const auto&... c) noexcept {
          return (detail::constraints::edge_valid(c, from, u, to, dt_s) && ...);
        },
        parts_);
  }
  template <class State>
  bool edge_collision_free(const State& from, const State& to, double dt_s) const noexcept {
    (detail::constraints::check_checker<Checkers, State>(), ...);
    return std::apply(
        [&](const auto&... c) noexcept {
          return (detail::constraints::collision_free(c, from, to, dt_s) && ...);
        },
        parts_);
  }
  template <class State, class Control>
  bool edge_collision_free(const State& from, const Control& u, const State& to,
                           double dt_s) const noexcept {
    (detail::constraints::check_checker<Checkers, State>(), ...);
    return std::apply(
        [&](const auto&... c) noexcept {
          return (detail::constraints::collision_free(c, from, u, to, dt_s) && ...);
        },
        parts_);
  }

 private:
  std::tuple<Checkers...> parts_;
};

}  // namespace sbmpo
