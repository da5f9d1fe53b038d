#pragma once
//! @file min_time_heuristic.hpp
//! The minimum-time estimate of section III.A (heuristics.hpp lists every heuristic): per-axis
//! bang-bang translation bound and the admissible geodesic attitude bound, widened under a
//! rotating frame by what the natural motion can do.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/natural_reach.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! How MinTimeHeuristic bounds the attitude manoeuvre time.
enum class AttitudeBound {
  None,      //!< translation only
  //! Per body axis, on the rotation-vector error. NOT admissible: it exceeds the achievable time
  //! on 22 % of random backward-integrated programs, by up to 17.7x (Table 2 cube; 10.5x for
  //! random anisotropic J). See BasicMinTimeHeuristic.
  PerAxis,
  Geodesic,  //!< on the rotation angle and the angular momentum (admissible; the default)
};

struct MinTimeOptions {
  //! false (default): the translation bound of every target axis is |u_max|₂ / m, valid for any
  //! attitude, so the estimate is admissible. true: the bound of target axis i is u_max_i / m,
  //! which is only a bound while the body stays aligned with the target frame; tighter (by up to
  //! √3 in acceleration for a cube) but only near-optimistic when the planner rotates the body.
  bool assume_aligned = false;
  //! Geodesic (default): admissible. PerAxis is tighter for small, rate-free errors but
  //! overestimates elsewhere (see AttitudeBound); None leaves the attitude out.
  //!
  //! What the default costs (bench/targets --repeats 3 --layouts 5, Geodesic against PerAxis):
  //! with the analytic connection (the library default) no plan changed (same paths, nodes and
  //! durations in every row). Without it (the paper's steps 1-6 alone, weight 3, the coarse
  //! grid of that bench) the uncluttered min-time search that PerAxis solved in 1.3 s
  //! (127 642 nodes) hits the 1e6 node limit, and scenario (b) drops from 5/5 to 0/5 solved:
  //! PerAxis's overestimate acts as extra greed on the attitude. For such searches PerAxis
  //! remains available, knowingly inadmissible.
  AttitudeBound attitude = AttitudeBound::Geodesic;
  //! Rotating-frame policies only: extra fixed-point rounds of the natural-acceleration widening
  //! (0 = one widened evaluation). Each round costs two more bang-bang evaluations (BasicMinTime
  //! <Hcw> about 2x slower with 1) and, measured on the backward-integration programs, raises
  //! the mean h / achievable by only 0.7 % (0.537 -> 0.541), hence the default of 0.
  int natural_refinements = 0;
};

