#pragma once
//! @file heuristics.hpp
//! Cost-to-go estimates for the spacecraft planner (the Heuristic interface of concepts.hpp).
//! Each type is a pure estimate with no weight: the planner applies `heuristic_weight`. Pick one
//! at compile time as the Heuristic template argument of the planner:
//!
//! | type                 | units | pair with        | paper                  |
//! |----------------------|-------|------------------|------------------------|
//! | MinTimeHeuristic     | s     | ElapsedTimeCost  | section III.A, eq. (6) |
//! | MinDistanceHeuristic | m     | PathLengthCost   | section III.B, alg. 1  |
//!
//! Both estimate the cost to the exact goal state. A GoalRegion with tolerances is entered a
//! little earlier than the exact goal, so near the goal the estimate can exceed the cost to the
//! region by the cost of covering the tolerances; A* stays optimal up to that slack.
//!
//! Admissibility (never overestimating) is stated on each type. "Admissible" below is always
//! with respect to the continuous model of model.hpp with controls inside the boxes of
//! SpacecraftParams; the sampled search graph can only cost more.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Minimum path length (m) of the 1-D double integrator x'' = a, -a_lo <= a <= a_hi, from
//! (x, v) to rest at xg. This is Algorithm 1 of Francis et al. with the stopping distance
//! s = v² / (2 a_brake) of eq. (8) (the extracted text drops the 2), where the braking bound is
//! a_lo when v > 0 and a_hi when v < 0. With d = |xg - x|:
//!   - v = 0: d;
//!   - approaching and s <= d: d (brake in time, the path is the straight segment);
//!   - approaching and s > d: 2s - d (overshoot to the stopping point, come back s - d);
//!   - moving away, or at the goal with v != 0 (d = 0): 2s + d (stop, then come back).
//! These are exact minima: the vehicle cannot stop in less than s, and once stopped the remaining
//! distance can be covered with no further excess. Returns +inf if a needed bound is not positive.
inline double min_distance_1d(double x, double v, double xg, double a_lo, double a_hi) noexcept {
  const double dx = xg - x;
  const double d = std::fabs(dx);
  if (v == 0.0) return d;
  const double a_brake = v > 0.0 ? a_lo : a_hi;
  if (!(a_brake > 0.0)) return std::numeric_limits<double>::infinity();
  const double s = v * v / (2.0 * a_brake);
  const bool approaching = (dx > 0.0 && v > 0.0) || (dx < 0.0 && v < 0.0);
  if (approaching) return s <= d ? d : 2.0 * s - d;
  return 2.0 * s + d;
}

//! How MinTimeHeuristic bounds the attitude manoeuvre time.
enum class AttitudeBound {
  None,      //!< translation only
  PerAxis,   //!< per body axis, on the rotation-vector error (default; near-optimistic)
  Geodesic,  //!< on the rotation angle and the angular momentum (admissible, looser)
};

struct MinTimeOptions {
  //! false (default): the translation bound of every target axis is |u_max|₂ / m, valid for any
  //! attitude, so the estimate is admissible. true: the bound of target axis i is u_max_i / m,
  //! which is only a bound while the body stays aligned with the target frame; tighter (by up to
  //! √3 in acceleration for a cube) but only near-optimistic when the planner rotates the body.
  bool assume_aligned = false;
  AttitudeBound attitude = AttitudeBound::PerAxis;
};

