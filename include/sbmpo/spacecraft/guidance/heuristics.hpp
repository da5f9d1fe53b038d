#pragma once
//! @file heuristics.hpp
//! Cost-to-go estimates for the spacecraft planner (the Heuristic interface of concepts.hpp).
//! Each type is a pure estimate with no weight: the planner applies `heuristic_weight`. Pick one
//! at compile time as the Heuristic template argument of the planner:
//!
//! | type                               | units | pair with               | paper                  |
//! |------------------------------------|-------|-------------------------|------------------------|
//! | MinTimeHeuristic                   | s     | ElapsedTimeCost         | section III.A, eq. (6) |
//! | MinDistanceHeuristic               | m     | PathLengthCost (arc)    | section III.B, alg. 1  |
//! | MinFuelL2Heuristic                 | m/s   | DeltaVL2Cost            | future work (sec. V)   |
//! | MinFuelL1Heuristic                 | m/s   | DeltaVL1Cost            | future work (sec. V)   |
//!
//! Each is `Basic...Heuristic<Dynamics>` for the FreeSpace policy of the paper; instantiate
//! `BasicMinTimeHeuristic<Hcw>` etc. for a plan flown under Hill-Clohessy-Wiltshire dynamics
//! (dynamics/hcw.hpp). Under a rotating-frame policy the estimates widen their acceleration
//! bounds by the natural acceleration the chaser can meet on the way (detail::NaturalReach), so
//! that they stay admissible; see each type.
//!
//! All estimate the cost to the exact goal state. A GoalRegion with tolerances is entered a
//! little earlier than the exact goal, so near the goal the estimate can exceed the cost to the
//! region by the cost of covering the tolerances; A* stays optimal up to that slack.
//!
//! "Admissible" below is always with respect to the continuous model of model.hpp with controls
//! inside the boxes of SpacecraftParams; the sampled search graph can only cost more. Every
//! claim is checked by integrating random control programs backwards from goal states, which
//! gives start states with a known achievable cost (tests/spacecraft/test_heuristic_backward.cpp,
//! 2 000 programs per heuristic; tests/slow/, 100 000, `ctest -L slow`). The figures quoted here
//! are from those runs.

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
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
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
//! Non-increasing in the bounds (s falls as a_brake grows).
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

namespace detail {

//! What a dynamics policy's natural acceleration can do to a chaser on its way to the goal,
//! for the rotating-frame widening of the heuristics. Read once, at construction, from the
//! policy's members: b = a_nat(0, 0), K_r e_i = a_nat(e_i, 0) − b, K_v e_i = a_nat(0, e_i) − b.
//!
//! With ρ = |r|, σ = |v| and a chaser whose thrust acceleration is at most a:
//!   ρ' <= σ,   σ' = v̂·(a_thrust + b + K_r r + K_v v) <= a + |b| + ‖K_r‖ ρ + μ σ,
//! with μ the largest eigenvalue of the symmetric part of K_v. `valid` requires the policy to be
//! affine (checked at one off-axis point) and μ = 0, which holds for FreeSpace and Hcw: the HCW
//! velocity term is the Coriolis term −2c × v, skew, so it turns v without changing |v|. Then
//! (comparison lemma for this cooperative system) ρ and σ stay below the solution of
//! ρ'' = c0 + k² ρ, c0 = a + |b|, k² = ‖K_r‖:
//!   ρ(t) <= ρ0 + σ0 sinh(kt)/k + (c0 + k² ρ0) (cosh kt − 1)/k²
//!   σ(t) <= σ0 cosh(kt) + (c0 + k² ρ0) sinh(kt)/k
//! (t² / 2 and t for k = 0), both non-decreasing in t. Along a path of length L (time-free) the
//! energy form gives σ² <= σ0² + 2 L (c0 + k² (ρ0 + L)) and ρ <= ρ0 + L. A policy that is not
//! affine, or whose velocity term does work, gets valid = false and the heuristics fall back to
//! bounds that do not use the dynamics (documented on each).
struct NaturalReach {
  bool valid = false;
  double b_mps2 = 0.0;  //!< |a_nat(0, 0)|
  double k2_ps2 = 0.0;  //!< ‖K_r‖ (spectral norm), 1/s²

