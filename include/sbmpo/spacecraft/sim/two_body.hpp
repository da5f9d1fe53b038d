#pragma once
//! @file two_body.hpp
//! The `two_body` truth: a Plant (flight/plant.hpp) in which the target and the chaser each move
//! in the Earth-centred inertial frame I under point-mass gravity, optionally with J2
//! (orbit.hpp), and the chaser is a rigid body with body-axis thrust and torque. The relative
//! state it reports is formed in the target's LVLH frame T, the frame the planner's HCW model
//! linearises about; nothing here is linearised.
//!
//! Integrated state (19), all in I except the body rate:
//!   r_t, v_t   the target (m, m/s)
//!   dr, dv     the chaser's offset from the target, r_c − r_t and v_c − v_t (m, m/s)
//!   q_IB       the chaser's attitude, body to I (scalar first)
//!   w_B        the chaser's INERTIAL angular velocity, body axes (rad/s)
//! with
//!   r_t'' = g(r_t),  dr'' = g(r_t + dr) − g(r_t) + R_IB u / m,
//!   q_IB' = ½ q_IB ⊗ (0, w_B),  w_B' = J⁻¹ (tau + tau_gg − w_B × J w_B),
//!   tau_gg = 3 mu / |r_c|³ · r̂_B × J r̂_B, r̂_B = R_IBᵀ r_c / |r_c|   (only with gravity_gradient).
//! Carrying the chaser as its offset is the same inertial motion as integrating r_c itself,
//! with the digits kept where they matter (|dr| is metres where |r_c| is 7e6 m); the gravity
//! difference is evaluated directly, which costs ~1e-15 m/s² of rounding.
//!
//! The State (state.hpp) as the planner's models define it (dynamics.hpp): r_T, v_T relative to
//! T in T, q body to T, and omega the body rate RELATIVE TO T in body axes. With the LVLH frame
//! of the target (R_IT, its rate Omega in T, orbit.hpp: lvlh_frame):
//!   r_T = R_ITᵀ dr,  v_T = R_ITᵀ dv − Omega × r_T,
//!   q_BT = q_IT* ⊗ q_IB,  omega = w_B − R(q_BT)ᵀ Omega,
//! and reset() inverts them. On a circular two-body orbit Omega = (0, 0, n) and omega is the
//! omega of hcw.hpp (whose omega_I = omega + Rᵀ c); on an eccentric or J2 orbit the frame rate
//! varies and Omega has an x component (the plane turns), which HCW leaves out.
//!
//! The target's elements (orbit.hpp: OrbitElements) are at t = 0; reset(x, t) places the
//! target where its orbit has it at t (integrating from the epoch when t != 0). The circular
//! default's radius comes from the scenario's mean motion: a = (mu / n²)^(1/3), so the target's
//! two-body period is the planner's 2 pi / n. With J2 on, those osculating elements are not a
//! J2-circular orbit; the target then moves as the Earth's oblateness makes it.
//!
//! Integration: Dormand-Prince 5(4) with error control (adaptive_integrator.hpp); `tolerance`
//! is its relative tolerance, with absolute floors of tolerance × (1 m, 1e-3 m/s, 1, 1e-3 rad/s)
//! on positions, velocities, quaternion and body rate. The control is constant within one
//! advance() (the actuator's pieces), so no step straddles a switch; the step size carries from
//! one advance() to the next. The quaternion is renormalised after each advance (the rotation
//! is taken from q/|q| inside). Nothing allocates; a failed integration leaves the state where
//! it stopped and makes ok() false (status() says why); with unusable settings (error() names
//! the key) nothing is integrated and state() is NaN.

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sbmpo/adaptive_integrator.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/sim/orbit.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft::sim {

//! Settings of the two-body truth (closed_loop.truth in the YAML when model: two_body).
struct TwoBodyOptions {
  //! The target's elements at t = 0; semi_major_axis_m = 0: from mean_motion_radps.
  OrbitElements target;
  //! The scenario's mean motion n, rad/s (the HCW block's, or from its altitude); used when
  //! target.semi_major_axis_m is 0.
  double mean_motion_radps = 0.0;
  bool j2 = false;               //!< add the Earth's J2 to both bodies' gravity
  bool gravity_gradient = false; //!< the exact gravity-gradient torque on the chaser
  double tolerance = 1e-10;      //!< relative local error tolerance, [1e-14, 1e-4]
  int max_steps_per_advance = 200000;  //!< per advance() call; beyond it ok() turns false

  //! The elements with the semi-major axis filled in from the mean motion when it is 0.
  OrbitElements resolved_elements() const noexcept {
    OrbitElements el = target;
    if (el.semi_major_axis_m == 0.0 && mean_motion_radps > 0.0)
      el.semi_major_axis_m = OrbitElements::semi_major_axis_for_mean_motion_m(mean_motion_radps);
    return el;
  }
  //! nullptr, or the YAML key of the first bad setting.
  const char* validate() const noexcept {
    if (target.semi_major_axis_m == 0.0 &&
        (!(mean_motion_radps > 0.0) || !(mean_motion_radps <= 0.01) || !std::isfinite(mean_motion_radps)))
      return "dynamics.mean_motion_rad_s";
    if (const char* e = resolved_elements().validate()) return e;
    if (!(tolerance >= 1e-14 && tolerance <= 1e-4)) return "closed_loop.truth.tolerance";
    if (max_steps_per_advance < 1) return "closed_loop.truth.max_steps";
    return nullptr;
  }
};

//! The two-body (+J2) truth (file comment). Meets check_plant.
class TwoBodyPlant {
 public:
  using Vec = Eigen::Matrix<double, 19, 1>;
  static constexpr int kRt = 0, kVt = 3, kDr = 6, kDv = 9, kQ = 12, kW = 16;

  //! Invalid craft or options are kept but make ok() false (error() names the key); advance()
  //! then does nothing.
  explicit TwoBodyPlant(const SpacecraftParams& craft = SpacecraftParams{},
                        const TwoBodyOptions& options = TwoBodyOptions{}) noexcept
      : craft_(craft), opt_(options) {
    error_ = craft_.validate();
    if (error_ == nullptr) error_ = opt_.validate();
    gravity_.j2 = opt_.j2 ? kEarthJ2 : 0.0;
    if (error_ == nullptr) {
      inv_mass_ = 1.0 / craft_.mass_kg;
      inv_inertia_ = craft_.inertia_kgm2.inverse();
      elements_ = opt_.resolved_elements();
    }
    integ_.rel_tol = opt_.tolerance;
    integ_.max_steps = opt_.max_steps_per_advance;
    const double t = opt_.tolerance;
    abs_tol_.segment<3>(kRt).setConstant(t);
    abs_tol_.segment<3>(kVt).setConstant(1e-3 * t);
    abs_tol_.segment<3>(kDr).setConstant(t);
    abs_tol_.segment<3>(kDv).setConstant(1e-3 * t);
    abs_tol_.segment<4>(kQ).setConstant(t);
    abs_tol_.segment<3>(kW).setConstant(1e-3 * t);
    State x = State::Zero();
    x[kQuat] = 1.0;
    reset(x, 0.0);
  }

  void reset(const State& x_T, double t_s) noexcept {
    status_ = AdaptiveStatus::Ok;
    hint_ = 0.0;
    t_ = 0.0;
    if (error_ != nullptr) return;
    const InertialState s0 = state_from_elements(elements_, gravity_.mu_m3ps2);
    y_.setZero();
    y_.segment<3>(kRt) = s0.r_m;
    y_.segment<3>(kVt) = s0.v_mps;
    y_[kQ] = 1.0;
    if (t_s != 0.0) {  // the target alone (a free point at the target, no spin) to t_s
      if (!(t_s > 0.0)) {
        status_ = AdaptiveStatus::BadInput;
        return;
      }
      integrate(Control::Zero(), t_s);
      if (status_ != AdaptiveStatus::Ok) return;
    }
    t_ = t_s;
    set_relative(x_T);
  }

  void advance(const Control& applied_body, double dt_s) noexcept {
    if (error_ != nullptr || status_ != AdaptiveStatus::Ok) return;
    if (!(dt_s > 0.0)) {
      if (!(dt_s == 0.0)) status_ = AdaptiveStatus::BadInput;
      return;
    }
    integrate(applied_body, dt_s);
    const double qn = y_.segment<4>(kQ).norm();
    if (qn > 0.0) y_.segment<4>(kQ) /= qn;
  }

  //! The relative state in T (file comment).
  State state() const noexcept {
    if (error_ != nullptr) return State::Constant(std::numeric_limits<double>::quiet_NaN());
    const LvlhFrame f = frame();
    const Eigen::Vector3d dr = y_.segment<3>(kDr), dv = y_.segment<3>(kDv);
    State x;
    const Eigen::Vector3d r_T = f.r_it.transpose() * dr;
    x.segment<3>(kPos) = r_T;
    x.segment<3>(kVel) = f.r_it.transpose() * dv - f.omega_T_radps.cross(r_T);
    const Quat q_it = quat_from_rotation_matrix(f.r_it);
    Quat q = quat_normalized(quat_multiply(quat_conjugate(q_it), y_.segment<4>(kQ)));
    if (q[0] < 0.0) q = -q;
    x.segment<4>(kQuat) = q;
    x.segment<3>(kOmega) = y_.segment<3>(kW) - rotation_matrix(q).transpose() * f.omega_T_radps;
    return x;
  }
  double time_s() const noexcept { return t_; }

  bool ok() const noexcept { return error_ == nullptr && status_ == AdaptiveStatus::Ok; }
  AdaptiveStatus status() const noexcept { return status_; }
  const char* error() const noexcept { return error_; }

  //! Inertial states and the target's LVLH frame now, for tests and diagnostics.
  InertialState target_inertial() const noexcept { return {y_.segment<3>(kRt), y_.segment<3>(kVt)}; }
  InertialState chaser_inertial() const noexcept {
    return {y_.segment<3>(kRt) + y_.segment<3>(kDr), y_.segment<3>(kVt) + y_.segment<3>(kDv)};
  }
  Quat attitude_body_to_inertial() const noexcept { return y_.segment<4>(kQ); }
  Eigen::Vector3d inertial_rate_body_radps() const noexcept { return y_.segment<3>(kW); }
  LvlhFrame frame() const noexcept {
    const Eigen::Vector3d r = y_.segment<3>(kRt);
    return lvlh_frame(r, y_.segment<3>(kVt), gravity_.acceleration_mps2(r));
  }
  const Gravity& gravity() const noexcept { return gravity_; }
  const OrbitElements& elements() const noexcept { return elements_; }
  const TwoBodyOptions& options() const noexcept { return opt_; }
  //! Work done so far: accepted and rejected steps, derivative evaluations (since construction).
  long steps_accepted() const noexcept { return accepted_; }
  long steps_rejected() const noexcept { return rejected_; }
  long evaluations() const noexcept { return evaluations_; }

  //! d/dt of the integrated state (file comment), for a body control u held constant.
  Vec derivative(const Vec& y, const Control& u) const noexcept {
    Vec d;
    const Eigen::Vector3d rt = y.segment<3>(kRt), dr = y.segment<3>(kDr);
    const Eigen::Vector3d rc = rt + dr;
    const Eigen::Vector3d gt = gravity_.acceleration_mps2(rt);
    const Quat q = y.segment<4>(kQ);
    const double qn2 = q.squaredNorm();
    const Quat qu = q / std::sqrt(qn2);
    const Eigen::Vector3d w = y.segment<3>(kW);
    d.segment<3>(kRt) = y.segment<3>(kVt);
    d.segment<3>(kVt) = gt;
    d.segment<3>(kDr) = y.segment<3>(kDv);
    d.segment<3>(kDv) = (gravity_.acceleration_mps2(rc) - gt) + inv_mass_ * rotate(qu, u.segment<3>(kThrust));
    d.segment<4>(kQ) = 0.5 * quat_multiply(q, Quat(0.0, w[0], w[1], w[2]));
    const Eigen::Matrix3d& j = craft_.inertia_kgm2;
    Eigen::Vector3d tau = u.segment<3>(kTorque) - w.cross(j * w);
    if (opt_.gravity_gradient) {
      const double rn = rc.norm();
      const Eigen::Vector3d rb = rotate(quat_conjugate(qu), rc / rn);
      tau += (3.0 * gravity_.mu_m3ps2 / (rn * rn * rn)) * rb.cross(j * rb);
    }
    d.segment<3>(kW) = inv_inertia_ * tau;
    return d;
  }

 private:
  void integrate(const Control& u, double dt_s) noexcept {
    const auto f = [this, &u](double, const Vec& y) noexcept { return derivative(y, u); };
    const AdaptiveReport r = dormand_prince_integrate(f, t_, y_, t_ + dt_s, abs_tol_, integ_, hint_);
    accepted_ += r.accepted;
    rejected_ += r.rejected;
    evaluations_ += r.evaluations;
    status_ = r.status;
    if (r.ok()) {
      hint_ = r.next_step;
      t_ += dt_s;
    } else {
      t_ = r.t_reached;
    }
  }

  //! Place the chaser at x_T relative to the target's current state (file comment, inverted).
  void set_relative(const State& x_T) noexcept {
    const LvlhFrame f = frame();
    const Eigen::Vector3d r_T = x_T.segment<3>(kPos), v_T = x_T.segment<3>(kVel);
    y_.segment<3>(kDr) = f.r_it * r_T;
    y_.segment<3>(kDv) = f.r_it * (v_T + f.omega_T_radps.cross(r_T));
    const Quat q_bt = quat_normalized(x_T.segment<4>(kQuat));
    Quat q_ib = quat_normalized(quat_multiply(quat_from_rotation_matrix(f.r_it), q_bt));
    y_.segment<4>(kQ) = q_ib;
    y_.segment<3>(kW) = x_T.segment<3>(kOmega) + rotation_matrix(q_bt).transpose() * f.omega_T_radps;
  }

  SpacecraftParams craft_;
  TwoBodyOptions opt_;
  OrbitElements elements_;
  Gravity gravity_;
  const char* error_ = nullptr;
  double inv_mass_ = 0.0;
  Eigen::Matrix3d inv_inertia_ = Eigen::Matrix3d::Zero();
  AdaptiveOptions integ_;
  Vec abs_tol_ = Vec::Zero();
  Vec y_ = Vec::Zero();
  double t_ = 0.0;
  double hint_ = 0.0;
  AdaptiveStatus status_ = AdaptiveStatus::Ok;
  long accepted_ = 0, rejected_ = 0, evaluations_ = 0;
};

static_assert(check_plant<TwoBodyPlant>::value, "TwoBodyPlant meets the Plant interface");

}  // namespace sbmpo::spacecraft::sim
