#pragma once
//! @file model.hpp
//! The 6-DOF relative-motion model of the chaser: eq. (2) of Francis et al. (AIAA GNC 2013),
//! generalised to a target frame that may rotate (dynamics.hpp):
//!
//!   r' = v                                              (target frame, m/s)
//!   v' = R(q) u / m + a_nat(r, v)                       (u: body thrust, N; R(q) = Θᵀ(q))
//!   q' = ½ q ⊗ (0, ω)                                   (scalar-first unit quaternion, body to T)
//!   ω' = J⁻¹ (τ + τ_nat − ω_I × J ω_I) + ω × (Rᵀ c)      (body frame, rad/s²; ω_I = ω + Rᵀ c)
//!
//! with a_nat, τ_nat and the frame rate c from the `Dynamics` policy. Under `FreeSpace` (the
//! default; the paper's case) c = 0 and a_nat = τ_nat = 0, which is eq. (2) exactly:
//! ω' = J⁻¹ (τ − ω × J ω). NOTES.md lists where the extracted text of eq. (2) is garbled (1/6 for
//! ½, the missing torque); the form above is the standard one.
//!
//! `SpacecraftModel<Checker, Dynamics>` meets the Model interface of concepts.hpp. It integrates
//! one planning step with classical RK4 and renormalises the quaternion after every sub-step,
//! keeping it on the hemisphere q_w >= 0 (q and -q are the same attitude; one representative
//! keeps the implicit grid from splitting one attitude into two cells), then asks the
//! environment `Checker` whether the edge is valid.
//!
//! Sub-steps: at least `ModelOptions::substeps`, and more when the body turns fast: a step of
//! dt seconds is cut so that no sub-step turns the body by more than `max_rotation_per_substep_rad`
//! (estimated from |ω| at the start plus what the torque can add over the step). The number is
//! a function of the step's start state and control only, so integration stays deterministic.
//!
//! Accuracy (tests/spacecraft/test_sc_model.cpp, Table 2 vehicle at full thrust and torque,
//! against 256 sub-steps): for a 1 s step the position error is 1.3e-9 m from rest and 2.6e-8 m
//! at |ω| ≈ 0.05 rad/s; RK4 is exact for the translation while the attitude is fixed. The error
//! comes from the thrust direction turning within the step and scales as (|ω| h)^4 to (|ω| h)^5
//! per sub-step h, which the rotation cap keeps small (0.1 rad per sub-step by default).

#include <cmath>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sbmpo/integrators.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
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
//!   // Optional: the geometric test alone, without pruning rules such as eq. (10); used for
//!   // analytic connections (propagate_connection). Absent: edge_valid is used.
//!   bool edge_collision_free(const State& from, const State& to, double dt_s) const;
//!   // Optional: the same two with the edge's control u (body thrust, N, then torque, N m),
//!   // for rules that depend on it (thruster plumes) or bounds that tighten with it. When
//!   // present, propagate() and propagate_connection() call these instead.
//!   bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const;
//!   bool edge_collision_free(const State& from, const Control& u, const State& to,
//!                            double dt_s) const;
//! };
//! @endcode
//! All should be noexcept and must not allocate: they run in the planner's inner loop.
//! sbmpo::AllOf (sbmpo/constraints.hpp) combines several checkers into one.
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
struct has_edge_valid_u : std::false_type {};
template <class E>
struct has_edge_valid_u<E, std::void_t<decltype(static_cast<bool>(std::declval<const E&>().edge_valid(
                               std::declval<const State&>(), std::declval<const Control&>(),
                               std::declval<const State&>(), 0.0)))>> : std::true_type {};
template <class E, class = void>
struct has_edge_collision_free_u : std::false_type {};
template <class E>
struct has_edge_collision_free_u<
    E, std::void_t<decltype(static_cast<bool>(std::declval<const E&>().edge_collision_free(
           std::declval<const State&>(), std::declval<const Control&>(),
           std::declval<const State&>(), 0.0)))>> : std::true_type {};
template <class E, class = void>
struct has_edge_valid : std::false_type {};
template <class E>
struct has_edge_valid<E, std::void_t<decltype(static_cast<bool>(std::declval<const E&>().edge_valid(
                             std::declval<const State&>(), std::declval<const State&>(), 0.0)))>>
    : std::true_type {};
}  // namespace detail

