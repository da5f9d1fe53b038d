#pragma once
//! @file model.hpp
//! The 6-DOF relative-motion model of the chaser, eq. (2) of Francis et al. (AIAA GNC 2013):
//!
//!   r' = v                          (target frame, m/s)
//!   v' = R(q) u / m                 (u: body thrust, N; R(q) = Θᵀ(q), body to target)
//!   q' = ½ q ⊗ (0, ω)               (scalar-first unit quaternion, body to target)
//!   ω' = J⁻¹ (τ − ω × J ω)          (body frame, rad/s²; full 3x3 inertia J)
//!
//! The target frame is treated as inertial (no orbital terms), as in the paper. The layout of
//! the state and control is fixed by state.hpp. NOTES.md lists where the extracted text of eq. (2)
//! is garbled (1/6 for ½, the missing torque); the form above is the standard one.
//!
//! `SpacecraftModel<Checker>` meets the Model interface of concepts.hpp. It integrates one
//! planning step with classical RK4 (configurable sub-steps) and renormalises the quaternion
//! after every sub-step, then asks the environment `Checker` whether the edge is valid.
//!
//! Accuracy of the default single sub-step (measured against 256 sub-steps in
//! tests/spacecraft/test_sc_model.cpp, Table 2 vehicle at full thrust and full torque): for a
//! 1 s step the position error is 1.3e-9 m from rest and 2.6e-8 m at |ω| ≈ 0.05 rad/s, with
//! attitude errors of 6e-16 and 1.2e-8 rad; at |ω| ≈ 0.2 rad/s they grow to 3.7e-7 m and
//! 1.3e-6 rad, and a 5 s step at 0.2 rad/s gives 1.8e-3 m and 3.3e-3 rad. RK4 is exact for the
//! translation while the attitude is fixed; the error comes from the thrust direction turning
//! within the step and scales as (|ω| dt)^4 to (|ω| dt)^5. Use more sub-steps for long steps or
//! fast spins.

#include <cmath>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sbmpo/integrators.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The empty environment: every state and every edge is valid.
//!
//! An environment ("Checker") used by SpacecraftModel must provide, callable on a const object:
//! @code
//! struct MyChecker {
//!   bool state_valid(const State& x) const;                               // x admissible?
//!   bool edge_valid(const State& from, const State& to, double dt_s) const;  // whole edge,
//!                                                                          // `to` included
//! };
//! @endcode
//! Both should be noexcept and must not allocate: they run in the planner's inner loop.
struct NoObstacles {
  bool state_valid(const State&) const noexcept { return true; }
  bool edge_valid(const State&, const State&, double) const noexcept { return true; }
};

namespace detail {
template <class E, class = void>
struct has_state_valid : std::false_type {};
template <class E>
struct has_state_valid<E, std::void_t<decltype(static_cast<bool>(
                              std::declval<const E&>().state_valid(std::declval<const State&>())))>>
    : std::true_type {};
template <class E, class = void>
struct has_edge_collision_free : std::false_type {};
template <class E>
struct has_edge_collision_free<E, std::void_t<decltype(static_cast<bool>(std::declval<const E&>().edge_collision_free(
                                      std::declval<const State&>(), std::declval<const State&>(), 0.0)))>>
    : std::true_type {};
template <class E, class = void>
struct has_edge_valid : std::false_type {};
template <class E>
struct has_edge_valid<E, std::void_t<decltype(static_cast<bool>(std::declval<const E&>().edge_valid(
                             std::declval<const State&>(), std::declval<const State&>(), 0.0)))>>
    : std::true_type {};
}  // namespace detail

//! Integration and guard settings of SpacecraftModel.
struct ModelOptions {
  int substeps = 1;           //!< RK4 sub-steps per planning step (>= 1)
  bool check_finite = true;   //!< reject (return false) edges that end in a non-finite state
  //! is_valid() rejects a state whose quaternion norm differs from 1 by more than this.
  double quat_norm_tolerance = 1e-6;
};