//! Minimum-time estimate (s), after section III.A: the time-optimal bang-bang solution of eq. (6)
//! (sbmpo::bang_bang_min_time, any goal velocity) applied per axis, combined by max. Each axis
//! time is a lower bound on the time of the whole manoeuvre, so their max is one too.
//!
//! Translation: target axis e_i with e_i·v' = e_i·R(q)u/m. Over all attitudes and all u in the
//! thrust box, max e_i·R(q)u = max |u| = |u_max|₂ (the box corner), so a = |u_max|₂/m bounds every
//! axis whatever the attitude does (for Table 2: √3 · 1 N / 100 kg). With this bound the
//! translation part is admissible. `assume_aligned` uses u_max_i/m instead (see MinTimeOptions).
//!
//! Attitude, AttitudeBound::PerAxis: phi = attitude_error_rad(q, q_goal), and axis i is treated
//! as the double integrator phi_i'' = (J⁻¹τ)_i from (phi_i, omega_i) to (0, omega_goal_i), with
//! |(J⁻¹τ)_i| <= alpha_i = sum_j |J⁻¹_ij| tau_max_j (the exact max over the torque box; tau_max_i /
//! J_ii for a diagonal J). Each axis time is a true lower bound for the linearised attitude
//! dynamics (phi' = omega, no gyroscopic term). It is only near-optimistic for the real model:
//!   - at large angles phi' = omega + ½ phi × omega + O(|phi|²) couples the axes. Time-optimal
//!     slews of a symmetric body with independent per-axis torque limits are not eigen-axis
//!     (Bilimoria & Wie, 1993) and are somewhat faster for large angles, so there this bound,
//!     which equals the eigen-axis time for the cube, overestimates by that margin;
//!   - with rates not parallel to phi, and for a non-isotropic J (the ω × Jω term), the axes are
//!     coupled the same way.
//! For rest-to-rest eigen-axis slews of an isotropic J (the paper's cube) it equals the eigen-axis
//! slew time exactly.
//!
//! Attitude, AttitudeBound::Geodesic: admissible for the real model with any J. The angle theta
//! to the goal changes no faster than |omega| <= |H|/lambda_min(J), where H = R(q) J omega is the
//! target-frame angular momentum, and |H'| = |R(q) tau| <= |tau_max|₂. So s = |H|/lambda_min is a
//! 1-D speed with |s'| <= alpha = |tau_max|₂/lambda_min that must carry theta from 0 to at least
//! theta0 and end at |J omega_goal|/lambda_min; its minimum time is the bound. It is looser than
//! PerAxis (by 3^(1/4) in time for a single-axis slew of the cube).
class MinTimeHeuristic {
 public:
  MinTimeHeuristic() : MinTimeHeuristic(SpacecraftParams{}, GoalRegion{}.state()) {}

  //! `goal` is a 13-state (target position, velocity, attitude, body rate), e.g.
  //! GoalRegion::state(); its quaternion must be unit.
  MinTimeHeuristic(const SpacecraftParams& params, const State& goal,
                   const MinTimeOptions& options = MinTimeOptions{}) noexcept
      : goal_(goal), options_(options) {
    const double inv_m = 1.0 / params.mass_kg;
    if (options.assume_aligned)
      accel_mps2_ = params.max_thrust_N * inv_m;
    else
      accel_mps2_.setConstant(params.max_thrust_N.norm() * inv_m);
    const Eigen::Matrix3d inv_j = params.inertia_kgm2.inverse();
    alpha_radps2_ = inv_j.cwiseAbs() * params.max_torque_Nm;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(params.inertia_kgm2,
                                                             Eigen::EigenvaluesOnly);
    inv_lambda_min_ = 1.0 / eig.eigenvalues()[0];
    inertia_ = params.inertia_kgm2;
    geo_alpha_radps2_ = params.max_torque_Nm.norm() * inv_lambda_min_;
    geo_goal_speed_radps_ = (inertia_ * goal.segment<3>(kOmega)).norm() * inv_lambda_min_;
    goal_q_conj_ = quat_conjugate(goal.segment<4>(kQuat));
    alpha_min_radps2_ = alpha_radps2_.minCoeff();
    goal_rate_max_radps_ = options.attitude == AttitudeBound::Geodesic
                               ? geo_goal_speed_radps_
                               : goal.segment<3>(kOmega).cwiseAbs().maxCoeff();
  }
  MinTimeHeuristic(const SpacecraftParams& params, const GoalRegion& goal,
                   const MinTimeOptions& options = MinTimeOptions{}) noexcept
      : MinTimeHeuristic(params, goal.state(), options) {}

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

  //! Max over the three target axes of the bang-bang time, s.
  double translation_time_s(const State& x) const noexcept {
    double t = 0.0;
    for (int i = 0; i < 3; ++i) {
      t = std::fmax(t, bang_bang_min_time(x[kPos + i], x[kVel + i], goal_[kPos + i],
                                          goal_[kVel + i], accel_mps2_[i], accel_mps2_[i]));
    }
    return t;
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
        const double sg = geo_goal_speed_radps_;
        const double a = geo_alpha_radps2_;
        // Fastest change of speed s0 -> sg is a ramp; if it already covers theta, that is the
        // bound (overshooting the angle is allowed), else the up-then-down bang-bang to theta.
        const double ramp = std::fabs(sg - s0) / a;
        if (theta <= 0.5 * (s0 + sg) * ramp) return ramp;
        return bang_bang_min_time(0.0, s0, theta, sg, a, a);
      }
    }
    return 0.0;
  }

  const Eigen::Vector3d& translation_accel_bound_mps2() const noexcept { return accel_mps2_; }
  const Eigen::Vector3d& angular_accel_bound_radps2() const noexcept { return alpha_radps2_; }
  const State& goal() const noexcept { return goal_; }
  const MinTimeOptions& options() const noexcept { return options_; }

 private:
  State goal_;
  MinTimeOptions options_;
  Eigen::Vector3d accel_mps2_;
  Eigen::Vector3d alpha_radps2_;
  Eigen::Matrix3d inertia_;
  double inv_lambda_min_ = 0.0;
  double geo_alpha_radps2_ = 0.0;
  double geo_goal_speed_radps_ = 0.0;
  double alpha_min_radps2_ = 0.0;
  double goal_rate_max_radps_ = 0.0;
  Quat goal_q_conj_;
};