//! Integration and guard settings of SpacecraftModel.
struct ModelOptions {
  int substeps = 1;           //!< RK4 sub-steps per planning step, at least (>= 1)
  //! Largest body rotation within one RK4 sub-step, rad (> 0): more sub-steps are taken when the
  //! body turns faster. Infinite: exactly `substeps` sub-steps.
  double max_rotation_per_substep_rad = 0.1;
  bool check_finite = true;   //!< reject (return false) edges that end in a non-finite state
  //! is_valid() rejects a state whose quaternion norm differs from 1 by more than this.
  double quat_norm_tolerance = 1e-6;
  //! Body rate limit, rad/s (infinite: none): an edge that ends faster than this is invalid
  //! unless it slows the body down, so a tumbling start can still be brought under control.
  //! The default, 0.2 rad/s (11.5 deg/s), is beyond any rendezvous manoeuvre's rate.
  double max_angular_rate_radps = 0.2;
};

//! Time derivative of the state (file comment) for body thrust/torque `u` held constant.
//! `inv_inertia` is J⁻¹ (precompute it). Fixed-size plain arithmetic: R(q) u is formed once, by
//! the two-cross-product rotation formula, and no matrix is built. The quaternion need not be
//! exactly unit here (RK4 stages are not); the expressions are the polynomial forms of the unit
//! case, so the exact flow, which keeps |q| = 1, is what RK4 converges to.
template <class Dynamics = FreeSpace>
inline State spacecraft_derivative(const State& x, const Control& u, double inv_mass_kg,
                                   const Eigen::Matrix3d& inertia,
                                   const Eigen::Matrix3d& inv_inertia,
                                   const Dynamics& dynamics = Dynamics{}) noexcept {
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

  // ω' = J⁻¹ (τ + τ_nat − ω_I × J ω_I) + ω × (Rᵀ c), with ω_I = ω (+ Rᵀ c in a rotating frame).
  double ix = wx, iy = wy, iz = wz;
  double cbx = 0.0, cby = 0.0, cbz = 0.0;  // Rᵀ c: the frame rate in body axes
  double mx = u[kTorque], my = u[kTorque + 1], mz = u[kTorque + 2];
  if constexpr (Dynamics::kRotatingFrame) {
    const Eigen::Vector3d r = x.template segment<3>(kPos);
    const Eigen::Vector3d v = x.template segment<3>(kVel);
    const Eigen::Vector3d a = dynamics.natural_acceleration_mps2(r, v);
    d[kVel] += a[0];
    d[kVel + 1] += a[1];
    d[kVel + 2] += a[2];
    const Eigen::Vector3d c = dynamics.frame_rate_T_radps();
    // Rᵀ c = c − qw s + qv × s with s = 2 qv × c (the conjugate rotation).
    const double sx = 2.0 * (qy * c[2] - qz * c[1]);
    const double sy = 2.0 * (qz * c[0] - qx * c[2]);
    const double sz = 2.0 * (qx * c[1] - qy * c[0]);
    cbx = c[0] - qw * sx + (qy * sz - qz * sy);
    cby = c[1] - qw * sy + (qz * sx - qx * sz);
    cbz = c[2] - qw * sz + (qx * sy - qy * sx);
    ix += cbx;
    iy += cby;
    iz += cbz;
    const Eigen::Vector3d tn = dynamics.natural_torque_Nm(r, x.template segment<4>(kQuat), inertia);
    mx += tn[0];
    my += tn[1];
    mz += tn[2];
  }
  const double hx = inertia(0, 0) * ix + inertia(0, 1) * iy + inertia(0, 2) * iz;
  const double hy = inertia(1, 0) * ix + inertia(1, 1) * iy + inertia(1, 2) * iz;
  const double hz = inertia(2, 0) * ix + inertia(2, 1) * iy + inertia(2, 2) * iz;
  mx -= iy * hz - iz * hy;
  my -= iz * hx - ix * hz;
  mz -= ix * hy - iy * hx;
  d[kOmega] = inv_inertia(0, 0) * mx + inv_inertia(0, 1) * my + inv_inertia(0, 2) * mz;
  d[kOmega + 1] = inv_inertia(1, 0) * mx + inv_inertia(1, 1) * my + inv_inertia(1, 2) * mz;
  d[kOmega + 2] = inv_inertia(2, 0) * mx + inv_inertia(2, 1) * my + inv_inertia(2, 2) * mz;
  if constexpr (Dynamics::kRotatingFrame) {
    d[kOmega] += wy * cbz - wz * cby;
    d[kOmega + 1] += wz * cbx - wx * cbz;
    d[kOmega + 2] += wx * cby - wy * cbx;
  }
  return d;
}