//! Minimum-time estimate (s), after section III.A: the time-optimal bang-bang solution of eq. (6)
//! (sbmpo::bang_bang_min_time, any goal velocity) applied per axis, combined by max. Each axis
//! time is a lower bound on the time of the whole manoeuvre, so their max is one too.
//!
//! Translation: target axis e_i with e_i·v' = e_i·R(q)u/m (+ e_i·a_nat). Over all attitudes and
//! all u in the thrust box, max e_i·R(q)u = max |u| = |u_max|₂ (the box corner), so
//! a = |u_max|₂/m bounds every axis whatever the attitude does (for Table 2: √3 · 1 N / 100 kg).
//! With this bound the translation part is admissible. `assume_aligned` uses u_max_i/m instead
//! (see MinTimeOptions).
//!
//! Rotating frame (Dynamics::kRotatingFrame, e.g. Hcw): the natural acceleration can help, so
//! each axis bound becomes a_i + A with A = natural_acceleration_bound_mps2(R, V) and R, V the
//! range and speed the chaser can reach within a time t (detail::NaturalReach). Write g(t) for
//! the bang-bang time with the bounds widened over [0, t]: g is non-increasing, and the true
//! minimum time T* satisfies T* >= g(T*) (the widened bounds hold along the optimal trajectory).
//! Hence T* >= min(t, g(t)) for every t: if T* <= t then T* >= g(T*) >= g(t), otherwise
//! T* > t. Starting from the free-space time t0 (>= g(t0)), g(t0) is admissible; each
//! `natural_refinements` round evaluates u = g(l) and l' = g(u) >= l (still admissible).
//! A policy that fails NaturalReach's checks gets a translation bound of 0.
//!
//! Attitude, AttitudeBound::Geodesic (the default): admissible for the real model with any J.
//! The angle theta to the goal changes no faster than |omega| <= |J omega|/lambda_min(J). In free
//! space |J omega| = |H| with H = R(q) J omega the inertial angular momentum, and |H'| =
//! |R(q) tau| <= |tau_max|₂. So s = |J omega|/lambda_min is a 1-D speed with |s'| <= alpha =
//! |tau_max|₂/lambda_min that must carry theta from theta0 to 0 and end at |J omega_goal| /
//! lambda_min; the minimum time of that relaxed problem is the bound (it is the optimum of a
//! relaxation in which every real edge is feasible, hence also consistent). In the frame T of
//! Hcw (turning at c, |c| = n, b = R(q)ᵀ c), Euler's equation for omega_I = omega + b gives, with
//! Δλ = lambda_max − lambda_min and J − ((lambda_max + lambda_min)/2) I of norm Δλ/2,
//!   | d|J omega|/dt | <= |tau_max|₂ + |tau_gg| + n² Δλ / 2 + n Δλ |omega|,  |tau_gg| <= 3n² Δλ/2,
//! so |s'| <= alpha + beta + gamma s, beta = (|tau_gg| + n² Δλ/2)/lambda_min, gamma = n Δλ /
//! lambda_min. The bound uses alpha + beta + gamma s_max(t0), with s_max the largest s within the
//! free-space time t0, by the same min(t, g(t)) argument. For an isotropic J (Table 2) beta =
//! gamma = 0 and the bound is the free-space one. |tau_gg| is the policy's
//! natural_torque_bound_Nm(Δλ) (dynamics/traits.hpp), which a rotating policy must provide.
//!
//! Attitude, AttitudeBound::PerAxis: phi = attitude_error_rad(q, q_goal), and axis i is treated
//! as the double integrator phi_i'' = (J⁻¹τ)_i from (phi_i, omega_i) to (0, omega_goal_i), with
//! |(J⁻¹τ)_i| <= alpha_i = sum_j |J⁻¹_ij| tau_max_j. That is exact only for the linearised
//! dynamics (phi' = omega, no gyroscopic term) and it is NOT admissible for the real model:
//!   - the rotation vector wraps at 180 deg: a body near phi = pi with a rate that carries it
//!     over the wrap is close to the goal the other way round, but PerAxis counts the long way;
//!   - at large angles phi' = omega + ½ phi × omega + O(|phi|²) couples the axes, and
//!     time-optimal slews with per-axis torque limits are not eigen-axis (Bilimoria & Wie, 1993);
//!   - for a non-isotropic J the gyroscopic term ω × Jω couples the axes the same way.
//! Measured (tests/slow, 100 000 programs each): it exceeds the achievable time on 22 % of the
//! programs for the Table 2 cube and 19 % for random anisotropic J, by up to 17.7x and 10.5x
//! (the largest ratios are short programs that carry the body over the 180 deg wrap; the issue
//! reported 3.1x and 4.1x on its own sample). It also breaks consistency on 1.7 % of random
//! edges. It is kept for comparison and for problems with small attitude errors, where it is
//! tighter than Geodesic (by 3^(1/4) in time for a single-axis rest-to-rest slew of the cube).
//! Under a rotating policy it is used unchanged.
template <class Dynamics = FreeSpace>
class BasicMinTimeHeuristic {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");
  static_assert(require_natural_torque_bound<Dynamics>::value, "natural torque bound (traits.hpp)");

 public:
  using DynamicsType = Dynamics;

  BasicMinTimeHeuristic() : BasicMinTimeHeuristic(SpacecraftParams{}, GoalRegion{}.state()) {}

