#pragma once
//! @file tracking.hpp
//! Tracking control between replans: the plan's feed-forward plus feedback on the estimated
//! error, at the control rate, saturated at the thrust and torque limits.
//!
//! ### The law
//! With the reference (r_ref, v_ref, q_ref, omega_ref) and the feed-forward control (u_ff thrust
//! N, tau_ff torque N m, in the reference's body frame) of the plan at the current time, and the
//! estimate (r, v, q, omega):
//!
//!   a_fb = -kp (r - r_ref) - kd (v - v_ref)                  target frame T, m/s²
//!   u    = clip( R(q)ᵀ (R(q_ref) u_ff + m a_fb) )            body thrust, N
//!   phi  = log(q_ref* ⊗ q)        (attitude_error_rad)       body axes, rad
//!   tau  = clip( tau_ff + J (-kpa phi - kda (omega - omega_ref)) )    body torque, N m
//!
//! clip() limits each body axis to its box (|u_k| <= max_thrust_N[k], |tau_k| <= max_torque_Nm[k]):
//! the thrusters of one axis saturate alone, the others keep their authority. A thrust component
//! whose thruster may not fire (ThrustMask: a plume rule near a port) is zeroed first. The feed-forward
//! is turned from the reference attitude into the estimated one, so an attitude error does not
//! point the plan's thrust the wrong way. Each axis of the error is then a sampled second-order
//! loop, e'' + 2 zeta w e' + w² e = 0 while unsaturated (the natural acceleration under HCW,
//! n² ~ 1e-6 s⁻², is far below w², and the plan's feed-forward carries it anyway).
//!
//! ### The gains, from the vehicle (tracking_gains)
//! kp = w², kd = 2 zeta w (translation, bandwidth w) and kpa = wa², kda = 2 zeta wa (attitude):
//!  - authority: a design error e_d (position) or theta_d (attitude) is corrected with at most a
//!    fraction beta of the smallest authority along any axis, a_min = min_k max_thrust_N[k] / m
//!    (every direction of the thrust box reaches it) and alpha_min = min_k max_torque_Nm[k] /
//!    lambda_max(J): w = sqrt(beta a_min / e_d), wa = sqrt(beta alpha_min / theta_d);
//!  - sampling: w T and wa T at most `max_bandwidth_period` (0.2) for the control period T, so
//!    the zero-order-hold loop stays well damped (its discrete poles are those of the continuous
//!    loop to within (w T)² / 12);
//!  - zeta = 1 (critical damping): no overshoot toward the obstacles the plan passes near.
//! Table 2 vehicle (100 kg, 1 N, 16.67 kg m², 0.055 N m), 1 Hz, defaults (e_d 1 m, theta_d
//! 0.1 rad, beta 0.5): w = 0.0707 rad/s (a 89 s period), wa = 0.128 rad/s.
//!
//! Everything here is noexcept, allocation-free and O(1).

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! How the gains are chosen (file comment). Units in the names.
struct TrackingDesign {
  double position_error_m = 1.0;       //!< e_d
  double attitude_error_rad = 0.1;     //!< theta_d
  double authority_fraction = 0.5;     //!< beta, in (0, 1]
  double damping = 1.0;                //!< zeta
  double max_bandwidth_period = 0.2;   //!< the cap on w T
};

struct TrackingGains {
  double kp_per_s2 = 0.0, kd_per_s = 0.0;          //!< translation
  double kpa_per_s2 = 0.0, kda_per_s = 0.0;        //!< attitude
  double bandwidth_radps = 0.0, attitude_bandwidth_radps = 0.0;
};

//! The gains for `craft` at a control period of `control_period_s` (file comment).
inline TrackingGains tracking_gains(const SpacecraftParams& craft, double control_period_s,
                                    const TrackingDesign& d = TrackingDesign{}) noexcept {
  TrackingGains g;
  const double a_min = craft.max_thrust_N.minCoeff() / craft.mass_kg;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(craft.inertia_kgm2, Eigen::EigenvaluesOnly);
  const double j_max = eig.eigenvalues().maxCoeff();
  const double alpha_min = craft.max_torque_Nm.minCoeff() / j_max;
  const double cap = control_period_s > 0.0 ? d.max_bandwidth_period / control_period_s : 1e300;
  g.bandwidth_radps = std::min(std::sqrt(d.authority_fraction * a_min / d.position_error_m), cap);
  g.attitude_bandwidth_radps = std::min(std::sqrt(d.authority_fraction * alpha_min / d.attitude_error_rad), cap);
  g.kp_per_s2 = g.bandwidth_radps * g.bandwidth_radps;
  g.kd_per_s = 2.0 * d.damping * g.bandwidth_radps;
  g.kpa_per_s2 = g.attitude_bandwidth_radps * g.attitude_bandwidth_radps;
  g.kda_per_s = 2.0 * d.damping * g.attitude_bandwidth_radps;
  return g;
}