//! Scale the quaternion block of `x` to unit norm, on the hemisphere q_w >= 0 (no-op on a zero
//! or non-finite block, which the finite guard then rejects).
inline void normalize_quaternion(State& x) noexcept {
  const double n2 = x[kQuat] * x[kQuat] + x[kQuat + 1] * x[kQuat + 1] +
                    x[kQuat + 2] * x[kQuat + 2] + x[kQuat + 3] * x[kQuat + 3];
  if (n2 > 0.0 && std::isfinite(n2)) {
    const double k = (x[kQuat] < 0.0 ? -1.0 : 1.0) / std::sqrt(n2);
    x.segment<4>(kQuat) *= k;
  }
}

//! The chaser model. `Checker` is the environment (obstacles, keep-out zones); see NoObstacles
//! for its interface. `Dynamics` is the relative-motion policy (dynamics.hpp): FreeSpace or Hcw.
//! The model is cheap to copy; it holds the checker by value, so a checker that owns large data
//! should hold it by pointer or reference.
template <class Checker = NoObstacles, class Dynamics = FreeSpace>
class SpacecraftModel {
  static_assert(detail::has_state_valid<Checker>::value,
                "Checker must provide: bool state_valid(const State&) const");
  static_assert(detail::has_edge_valid<Checker>::value,
                "Checker must provide: bool edge_valid(const State& from, const State& to, "
                "double dt_s) const");
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using DynamicsType = Dynamics;
  using CheckerType = Checker;

  SpacecraftModel() : SpacecraftModel(SpacecraftParams{}) {}

  //! Invalid params or dynamics (validate() != nullptr) are kept but make is_valid() and
  //! propagate() return false, so the planner reports InvalidStart; params_error() names the field.
  explicit SpacecraftModel(const SpacecraftParams& params, Checker checker = Checker{},
                           const ModelOptions& options = ModelOptions{},
                           const Dynamics& dynamics = Dynamics{})
      : params_(params), checker_(std::move(checker)), options_(options), dynamics_(dynamics) {
    if (options_.substeps < 1) options_.substeps = 1;
    // Bounded work per edge (issue 18, limits.hpp): substeps_for() never exceeds this either.
    if (options_.substeps > limits::kMaxModelSubsteps) options_.substeps = limits::kMaxModelSubsteps;
    if (!(options_.max_rotation_per_substep_rad > 0.0))
      options_.max_rotation_per_substep_rad = ModelOptions{}.max_rotation_per_substep_rad;
    error_ = params_.validate();
    if (error_ == nullptr) error_ = dynamics_.validate();
    if (error_ == nullptr) {
      inv_mass_ = 1.0 / params_.mass_kg;
      inv_inertia_ = params_.inertia_kgm2.inverse();
      alpha_max_radps2_ = (inv_inertia_.cwiseAbs() * params_.max_torque_Nm).norm();
    }
  }

  //! dx/dt at (x, u) (file comment). derivative() and step() assume valid params (with invalid
  //! ones the mass and inertia inverses are left at zero); propagate() checks.
  State derivative(const State& x, const Control& u) const noexcept {
    return spacecraft_derivative<Dynamics>(x, u, inv_mass_, params_.inertia_kgm2, inv_inertia_,
                                           dynamics_);
  }

  //! Integrate dt_s seconds with exactly `substeps` RK4 sub-steps (u held constant),
  //! renormalising the quaternion after each sub-step. No validity check.
  State step(const State& x, const Control& u, double dt_s, int substeps) const noexcept {
    const auto f = [this](const State& s, const Control& c) noexcept { return derivative(s, c); };
    return sbmpo::rk4(f, x, u, dt_s, substeps, [](State& s) noexcept { normalize_quaternion(s); });
  }
  //! Integrate dt_s seconds with substeps_for(x, u, dt_s) sub-steps: the model's own step.
  State step(const State& x, const Control& u, double dt_s) const noexcept {
    return step(x, u, dt_s, substeps_for(x, u, dt_s));
  }