  NaturalReach() = default;
  template <class Dynamics>
  explicit NaturalReach(const Dynamics& d) noexcept {
    const Eigen::Vector3d z = Eigen::Vector3d::Zero();
    const Eigen::Vector3d b = d.natural_acceleration_mps2(z, z);
    Eigen::Matrix3d kr, kv;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
      kr.col(i) = d.natural_acceleration_mps2(e, z) - b;
      kv.col(i) = d.natural_acceleration_mps2(z, e) - b;
    }
    const Eigen::Vector3d rt(0.37, -1.21, 0.83), vt(-0.52, 0.44, 1.17);
    const Eigen::Vector3d lin = b + kr * rt + kv * vt;
    const double scale = b.norm() + (kr * rt).norm() + (kv * vt).norm();
    const bool affine = (d.natural_acceleration_mps2(rt, vt) - lin).norm() <= 1e-9 * scale + 1e-300;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> sym(0.5 * (kv + kv.transpose()),
                                                             Eigen::EigenvaluesOnly);
    const double mu = sym.eigenvalues()[2];
    const bool workless = mu <= 1e-12 * (kv.norm() + 1e-300);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rr(kr.transpose() * kr,
                                                            Eigen::EigenvaluesOnly);
    b_mps2 = b.norm();
    k2_ps2 = std::sqrt(std::fmax(0.0, rr.eigenvalues()[2]));
    valid = affine && workless && b.allFinite() && kr.allFinite() && kv.allFinite();
  }

  //! Bounds on |r| and |v| (m, m/s) over [0, t_s] from (ρ0, σ0) with thrust acceleration <= a.
  void over_time(double rho0_m, double sigma0_mps, double a_mps2, double t_s, double& range_m,
                 double& speed_mps) const noexcept {
    const double c0 = a_mps2 + b_mps2;
    const double k = std::sqrt(k2_ps2);
    const double kt = k * t_s;
    if (!(kt > 1e-8)) {  // series limit (relative error below 1e-16)
      range_m = rho0_m + sigma0_mps * t_s + 0.5 * (c0 + k2_ps2 * rho0_m) * t_s * t_s;
      speed_mps = sigma0_mps + (c0 + k2_ps2 * rho0_m) * t_s;
      return;
    }
    const double sh = std::sinh(kt), hs = std::sinh(0.5 * kt);
    const double f = c0 + k2_ps2 * rho0_m;
    range_m = rho0_m + sigma0_mps * sh / k + f * 2.0 * hs * hs / k2_ps2;
    speed_mps = sigma0_mps * std::cosh(kt) + f * sh / k;
  }

  //! Bounds on |r| and |v| along any path of length <= L_m from (ρ0, σ0).
  void over_length(double rho0_m, double sigma0_mps, double a_mps2, double L_m, double& range_m,
                   double& speed_mps) const noexcept {
    range_m = rho0_m + L_m;
    const double c = a_mps2 + b_mps2 + k2_ps2 * range_m;
    speed_mps = std::sqrt(sigma0_mps * sigma0_mps + 2.0 * c * L_m);
  }
};

}  // namespace detail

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
//! gamma = 0 and the bound is the free-space one. For rotating policies other than Hcw (whose
//! natural torque has no known bound) the attitude bound is 0.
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
      if constexpr (std::is_same<Dynamics, Hcw>::value) {
        const double gg = dynamics.gravity_gradient ? 1.5 * n * n * dl : 0.0;
        geo_beta_radps2_ = (gg + 0.5 * n * n * dl) * inv_lambda_min_;
        geo_gamma_ps_ = n * dl * inv_lambda_min_;
        geo_valid_ = true;
      } else {
        geo_valid_ = false;
      }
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
//! The cost it bounds is the flown arc length. Pair it with PathLengthCost in its default
//! (arc) mode, exact for edges of constant target-frame acceleration: against the chord mode
//! the sum of edge costs can be shorter than the arc (the issue measured h at 1.95x the chord
//! cost near the goal).
//!
//! Consistency is not proven in general (e turns with v from one state to the next); the
//! consistency test (tests/spacecraft/test_heuristic_consistency.cpp) found no violation on
//! 20 000 random edges against the arc cost (3 against the chord, and on edges that end inside
//! the goal tolerance the chord pairing drops by up to 3.5x the edge's chord).
//!
//! Rotating frame (e.g. Hcw): a_e becomes a_e + A, A = natural_acceleration_bound_mps2(R, V),
//! with R, V the range and speed reachable along a path of length L (detail::NaturalReach
//! ::over_length). With g(L) the estimate widened for length L, the true minimum length L*
//! satisfies L* >= min(L, g(L)) for every L (as for the minimum time), and L = the free-space
//! estimate gives an admissible g(L). A policy that fails NaturalReach's checks gets |d|.
//!
//! A goal with a non-zero velocity is not covered by Algorithm 1: the estimate then falls back to
//! the straight-line distance |d|, which stays admissible.
template <class Dynamics = FreeSpace>
class BasicMinDistanceHeuristic {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using DynamicsType = Dynamics;