  //! `goal` is a 13-state (target position, velocity, attitude, body rate), e.g.
  //! GoalRegion::state(); its quaternion must be unit.
  BasicMinTimeHeuristic(const SpacecraftParams& params, const State& goal,
                        const MinTimeOptions& options = MinTimeOptions{},
                        const Dynamics& dynamics = Dynamics{}) noexcept
      : goal_(goal), options_(options), dynamics_(dynamics), reach_(dynamics) {
    const double inv_m = 1.0 / params.mass_kg;
    accel_iso_mps2_ = params.max_thrust_N.norm() * inv_m;
    if (options.assume_aligned)
      accel_mps2_ = params.max_thrust_N * inv_m;
    else
      accel_mps2_.setConstant(accel_iso_mps2_);
    const Eigen::Matrix3d inv_j = params.inertia_kgm2.inverse();
    alpha_radps2_ = inv_j.cwiseAbs() * params.max_torque_Nm;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(params.inertia_kgm2,
                                                             Eigen::EigenvaluesOnly);
    const double lmin = eig.eigenvalues()[0], lmax = eig.eigenvalues()[2];
    inv_lambda_min_ = 1.0 / lmin;
    inertia_ = params.inertia_kgm2;
    geo_alpha_radps2_ = params.max_torque_Nm.norm() * inv_lambda_min_;
    geo_goal_speed_radps_ = (inertia_ * goal.segment<3>(kOmega)).norm() * inv_lambda_min_;
    goal_q_conj_ = quat_conjugate(goal.segment<4>(kQuat));
    alpha_min_radps2_ = alpha_radps2_.minCoeff();
    goal_rate_max_radps_ = options.attitude == AttitudeBound::Geodesic
                               ? geo_goal_speed_radps_
                               : goal.segment<3>(kOmega).cwiseAbs().maxCoeff();
    if constexpr (Dynamics::kRotatingFrame) {
      const double n = dynamics.frame_rate_T_radps().norm();
      const double dl = std::fmax(0.0, lmax - lmin);
      const double gg = dynamics.natural_torque_bound_Nm(dl);
      geo_beta_radps2_ = (gg + 0.5 * n * n * dl) * inv_lambda_min_;
      geo_gamma_ps_ = n * dl * inv_lambda_min_;
      geo_valid_ = std::isfinite(geo_beta_radps2_) && std::isfinite(geo_gamma_ps_);
    }
  }
  BasicMinTimeHeuristic(const SpacecraftParams& params, const GoalRegion& goal,
                        const MinTimeOptions& options = MinTimeOptions{},
                        const Dynamics& dynamics = Dynamics{}) noexcept
      : BasicMinTimeHeuristic(params, goal.state(), options, dynamics) {}

  //! Heuristic interface: max of the translation and attitude bounds, s.
  //! The attitude bound is skipped (same result, less work) when the translation bound already
  //! exceeds attitude_upper_bound_s(x), which is usual far from the goal.
  double operator()(const State& x) const noexcept {
    const double t = translation_time_s(x);
    if (options_.attitude == AttitudeBound::None || t >= attitude_upper_bound_s(x)) return t;
    return std::fmax(t, attitude_time_s(x));
  }

  //! A cheap number >= attitude_time_s(x): the time of the feasible 1-D profile "brake to rest,
  //! rest-to-rest over the largest possible angle (pi), accelerate to the goal rate", with the
  //! slowest axis' bound and the largest rates. Needs no quaternion algebra and one square root.
  //! (The rotating-frame widening only lowers attitude_time_s, so this stays above it.)
  double attitude_upper_bound_s(const State& x) const noexcept {
    constexpr double kPi = 3.14159265358979323846;
    double w, a;
    if (options_.attitude == AttitudeBound::Geodesic) {
      w = (inertia_ * x.segment<3>(kOmega)).norm() * inv_lambda_min_;
      a = geo_alpha_radps2_;
    } else {
      w = x.segment<3>(kOmega).cwiseAbs().maxCoeff();
      a = alpha_min_radps2_;
    }
    const double wg = goal_rate_max_radps_;
    const double t = (w + wg) / a + 2.0 * std::sqrt((kPi + 0.5 * (w * w + wg * wg) / a) / a);
    return t * (1.0 + 1e-9);  // margin over the rounding of the exact bounds
  }

  //! Max over the three target axes of the bang-bang time, s (widened under a rotating frame).
  double translation_time_s(const State& x) const noexcept {
    const double t0 = axis_time_s(x, 0.0);
    if constexpr (!Dynamics::kRotatingFrame) {
      return t0;
    } else {
      if (!reach_.valid) return 0.0;
      const double rho = x.template segment<3>(kPos).norm();
      const double sigma = x.template segment<3>(kVel).norm();
      auto g = [&](double t) noexcept {
        double range, speed;
        reach_.over_time(rho, sigma, accel_iso_mps2_, t, range, speed);
        return axis_time_s(x, dynamics_.natural_acceleration_bound_mps2(range, speed));
      };
      // T* >= min(t, g(t)) for every t; t0 >= g(t0), and each round tries t = g(lower).
      double lower = g(t0);
      for (int k = 0; k < options_.natural_refinements; ++k) {
        const double t = g(lower);
        lower = std::fmax(lower, std::fmin(t, g(t)));
      }
      return lower;
    }
  }