  //! Sub-steps used for a step of dt_s seconds from x: at least options().substeps, and enough
  //! that the body turns by at most max_rotation_per_substep_rad in each (the rate at the start
  //! plus what the largest torque adds over the step bounds the turn). At most 4096.
  int substeps_for(const State& x, double dt_s) const noexcept {
    const int base = options_.substeps;
    const double w = x.template segment<3>(kOmega).norm();
    const double turn = (w + alpha_max_radps2_ * std::fabs(dt_s)) * std::fabs(dt_s);
    const double need = turn / options_.max_rotation_per_substep_rad;
    if (!(need > static_cast<double>(base))) return base;  // also NaN: the guard rejects it later
    if (need >= 4096.0) return 4096;
    return static_cast<int>(std::ceil(need));
  }
  //! Sub-steps of the edge (x, u, dt_s): substeps_for(x, dt_s), except for a coast (thrust
  //! exactly zero) longer than a minute in a rotating frame, the coast arcs of a transfer of
  //! several orbits. There the largest torque's turn over dt², which substeps_for() assumes,
  //! would give every such edge the 4096 cap; a coast's translation does not depend on the
  //! attitude, so the turn is estimated from the edge's own angular acceleration at its start,
  //! (|ω| + |ω'(x, u)| dt) dt (a body held at rest in T with the holding torque turns by
  //! nothing), and the step keeps the frame's turn n dt to 0.02 rad per sub-step (RK4 error of
  //! the translation ~(0.02)⁵/120 relative per sub-step). Every other edge, and every edge in
  //! a non-rotating frame, is integrated exactly as before. A function of the edge's start and
  //! control only, so integration stays deterministic.
  int substeps_for(const State& x, const Control& u, double dt_s) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)u;
      return substeps_for(x, dt_s);
    } else {
      const double h = std::fabs(dt_s);
      const bool coast = u[kThrust] == 0.0 && u[kThrust + 1] == 0.0 && u[kThrust + 2] == 0.0;
      if (!coast || !(h > 60.0)) return substeps_for(x, dt_s);
      const int base = options_.substeps;
      const double w = x.template segment<3>(kOmega).norm();
      const double wdot = derivative(x, u).template segment<3>(kOmega).norm();
      const double turn = (w + std::fmin(wdot, alpha_max_radps2_) * h) * h;
      const double need = std::fmax(turn / options_.max_rotation_per_substep_rad,
                                    dynamics_.frame_rate_T_radps().norm() * h / 0.02);
      if (!(need > static_cast<double>(base))) return base;  // also NaN: the guard rejects it later
      if (need >= 4096.0) return 4096;
      return static_cast<int>(std::ceil(need));
    }
  }

  //! Model interface: one planning edge. Returns false for unusable params, a non-finite end
  //! state (when check_finite is set) or an edge the checker rejects.
  bool propagate(const State& x, const Control& u, double dt_s, State& next) const noexcept {
    if (error_ != nullptr) return false;
    next = step(x, u, dt_s);
    if (options_.check_finite && !next.allFinite()) return false;
    if (!rate_ok(x, next)) return false;
    if constexpr (detail::has_edge_valid_u<Checker>::value) {
      return static_cast<bool>(checker_.edge_valid(x, u, next, dt_s));
    } else {
      return static_cast<bool>(checker_.edge_valid(x, next, dt_s));
    }
  }

  //! Optional Model member used by the planner for analytic connections: like propagate(), but
  //! with the checker's collision test alone (edge_collision_free() when it has one), not the
  //! imminent-collision rule of eq. (10), which is about vertices still to be expanded.
  bool propagate_connection(const State& x, const Control& u, double dt_s,
                            State& next) const noexcept {
    if constexpr (detail::has_edge_collision_free_u<Checker>::value) {
      if (error_ != nullptr) return false;
      next = step(x, u, dt_s);
      if (options_.check_finite && !next.allFinite()) return false;
      return static_cast<bool>(checker_.edge_collision_free(x, u, next, dt_s));
    } else if constexpr (detail::has_edge_collision_free<Checker>::value) {
      if (error_ != nullptr) return false;
      next = step(x, u, dt_s);
      if (options_.check_finite && !next.allFinite()) return false;
      if (!rate_ok(x, next)) return false;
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
  const Dynamics& dynamics() const noexcept { return dynamics_; }
  const Eigen::Matrix3d& inverse_inertia() const noexcept { return inv_inertia_; }
  Checker& checker() noexcept { return checker_; }
  const Checker& checker() const noexcept { return checker_; }

 private:
  //! The rate limit of ModelOptions: the end rate is within it, or lower than the start rate.
  bool rate_ok(const State& from, const State& to) const noexcept {
    const double lim2 = options_.max_angular_rate_radps * options_.max_angular_rate_radps;
    const double w2 = to.template segment<3>(kOmega).squaredNorm();
    return w2 <= lim2 || w2 < from.template segment<3>(kOmega).squaredNorm();
  }

  SpacecraftParams params_;
  Checker checker_;
  ModelOptions options_;
  Dynamics dynamics_;
  const char* error_ = nullptr;
  double alpha_max_radps2_ = 0.0;
  double inv_mass_ = 0.0;
  Eigen::Matrix3d inv_inertia_ = Eigen::Matrix3d::Zero();
};

}  // namespace sbmpo::spacecraft