  BasicMinDistanceHeuristic()
      : BasicMinDistanceHeuristic(SpacecraftParams{}, GoalRegion{}.state()) {}

  BasicMinDistanceHeuristic(const SpacecraftParams& params, const State& goal,
                            const MinDistanceOptions& options = MinDistanceOptions{},
                            const Dynamics& dynamics = Dynamics{}) noexcept
      : goal_pos_(goal.segment<3>(kPos)),
        goal_at_rest_(goal.segment<3>(kVel).squaredNorm() == 0.0),
        options_(options),
        dynamics_(dynamics),
        reach_(dynamics) {
    const double inv_m = 1.0 / params.mass_kg;
    accel_box_mps2_ = params.max_thrust_N * inv_m;
    accel_iso_mps2_ = params.max_thrust_N.norm() * inv_m;
  }
  BasicMinDistanceHeuristic(const SpacecraftParams& params, const GoalRegion& goal,
                            const MinDistanceOptions& options = MinDistanceOptions{},
                            const Dynamics& dynamics = Dynamics{}) noexcept
      : BasicMinDistanceHeuristic(params, goal.state(), options, dynamics) {}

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
    if constexpr (!Dynamics::kRotatingFrame) {
      return std::sqrt(l_par * l_par + d_perp2);
    } else {
      if (!reach_.valid) return d.norm();
      const double l0 = std::sqrt(l_par * l_par + d_perp2);
      double range, top_speed;
      reach_.over_length(x.segment<3>(kPos).norm(), speed, accel_iso_mps2_, l0, range, top_speed);
      const double aw = a + dynamics_.natural_acceleration_bound_mps2(range, top_speed);
      const double lw = min_distance_1d(0.0, speed, d_par, aw, aw);
      return std::sqrt(lw * lw + d_perp2);
    }
  }

  const Eigen::Vector3d& goal_position_m() const noexcept { return goal_pos_; }
  const MinDistanceOptions& options() const noexcept { return options_; }
  const Dynamics& dynamics() const noexcept { return dynamics_; }

 private:
  Eigen::Vector3d goal_pos_;
  bool goal_at_rest_;
  MinDistanceOptions options_;
  Dynamics dynamics_;
  detail::NaturalReach reach_;
  Eigen::Vector3d accel_box_mps2_;
  double accel_iso_mps2_ = 0.0;
};

//! The paper's case: FreeSpace dynamics.
using MinDistanceHeuristic = BasicMinDistanceHeuristic<FreeSpace>;

