#pragma once
//! @file dynamics.hpp
//! The relative-motion dynamics policy of `SpacecraftModel<Checker, Dynamics>`: what the target
//! frame T does, and what it does to the chaser. The model file (model.hpp) integrates a rigid
//! body with body-frame thrust and torque in a frame T that may rotate at a constant rate; the
//! policy supplies the rest. Two implementations ship: `FreeSpace` (free_space.hpp, the paper's
//! inertial target frame) and `Hcw` (hcw.hpp, Hill-Clohessy-Wiltshire, a circular orbit). A
//! third (Schweighart-Sedwick J2, say) is one more file with the members below; the model, the
//! heuristics, the connector and the metrics read only these members.
//!
//! The state keeps its meaning under every policy (state.hpp): r and v in T, q body to T
//! (scalar first), omega the body's angular velocity relative to T, in body axes. A chaser at
//! rest in T has v = 0 and omega = 0 whatever T does. With c = frame_rate_T_radps() (the rate of
//! T relative to inertial space, in T), R = R(q) and omega_I = omega + R^T c, the model
//! integrates
//!
//!   r' = v
//!   v' = R u / m + natural_acceleration_mps2(r, v)
//!   q' = ½ q ⊗ (0, omega)
//!   omega' = J⁻¹ (tau + natural_torque_Nm(r, q, J) − omega_I × J omega_I) + omega × (R^T c)
//!
//! which is Euler's equation for the inertial rate omega_I, rewritten for the rate relative to
//! a frame that turns at the constant rate c.
//!
//! A policy is a small value type (copy it freely) providing, all `const noexcept`:
//! @code
//! struct MyDynamics {
//!   static constexpr const char* kName = "my_dynamics";  // as the YAML and the JSON summary name it
//!   static constexpr bool kRotatingFrame = true;  // false: c = 0 and no natural torque (fast path)
//!   const char* validate() const;                 // nullptr, or the name of the bad field
//!   Eigen::Vector3d frame_rate_T_radps() const;   // c: rate of T w.r.t. inertial space, in T
//!   // Natural (unforced) acceleration of the chaser relative to T, in T, m/s^2. Linear dynamics
//!   // write it as K_r r + K_v v; see transition() for what must be consistent with it.
//!   Eigen::Vector3d natural_acceleration_mps2(const Eigen::Vector3d& r_T,
//!                                             const Eigen::Vector3d& v_T) const;
//!   // Environmental torque on the body, body axes, N m (gravity gradient; zero if none).
//!   Eigen::Vector3d natural_torque_Nm(const Eigen::Vector3d& r_T, const Eigen::Vector4d& q,
//!                                     const Eigen::Matrix3d& inertia_kgm2) const;
//!   // The 6x6 state-transition matrix of the unforced translational motion over t_s seconds,
//!   // acting on [r; v] (exact for linear dynamics, the linearisation about r = v = 0 otherwise).
//!   Eigen::Matrix<double, 6, 6> transition(double t_s) const;
//!   // Upper bound on |natural_acceleration_mps2(r, v)| over |r| <= range_m, |v| <= speed_mps.
//!   double natural_acceleration_bound_mps2(double range_m, double speed_mps) const;
//! };
//! @endcode
//! `check_dynamics<D>` below asserts every member with a message that names it.

#include <type_traits>
#include <utility>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

//! A translational state [r; v] (m, m/s), target frame.
using TranslationState = Eigen::Matrix<double, 6, 1>;
//! A 6x6 matrix on translational states, e.g. a state-transition matrix.
using TranslationMatrix = Eigen::Matrix<double, 6, 6>;

namespace detail {
template <class D, class = void>
struct has_frame_rate : std::false_type {};
template <class D>
struct has_frame_rate<D, std::void_t<decltype(Eigen::Vector3d(std::declval<const D&>().frame_rate_T_radps()))>>
    : std::true_type {};
template <class D, class = void>
struct has_natural_acceleration : std::false_type {};
template <class D>
struct has_natural_acceleration<
    D, std::void_t<decltype(Eigen::Vector3d(std::declval<const D&>().natural_acceleration_mps2(
           std::declval<const Eigen::Vector3d&>(), std::declval<const Eigen::Vector3d&>())))>>
    : std::true_type {};
template <class D, class = void>
struct has_natural_torque : std::false_type {};
template <class D>
struct has_natural_torque<
    D, std::void_t<decltype(Eigen::Vector3d(std::declval<const D&>().natural_torque_Nm(
           std::declval<const Eigen::Vector3d&>(), std::declval<const Eigen::Vector4d&>(),
           std::declval<const Eigen::Matrix3d&>())))>> : std::true_type {};
template <class D, class = void>
struct has_transition : std::false_type {};
template <class D>
struct has_transition<D, std::void_t<decltype(TranslationMatrix(std::declval<const D&>().transition(0.0)))>>
    : std::true_type {};
template <class D, class = void>
struct has_accel_bound : std::false_type {};
template <class D>
struct has_accel_bound<D, std::void_t<decltype(static_cast<double>(
                              std::declval<const D&>().natural_acceleration_bound_mps2(0.0, 0.0)))>>
    : std::true_type {};
template <class D, class = void>
struct has_dynamics_validate : std::false_type {};
template <class D>
struct has_dynamics_validate<D, std::void_t<decltype(static_cast<const char*>(std::declval<const D&>().validate()))>>
    : std::true_type {};
template <class D, class = void>
struct has_dynamics_name : std::false_type {};
template <class D>
struct has_dynamics_name<D, std::void_t<decltype(static_cast<const char*>(D::kName)),
                                        decltype(static_cast<bool>(D::kRotatingFrame))>>
    : std::true_type {};
}  // namespace detail

//! Compile-time check of the dynamics policy interface documented above.
template <class D>
struct check_dynamics {
  static_assert(detail::has_dynamics_name<D>::value,
                "Dynamics must provide: static constexpr const char* kName and "
                "static constexpr bool kRotatingFrame");
  static_assert(detail::has_dynamics_validate<D>::value,
                "Dynamics must provide: const char* validate() const");
  static_assert(detail::has_frame_rate<D>::value,
                "Dynamics must provide: Eigen::Vector3d frame_rate_T_radps() const");
  static_assert(detail::has_natural_acceleration<D>::value,
                "Dynamics must provide: Eigen::Vector3d natural_acceleration_mps2(const "
                "Eigen::Vector3d& r_T, const Eigen::Vector3d& v_T) const");
  static_assert(detail::has_natural_torque<D>::value,
                "Dynamics must provide: Eigen::Vector3d natural_torque_Nm(const Eigen::Vector3d& "
                "r_T, const Eigen::Vector4d& q, const Eigen::Matrix3d& inertia_kgm2) const");
  static_assert(detail::has_transition<D>::value,
                "Dynamics must provide: Eigen::Matrix<double, 6, 6> transition(double t_s) const");
  static_assert(detail::has_accel_bound<D>::value,
                "Dynamics must provide: double natural_acceleration_bound_mps2(double range_m, "
                "double speed_mps) const");
  static constexpr bool value = true;
};

//! Free drift of a translational state over t_s seconds through the policy's transition matrix.
template <class Dynamics>
TranslationState drift(const Dynamics& dynamics, const TranslationState& x, double t_s) noexcept {
  return dynamics.transition(t_s) * x;
}

}  // namespace sbmpo::spacecraft