//! Time derivative of the state, eq. (2), for body thrust/torque `u` held constant.
//! `inv_inertia` is J⁻¹ (precompute it). Fixed-size plain arithmetic: R(q) u is formed once, by
//! the two-cross-product rotation formula, and no matrix is built. The quaternion need not be
//! exactly unit here (RK4 stages are not); the expressions are the polynomial forms of the unit
//! case, so the exact flow, which keeps |q| = 1, is what RK4 converges to.
inline State spacecraft_derivative(const State& x, const Control& u, double inv_mass_kg,
                                   const Eigen::Matrix3d& inertia,
                                   const Eigen::Matrix3d& inv_inertia) noexcept {
  const double qw = x[kQuat], qx = x[kQuat + 1], qy = x[kQuat + 2], qz = x[kQuat + 3];
  const double wx = x[kOmega], wy = x[kOmega + 1], wz = x[kOmega + 2];
  const double ux = u[kThrust], uy = u[kThrust + 1], uz = u[kThrust + 2];

  State d;
  d[kPos] = x[kVel];
  d[kPos + 1] = x[kVel + 1];
  d[kPos + 2] = x[kVel + 2];

  // v' = R(q) u / m with R(q) u = u + qw t + qv × t, t = 2 qv × u.
  const double tx = 2.0 * (qy * uz - qz * uy);
  const double ty = 2.0 * (qz * ux - qx * uz);
  const double tz = 2.0 * (qx * uy - qy * ux);
  d[kVel] = inv_mass_kg * (ux + qw * tx + (qy * tz - qz * ty));
  d[kVel + 1] = inv_mass_kg * (uy + qw * ty + (qz * tx - qx * tz));
  d[kVel + 2] = inv_mass_kg * (uz + qw * tz + (qx * ty - qy * tx));

  // q' = ½ q ⊗ (0, ω).
  d[kQuat] = -0.5 * (qx * wx + qy * wy + qz * wz);
  d[kQuat + 1] = 0.5 * (qw * wx + qy * wz - qz * wy);
  d[kQuat + 2] = 0.5 * (qw * wy + qz * wx - qx * wz);
  d[kQuat + 3] = 0.5 * (qw * wz + qx * wy - qy * wx);

  // ω' = J⁻¹ (τ − ω × J ω).
  const double hx = inertia(0, 0) * wx + inertia(0, 1) * wy + inertia(0, 2) * wz;
  const double hy = inertia(1, 0) * wx + inertia(1, 1) * wy + inertia(1, 2) * wz;
  const double hz = inertia(2, 0) * wx + inertia(2, 1) * wy + inertia(2, 2) * wz;
  const double mx = u[kTorque] - (wy * hz - wz * hy);
  const double my = u[kTorque + 1] - (wz * hx - wx * hz);
  const double mz = u[kTorque + 2] - (wx * hy - wy * hx);
  d[kOmega] = inv_inertia(0, 0) * mx + inv_inertia(0, 1) * my + inv_inertia(0, 2) * mz;
  d[kOmega + 1] = inv_inertia(1, 0) * mx + inv_inertia(1, 1) * my + inv_inertia(1, 2) * mz;
  d[kOmega + 2] = inv_inertia(2, 0) * mx + inv_inertia(2, 1) * my + inv_inertia(2, 2) * mz;
  return d;
}

//! Scale the quaternion block of `x` to unit norm (no-op on a zero or non-finite block, which
//! the finite guard then rejects).
inline void normalize_quaternion(State& x) noexcept {
  const double n2 = x[kQuat] * x[kQuat] + x[kQuat + 1] * x[kQuat + 1] +
                    x[kQuat + 2] * x[kQuat + 2] + x[kQuat + 3] * x[kQuat + 3];
  if (n2 > 0.0 && std::isfinite(n2)) x.segment<4>(kQuat) *= 1.0 / std::sqrt(n2);
}

//! The chaser model. `Checker` is the environment (obstacles, keep-out zones); see NoObstacles
//! for its interface. The model is cheap to copy; it holds the checker by value, so a checker
//! that owns large data should hold it by pointer or reference.
template <class Checker = NoObstacles>
class SpacecraftModel {
  static_assert(detail::has_state_valid<Checker>::value,
                "Checker must provide: bool state_valid(const State&) const");
  static_assert(detail::has_edge_valid<Checker>::value,
                "Checker must provide: bool edge_valid(const State& from, const State& to, "
                "double dt_s) const");