struct MinDistanceOptions {
  //! false (default): acceleration bound |u_max|₂/m in every direction, valid for any attitude
  //! (admissible). true: the bound along unit direction e is sum_i |e_i| u_max_i / m, the reach of
  //! the thrust box while the body is aligned with the target frame (near-optimistic otherwise).
  bool assume_aligned = false;
};

//! Minimum path-length estimate (m), after section III.B: Algorithm 1 (min_distance_1d) lifted
//! to 3-D, for a goal at rest.
//!
//! With d = r_goal - r, e = v/|v|, d_par = e·d and d_perp = |d - d_par e|, the estimate is
//!   sqrt(L_par² + d_perp²),  L_par = min_distance_1d(0, |v|, d_par, a_e, a_e),
//! where a_e bounds the acceleration along e (see MinDistanceOptions). Admissible: the motion
//! along the fixed direction e is a 1-D double integrator with |accel| <= a_e that must end at
//! rest at d_par, so ∫|e·v| dt >= L_par; the motion across e must cover d_perp, so
//! ∫|v_perp| dt >= d_perp; and ∫|v| dt = ∫ sqrt(|e·v|² + |v_perp|²) dt >= sqrt(L_par² + d_perp²)
//! (Minkowski's inequality). It is never below the straight-line distance |d| and equals
//! Algorithm 1 when v is parallel to d. At rest it is |d|.
//!
//! A goal with a non-zero velocity is not covered by Algorithm 1: the estimate then falls back to
//! the straight-line distance |d|, which stays admissible.
class MinDistanceHeuristic {
 public:
  MinDistanceHeuristic() : MinDistanceHeuristic(SpacecraftParams{}, GoalRegion{}.state()) {}

  MinDistanceHeuristic(const SpacecraftParams& params, const State& goal,
                       const MinDistanceOptions& options = MinDistanceOptions{}) noexcept
      : goal_pos_(goal.segment<3>(kPos)),
        goal_at_rest_(goal.segment<3>(kVel).squaredNorm() == 0.0),
        options_(options) {
    const double inv_m = 1.0 / params.mass_kg;
    accel_box_mps2_ = params.max_thrust_N * inv_m;
    accel_iso_mps2_ = params.max_thrust_N.norm() * inv_m;
  }
  MinDistanceHeuristic(const SpacecraftParams& params, const GoalRegion& goal,
                       const MinDistanceOptions& options = MinDistanceOptions{}) noexcept
      : MinDistanceHeuristic(params, goal.state(), options) {}

  //! Heuristic interface, m.
  double operator()(const State& x) const noexcept {
    const Eigen::Vector3d d = goal_pos_ - x.segment<3>(kPos);
    const Eigen::Vector3d v = x.segment<3>(kVel);
    const double speed2 = v.squaredNorm();
    if (!goal_at_rest_ || speed2 == 0.0) return d.norm();
    const double speed = std::sqrt(speed2);
    const Eigen::Vector3d e = v / speed;
    const double a = options_.assume_aligned ? e.cwiseAbs().dot(accel_box_mps2_) : accel_iso_mps2_;
    const double d_par = e.dot(d);
    const double d_perp2 = std::fmax(0.0, d.squaredNorm() - d_par * d_par);
    const double l_par = min_distance_1d(0.0, speed, d_par, a, a);
    return std::sqrt(l_par * l_par + d_perp2);
  }

  const Eigen::Vector3d& goal_position_m() const noexcept { return goal_pos_; }
  const MinDistanceOptions& options() const noexcept { return options_; }

 private:
  Eigen::Vector3d goal_pos_;
  bool goal_at_rest_;
  MinDistanceOptions options_;
  Eigen::Vector3d accel_box_mps2_;
  double accel_iso_mps2_ = 0.0;
};

}  // namespace sbmpo::spacecraft