//! Delta-v lower bound (m/s) for the minimum-fuel objective, DeltaVL2Cost (`Norm` = L2) or
//! DeltaVL1Cost (`Norm` = L1).
//!
//! Free space (any policy with kRotatingFrame = false): |v_goal − v|. The velocity changes only
//! by thrust, v' = R(q)u/m, so ∫|u|₂/m dt >= |∫R(q)u/m dt| = |v_goal − v| (admissible and
//! consistent for L2). For L1, |u|₁ >= |u|₂ for every u, so the same number bounds the L1 cost.
//! It is also the tight bound for L1: the reaction wheels turn the body for free, so the optimal
//! L1 manoeuvre slews first and burns along a single body axis, where |u|₁ = |u|₂. (A bound
//! that used |R(q)ᵀ Δv|₁ at the current attitude would overestimate, by up to √3.)
//!
//! Hcw: the natural motion changes v for free (a chaser on a 2:1 relative ellipse passes its
//! along-track tips at half its radial-crossing speed), and with no bound on the flight time
//! |v_goal − v| is not admissible (by an unbounded ratio, on long drifts). The bound used instead
//! rests on three quantities that free drift keeps constant and thrust changes at a bounded rate
//! (from HCW 1-3, a = the thrust acceleration in T):
//!   x_c = 4x + 2ẏ/n          (radial offset of the drift centre)  x_c' = (2/n) a_y
//!   p   = (3x + 2ẏ/n, ẋ/n)   (in-plane ellipse, turns at n)    |p|' <= (2/n) |a_xy|
//!   A_z = sqrt(n² z² + ż²)  (out-of-plane amplitude × n)      A_z' <= |a_z|
//! so the in-plane and out-of-plane delta-v are at least D_xy = (n/2) max(|Δx_c|, |Δ|p||) and
//! D_z = |ΔA_z| (Δ: goal minus current), and by Minkowski's inequality the total is at least
//! sqrt(D_xy² + D_z²). Admissible and consistent for any flight time; as n -> 0 it tends to
//! sqrt(ẋ²/4 + ẏ² + ż²), below the free-space value (the price of allowing arbitrarily long
//! drifts). Other rotating policies get 0 (uniform-cost search).
template <class Dynamics = FreeSpace, DeltaVNorm Norm = DeltaVNorm::L2>
class BasicMinFuelHeuristic {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using DynamicsType = Dynamics;
  static constexpr DeltaVNorm kNorm = Norm;

  BasicMinFuelHeuristic() : BasicMinFuelHeuristic(GoalRegion{}.state()) {}
  explicit BasicMinFuelHeuristic(const State& goal, const Dynamics& dynamics = Dynamics{}) noexcept
      : goal_v_(goal.segment<3>(kVel)), dynamics_(dynamics) {
    if constexpr (std::is_same<Dynamics, Hcw>::value) {
      n_ = dynamics.mean_motion_radps;
      invariants(goal, goal_xc_, goal_p_, goal_az_);
    }
  }
  explicit BasicMinFuelHeuristic(const GoalRegion& goal, const Dynamics& dynamics = Dynamics{}) noexcept
      : BasicMinFuelHeuristic(goal.state(), dynamics) {}

  //! Heuristic interface, m/s.
  double operator()(const State& x) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      return (goal_v_ - x.segment<3>(kVel)).norm();
    } else if constexpr (std::is_same<Dynamics, Hcw>::value) {
      double xc, p, az;
      invariants(x, xc, p, az);
      const double dxy = 0.5 * n_ * std::fmax(std::fabs(goal_xc_ - xc), std::fabs(goal_p_ - p));
      const double dz = goal_az_ - az;
      return std::sqrt(dxy * dxy + dz * dz);
    } else {
      return 0.0;
    }
  }

  const Dynamics& dynamics() const noexcept { return dynamics_; }

 private:
  //! The HCW drift invariants of x (class comment): x_c (m), |p| (m), A_z (m/s).
  void invariants(const State& x, double& xc, double& p, double& az) const noexcept {
    const double n = n_;
    const double rx = x[kPos], rz = x[kPos + 2];
    const double vx = x[kVel], vy = x[kVel + 1], vz = x[kVel + 2];
    xc = 4.0 * rx + 2.0 * vy / n;
    const double p1 = 3.0 * rx + 2.0 * vy / n, p2 = vx / n;
    p = std::sqrt(p1 * p1 + p2 * p2);
    az = std::sqrt(n * n * rz * rz + vz * vz);
  }

  Eigen::Vector3d goal_v_;
  Dynamics dynamics_;
  double n_ = 0.0;
  double goal_xc_ = 0.0, goal_p_ = 0.0, goal_az_ = 0.0;
};

//! Free-space minimum-fuel heuristics, one per fuel cost (the same value: see above).
using MinFuelL2Heuristic = BasicMinFuelHeuristic<FreeSpace, DeltaVNorm::L2>;
using MinFuelL1Heuristic = BasicMinFuelHeuristic<FreeSpace, DeltaVNorm::L1>;

}  // namespace sbmpo::spacecraft
