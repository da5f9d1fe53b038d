#pragma once
//! @file traits.hpp
//! The optional members of a dynamics policy (dynamics.hpp) that the guidance reads, each
//! detected by a trait. What differs between policies in the heuristics and the connector is
//! one of these members, never the policy's type: a new policy (Schweighart-Sedwick J2, an
//! elliptic-orbit model, ...) gets the closed forms and the bounds by providing them, and a
//! policy that lacks one a piece of guidance needs fails to compile with a message naming the
//! member (require_* below).
//!
//! @code
//! struct MyDynamics {
//!   // ... the members dynamics.hpp requires ...
//!
//!   // Closed-form forced response: Γ(t) = ∫₀ᵗ Φ(τ) B dτ (B = [0; I]), so that a constant
//!   // target-frame acceleration a over t gives x(t) = Φ(t) x0 + Γ(t) a EXACTLY. Providing it
//!   // declares transition() and forcing_matrix() exact (a linear policy): the connector then
//!   // flies held-attitude segments and coast arcs of any length in closed form.
//!   Eigen::Matrix<double, 6, 3> forcing_matrix(double t_s) const;
//!
//!   // An upper bound on |natural_torque_Nm(r, q, J)| over every state, for a body whose
//!   // principal moments span `inertia_spread_kgm2` = λmax(J) − λmin(J) (N m). Read by the
//!   // admissible attitude-time bound under a rotating frame (heuristics).
//!   double natural_torque_bound_Nm(double inertia_spread_kgm2) const;
//!
//!   // An admissible lower bound on the delta-v (m/s, the integral of |thrust acceleration|)
//!   // of ANY transfer from the translational state x to x_goal, whatever its duration, under
//!   // the policy's natural motion. Read by the minimum-fuel heuristic.
//!   double delta_v_lower_bound_mps(const TranslationState& x,
//!                                  const TranslationState& x_goal) const;
//! };
//! @endcode

#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"

namespace sbmpo::spacecraft {

namespace detail {
template <class D, class = void>
struct has_forcing_matrix : std::false_type {};
template <class D>
struct has_forcing_matrix<D, std::void_t<decltype(Eigen::Matrix<double, 6, 3>(
                                 std::declval<const D&>().forcing_matrix(0.0)))>> : std::true_type {};
template <class D, class = void>
struct has_natural_torque_bound : std::false_type {};
template <class D>
struct has_natural_torque_bound<D, std::void_t<decltype(static_cast<double>(
                                       std::declval<const D&>().natural_torque_bound_Nm(0.0)))>>
    : std::true_type {};
template <class D, class = void>
struct has_delta_v_lower_bound : std::false_type {};
template <class D>
struct has_delta_v_lower_bound<
    D, std::void_t<decltype(static_cast<double>(std::declval<const D&>().delta_v_lower_bound_mps(
           std::declval<const TranslationState&>(), std::declval<const TranslationState&>())))>>
    : std::true_type {};
}  // namespace detail

//! The policy's translation has an exact closed form (forcing_matrix() above).
template <class D>
inline constexpr bool kClosedFormTranslation = detail::has_forcing_matrix<D>::value;

//! Compile-time requirement of the members a piece of guidance reads, each with a message that
//! names the member. `static_assert(require_delta_v_lower_bound<D>::value, "")` in the user.
template <class D>
struct require_delta_v_lower_bound {
  static_assert(detail::has_delta_v_lower_bound<D>::value,
                "Dynamics must provide: double delta_v_lower_bound_mps(const TranslationState& x, "
                "const TranslationState& x_goal) const (dynamics/traits.hpp), read by the "
                "minimum-fuel heuristic");
  static constexpr bool value = true;
};
template <class D>
struct require_natural_torque_bound {
  static_assert(!D::kRotatingFrame || detail::has_natural_torque_bound<D>::value,
                "Dynamics must provide: double natural_torque_bound_Nm(double "
                "inertia_spread_kgm2) const (dynamics/traits.hpp), read by the attitude-time "
                "bound under a rotating frame");
  static constexpr bool value = true;
};

}  // namespace sbmpo::spacecraft