 public:
  SpacecraftModel() : SpacecraftModel(SpacecraftParams{}) {}

  //! Invalid params (params.validate() != nullptr) are kept but make is_valid() and propagate()
  //! return false, so the planner reports InvalidStart; params_error() names the field.
  explicit SpacecraftModel(const SpacecraftParams& params, Checker checker = Checker{},
                           const ModelOptions& options = ModelOptions{})
      : params_(params), checker_(std::move(checker)), options_(options) {
    if (options_.substeps < 1) options_.substeps = 1;
    error_ = params_.validate();
    if (error_ == nullptr) {
      inv_mass_ = 1.0 / params_.mass_kg;
      inv_inertia_ = params_.inertia_kgm2.inverse();
    }
  }

  //! dx/dt of eq. (2) at (x, u). derivative() and step() assume valid params (with invalid ones
  //! the mass and inertia inverses are left at zero); propagate() checks.
  State derivative(const State& x, const Control& u) const noexcept {
    return spacecraft_derivative(x, u, inv_mass_, params_.inertia_kgm2, inv_inertia_);
  }

  //! Integrate dt_s seconds with `substeps` RK4 sub-steps (u held constant), renormalising the
  //! quaternion after each sub-step. No validity check.
  State step(const State& x, const Control& u, double dt_s, int substeps) const noexcept {
    const auto f = [this](const State& s, const Control& c) noexcept { return derivative(s, c); };
    return sbmpo::rk4(f, x, u, dt_s, substeps, [](State& s) noexcept { normalize_quaternion(s); });
  }
  State step(const State& x, const Control& u, double dt_s) const noexcept {
    return step(x, u, dt_s, options_.substeps);
  }

  //! Model interface: one planning edge. Returns false for unusable params, a non-finite end
  //! state (when check_finite is set) or an edge the checker rejects.
  bool propagate(const State& x, const Control& u, double dt_s, State& next) const noexcept {
    if (error_ != nullptr) return false;
    next = step(x, u, dt_s, options_.substeps);
    if (options_.check_finite && !next.allFinite()) return false;
    return static_cast<bool>(checker_.edge_valid(x, next, dt_s));
  }

  //! Optional Model member used by the planner for analytic connections: like propagate(), but
  //! with the checker's collision test alone (edge_collision_free() when it has one), not the
  //! imminent-collision rule of eq. (10), which is about vertices still to be expanded.
  bool propagate_connection(const State& x, const Control& u, double dt_s,
                            State& next) const noexcept {
    if constexpr (detail::has_edge_collision_free<Checker>::value) {
      if (error_ != nullptr) return false;
      next = step(x, u, dt_s, options_.substeps);
      if (options_.check_finite && !next.allFinite()) return false;
      return static_cast<bool>(checker_.edge_collision_free(x, next, dt_s));
    } else {
      return propagate(x, u, dt_s, next);
    }
  }

  //! Model interface: the start state is finite, has a unit quaternion (within
  //! quat_norm_tolerance) and the checker accepts it.
  bool is_valid(const State& x) const noexcept {
    if (error_ != nullptr) return false;
    if (!x.allFinite()) return false;
    if (std::fabs(x.segment<4>(kQuat).norm() - 1.0) > options_.quat_norm_tolerance) return false;
    return static_cast<bool>(checker_.state_valid(x));
  }

  const SpacecraftParams& params() const noexcept { return params_; }
  const char* params_error() const noexcept { return error_; }
  const ModelOptions& options() const noexcept { return options_; }
  const Eigen::Matrix3d& inverse_inertia() const noexcept { return inv_inertia_; }
  Checker& checker() noexcept { return checker_; }
  const Checker& checker() const noexcept { return checker_; }

 private:
  SpacecraftParams params_;
  Checker checker_;
  ModelOptions options_;
  const char* error_ = nullptr;
  double inv_mass_ = 0.0;
  Eigen::Matrix3d inv_inertia_ = Eigen::Matrix3d::Zero();
};

}  // namespace sbmpo::spacecraft