  //! The attitude bound chosen in the options, s (0 for AttitudeBound::None).
  double attitude_time_s(const State& x) const noexcept {
    switch (options_.attitude) {
      case AttitudeBound::None:
        return 0.0;
      case AttitudeBound::PerAxis: {
        const Eigen::Vector3d phi =
            rotation_vector_rad(quat_multiply(goal_q_conj_, x.segment<4>(kQuat)));
        double t = 0.0;
        for (int i = 0; i < 3; ++i) {
          t = std::fmax(t, bang_bang_min_time(phi[i], x[kOmega + i], 0.0, goal_[kOmega + i],
                                              alpha_radps2_[i], alpha_radps2_[i]));
        }
        return t;
      }
      case AttitudeBound::Geodesic: {
        const Quat d = quat_multiply(goal_q_conj_, x.segment<4>(kQuat));
        const double theta = 2.0 * std::atan2(d.tail<3>().norm(), std::fabs(d[0]));
        const double s0 = (inertia_ * x.segment<3>(kOmega)).norm() * inv_lambda_min_;
        const double t0 = geodesic_time_s(theta, s0, geo_alpha_radps2_);
        if constexpr (!Dynamics::kRotatingFrame) {
          return t0;
        } else {
          if (!geo_valid_) return 0.0;
          if (geo_beta_radps2_ == 0.0 && geo_gamma_ps_ == 0.0) return t0;
          // s_max over [0, t0] of s' <= alpha + beta + gamma s.
          const double ab = geo_alpha_radps2_ + geo_beta_radps2_;
          const double gt = geo_gamma_ps_ * t0;
          const double grow = gt > 1e-8 ? std::expm1(gt) / geo_gamma_ps_ : t0;
          const double s_max = s0 * std::exp(gt) + ab * grow;
          return geodesic_time_s(theta, s0, ab + geo_gamma_ps_ * s_max);
        }
      }
    }
    return 0.0;
  }

  const Eigen::Vector3d& translation_accel_bound_mps2() const noexcept { return accel_mps2_; }
  const Eigen::Vector3d& angular_accel_bound_radps2() const noexcept { return alpha_radps2_; }
  const State& goal() const noexcept { return goal_; }
  const MinTimeOptions& options() const noexcept { return options_; }
  const Dynamics& dynamics() const noexcept { return dynamics_; }

 private:
  //! Max over the target axes of the bang-bang time with every axis bound widened by `extra`.
  double axis_time_s(const State& x, double extra_mps2) const noexcept {
    double t = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double a = accel_mps2_[i] + extra_mps2;
      t = std::fmax(t, bang_bang_min_time(x[kPos + i], x[kVel + i], goal_[kPos + i],
                                          goal_[kVel + i], a, a));
    }
    return t;
  }
  //! Least time for a speed s, |s'| <= a, from s0 to the goal speed, to cover the angle theta.
  double geodesic_time_s(double theta, double s0, double a) const noexcept {
    const double sg = geo_goal_speed_radps_;
    // Fastest change of speed s0 -> sg is a ramp; if it already covers theta, that is the
    // bound (overshooting the angle is allowed), else the up-then-down bang-bang to theta.
    const double ramp = std::fabs(sg - s0) / a;
    if (theta <= 0.5 * (s0 + sg) * ramp) return ramp;
    return bang_bang_min_time(0.0, s0, theta, sg, a, a);
  }

  State goal_;
  MinTimeOptions options_;
  Dynamics dynamics_;
  detail::NaturalReach reach_;
  Eigen::Vector3d accel_mps2_;
  double accel_iso_mps2_ = 0.0;
  Eigen::Vector3d alpha_radps2_;
  Eigen::Matrix3d inertia_;
  double inv_lambda_min_ = 0.0;
  double geo_alpha_radps2_ = 0.0;
  double geo_goal_speed_radps_ = 0.0;
  double geo_beta_radps2_ = 0.0;
  double geo_gamma_ps_ = 0.0;
  bool geo_valid_ = true;
  double alpha_min_radps2_ = 0.0;
  double goal_rate_max_radps_ = 0.0;
  Quat goal_q_conj_;
};

//! The paper's case: FreeSpace dynamics.
using MinTimeHeuristic = BasicMinTimeHeuristic<FreeSpace>;

}  // namespace sbmpo::spacecraft
