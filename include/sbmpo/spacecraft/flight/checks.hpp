#pragma once
//! @file checks.hpp
//! Asking any Checker (model.hpp) about an executed or predicted piece of trajectory, with the
//! documented fallbacks for the optional members: the geometric edge test when the checker has
//! one (edge_collision_free: not the eq. (10) pruning rule, which is about vertices still to be
//! expanded), and the obstacle clearance when it has one.

#include <limits>
#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft::detail::flight {

template <class C, class = void>
struct has_min_clearance : std::false_type {};
template <class C>
struct has_min_clearance<C, std::void_t<decltype(static_cast<double>(
                                std::declval<const C&>().min_clearance(std::declval<const State&>())))>>
    : std::true_type {};

template <class C, class = void>
struct has_first_part : std::false_type {};
template <class C>
struct has_first_part<C, std::void_t<decltype(std::declval<const C&>().template get<0>())>> : std::true_type {};

template <class C, class = void>
struct has_checker : std::false_type {};
template <class C>
struct has_checker<C, std::void_t<decltype(std::declval<const C&>().checker())>> : std::true_type {};

//! The clearance of `s`, m: the checker's own min_clearance, or that of the first part of a
//! composite checker (sbmpo::AllOf<ObstacleField, ...>: the obstacles come first), or that of
//! the checker a wrapper refers to (checker()); +inf when none has one.
template <class C>
double clearance_of(const C& c, const State& s) noexcept {
  if constexpr (has_min_clearance<C>::value) {
    return c.min_clearance(s);
  } else if constexpr (has_first_part<C>::value) {
    return clearance_of(c.template get<0>(), s);
  } else if constexpr (has_checker<C>::value) {
    return clearance_of(c.checker(), s);
  } else {
    (void)c;
    (void)s;
    return std::numeric_limits<double>::infinity();
  }
}

//! The edge a -> b of dt seconds under the control u (body frame), by the checker's most
//! specific geometric test.
template <class C>
bool edge_ok(const C& c, const State& a, const Control& u, const State& b, double dt) noexcept {
  if constexpr (spacecraft::detail::has_edge_collision_free_u<C>::value) {
    return static_cast<bool>(c.edge_collision_free(a, u, b, dt));
  } else if constexpr (spacecraft::detail::has_edge_collision_free<C>::value) {
    return static_cast<bool>(c.edge_collision_free(a, b, dt));
  } else if constexpr (spacecraft::detail::has_edge_valid_u<C>::value) {
    return static_cast<bool>(c.edge_valid(a, u, b, dt));
  } else {
    return static_cast<bool>(c.edge_valid(a, b, dt));
  }
}

//! True when the obstacles (the checker, or the first part of a composite one) reject `s`.
template <class C>
bool obstacles_reject(const C& c, const State& s) noexcept {
  if constexpr (has_first_part<C>::value) return !c.template get<0>().state_valid(s);
  else return !c.state_valid(s);
}

//! True when the obstacles (the checker, or the first part of a composite one) reject the edge.
template <class C>
bool obstacles_reject_edge(const C& c, const State& a, const Control& u, const State& b, double dt) noexcept {
  if constexpr (has_first_part<C>::value) return !edge_ok(c.template get<0>(), a, u, b, dt);
  else return !edge_ok(c, a, u, b, dt);
}

}  // namespace sbmpo::spacecraft::detail::flight