//! Which thrusters may fire: allowed[k][0] for +u_k (exhaust along -e_k of the body),
//! allowed[k][1] for -u_k. The tracking law zeroes a thrust component whose thruster may not
//! fire (a plume rule near a docking port: hazards.hpp, thrust_mask_of).
struct ThrustMask {
  bool allowed[3][2] = {{true, true}, {true, true}, {true, true}};
  bool all() const noexcept {
    for (const auto& a : allowed)
      if (!a[0] || !a[1]) return false;
    return true;
  }
};

//! u clipped per body axis to the boxes of `craft`; `saturated` set when a component was cut.
inline Control clip_to_limits(const Control& u, const SpacecraftParams& craft, bool* saturated = nullptr) noexcept {
  Control c = u;
  bool sat = false;
  for (int k = 0; k < 3; ++k) {
    const double ft = craft.max_thrust_N[k], tt = craft.max_torque_Nm[k];
    if (std::fabs(c[kThrust + k]) > ft) {
      c[kThrust + k] = std::copysign(ft, c[kThrust + k]);
      sat = true;
    }
    if (std::fabs(c[kTorque + k]) > tt) {
      c[kTorque + k] = std::copysign(tt, c[kTorque + k]);
      sat = true;
    }
  }
  if (!c.allFinite()) {
    c.setZero();
    sat = true;
  }
  if (saturated != nullptr) *saturated = sat;
  return c;
}

//! The tracking law (file comment).
class TrackingController {
 public:
  TrackingController() = default;
  TrackingController(const SpacecraftParams& craft, const TrackingGains& gains) noexcept
      : craft_(craft), gains_(gains) {}

  //! The body command at the estimate `x` for the reference `ref` and the feed-forward `u_ff`
  //! (body of the reference); `saturated` tells whether an axis was clipped.
  Control command(const State& x, const State& ref, const Control& u_ff, bool* saturated = nullptr,
                  const ThrustMask& mask = ThrustMask{}) const noexcept {
    const Eigen::Vector3d a_fb = -gains_.kp_per_s2 * (x.segment<3>(kPos) - ref.segment<3>(kPos)) -
                                 gains_.kd_per_s * (x.segment<3>(kVel) - ref.segment<3>(kVel));
    const Quat q = x.segment<4>(kQuat), q_ref = ref.segment<4>(kQuat);
    const Eigen::Vector3d f_T = rotate(q_ref, u_ff.segment<3>(kThrust)) + craft_.mass_kg * a_fb;
    const Eigen::Vector3d phi = attitude_error_rad(q, q_ref);
    const Eigen::Vector3d alpha = -gains_.kpa_per_s2 * phi -
                                  gains_.kda_per_s * (x.segment<3>(kOmega) - ref.segment<3>(kOmega));
    Control u;
    u.segment<3>(kThrust) = rotate(quat_conjugate(q), f_T);
    u.segment<3>(kTorque) = u_ff.segment<3>(kTorque) + craft_.inertia_kgm2 * alpha;
    for (int k = 0; k < 3; ++k)
      if (!mask.allowed[k][u[kThrust + k] > 0.0 ? 0 : 1]) u[kThrust + k] = 0.0;
    return clip_to_limits(u, craft_, saturated);
  }

  //! The body command that applies the target-frame acceleration `a_T` (m/s²) at attitude `q`
  //! and damps the body rate `omega` (the fallbacks' law), clipped.
  Control accelerate(const Quat& q, const Eigen::Vector3d& omega, const Eigen::Vector3d& a_T,
                     bool damp_rate = true) const noexcept {
    Control u;
    u.segment<3>(kThrust) = rotate(quat_conjugate(q), craft_.mass_kg * a_T);
    u.segment<3>(kTorque) = damp_rate ? Eigen::Vector3d(craft_.inertia_kgm2 * (-gains_.kda_per_s * omega))
                                      : Eigen::Vector3d::Zero();
    return clip_to_limits(u, craft_);
  }

  const TrackingGains& gains() const noexcept { return gains_; }
  const SpacecraftParams& craft() const noexcept { return craft_; }

 private:
  SpacecraftParams craft_{};
  TrackingGains gains_{};
};

}  // namespace sbmpo::spacecraft
