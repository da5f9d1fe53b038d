#pragma once
//! @file rotation_phases.hpp
//! The analytic connector's rotations (guidance/connector.hpp, "Rotations"): the torque check
//! of a rate reference, the design of its angular acceleration, the tracking of a reference
//! ω_ref = s(t) e, and the de-spin and slew phases built on it.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/guidance/detail/segment_writer.hpp"

namespace sbmpo::spacecraft::detail {

template <class Dynamics>
class ConnectorRotations : public ConnectorCore<Dynamics> {
  using Base = ConnectorCore<Dynamics>;

 public:
  using Base::Base;

 protected:
  using Vec3 = Eigen::Vector3d;
  using Base::rotation_box_Nm;
  using Base::rot_seg_s;
  using Base::mul;
  using Base::box_scale;
  using Base::pieces_for;
  using Base::room;
  using Base::pos;
  using Base::quat;
  using Base::omega;
  using Base::inverse_dynamics;
  using Base::fail;
  using Base::emit_tracked;
  using Base::thrust_for;
  using Base::head_start_accel;
  using Base::model_;
  using Base::J_;
  using Base::reserve_;
  using Base::tau_carry_;

  // ---- rotations -----------------------------------------------------------------------------
  //! Torque check of a rotation reference about e: at s in {s_a, s_b}, ṡ = each of `sdots`, at
  //! the attitudes qs, the inverse-dynamics torque fits rotation_box_Nm().
  bool rotation_fits(const Vec3& e, double s_a, double s_b, const double* sdots, int nsd,
                     const Quat* qs, int nq) const noexcept {
    const Vec3 lim = rotation_box_Nm();
    const double ss[2] = {s_a, s_b};
    for (int iq = 0; iq < nq; ++iq)
      for (double s : ss)
        for (int k = 0; k < nsd; ++k) {
          const Vec3 tau = inverse_dynamics(s * e, qs[iq], sdots[k] * e, pos());
          for (int i = 0; i < 3; ++i)
            if (!(std::fabs(tau[i]) <= lim[i])) return false;
        }
    return true;
  }
  //! The body-rate ceiling of the rotation references: 90 % of the model's limit.
  double rate_cap_radps() const noexcept {
    const double lim = model_.options().max_angular_rate_radps;
    return lim > 0.0 && std::isfinite(lim) ? 0.9 * lim : std::numeric_limits<double>::infinity();
  }
  //! Largest α (rad/s²) for the rotation about e whose peak rate is peak(α) (file comment).
  template <class Peak>
  double design_alpha(const Vec3& e, double s_start, const Peak& peak, bool both_signs,
                      bool decelerate, const Quat* qs, int nq) const noexcept {
    double alpha = box_scale(mul(J_, e), rotation_box_Nm());
    if (!(alpha > 0.0) || !std::isfinite(alpha)) return 0.0;
    for (int it = 0; it < 80; ++it) {
      const double sd[2] = {decelerate ? -alpha : alpha, decelerate ? alpha : -alpha};
      if (rotation_fits(e, s_start, peak(alpha), sd, both_signs ? 2 : 1, qs, nq)) return alpha;
      alpha *= 0.8;
    }
    return 0.0;
  }

  //! Follow ω_ref = s(t) e from s0 through `arcs` arcs of constant ṡ (rad/s², s), the attitude
  //! reference being q_start ⊗ exp(θ(t) e). Thrust: the head start (when `thrust`) or none.
  bool track_rotation(const Vec3& e, double s0, const double* sdot, const double* dur, int arcs,
                      bool thrust) noexcept {
    const Quat q0 = quat();
    tau_carry_.setZero();
    double s = s0, theta = 0.0;
    for (int a = 0; a < arcs; ++a) {
      if (!(dur[a] > 0.0)) continue;
      const int pieces = pieces_for(dur[a], rot_seg_s(), room() - reserve_);
      if (pieces < 0) return fail(ConnectStatus::ExceedsCapacity);
      const double h = dur[a] / pieces;
      for (int i = 0; i < pieces; ++i) {
        const double s_end = s + sdot[a] * h;
        const double th_mid = theta + 0.5 * s * h + 0.125 * sdot[a] * h * h;
        const Quat q_mid = quat_multiply(q0, quat_from_rotation_vector_rad(th_mid * e));
        const Vec3 thr = thrust ? thrust_for(head_start_accel(h), q_mid) : Vec3::Zero();
        if (!emit_tracked(thr, s_end * e, q_mid, h)) return false;
        theta += s * h + 0.5 * sdot[a] * h * h;
        s = s_end;
      }
    }
    return true;
  }

  //! Phase 1: bring the body rate to zero about its own axis.
  bool despin(bool thrust) noexcept {
    const Vec3 w = omega();
    const double s0 = w.norm();
    if (!(s0 > 1e-15)) return true;
    const Vec3 e = w / s0;
    const Quat qs[1] = {quat()};
    const double alpha =
        design_alpha(e, s0, [](double) noexcept { return 0.0; }, false, true, qs, 1);
    if (!(alpha > 0.0)) return fail(ConnectStatus::StartRateTooHigh);
    const double sd[1] = {-alpha}, du[1] = {s0 / alpha};
    return track_rotation(e, s0, sd, du, 1, thrust);
  }

  //! A rest-to-rest rotation about a fixed body axis (triangular or trapezoidal rate profile).
  struct SlewPlan {
    bool ok = false;  //!< false: the torque box cannot follow any such profile
    Vec3 e = Vec3::UnitX();
    double sd[3] = {0.0, 0.0, 0.0}, du[3] = {0.0, 0.0, 0.0};
    int arcs = 0;
    double total_s = 0.0;
  };
  //! The slew from q_from to q_target about the fixed body axis of q_from⁻¹ q_target (the
  //! torque designed at the current position; nothing is emitted).
  SlewPlan plan_slew(const Quat& q_from, const Quat& q_target) const noexcept {
    SlewPlan p;
    const Vec3 phi = rotation_vector_rad(quat_multiply(quat_conjugate(q_from), q_target));
    const double theta = phi.norm();
    if (!(theta > 1e-12)) {
      p.ok = true;
      return p;
    }
    const Vec3 e = phi / theta;
    const Quat qs[3] = {q_from, quat_multiply(q_from, quat_from_rotation_vector_rad(0.5 * theta * e)),
                        q_target};
    const double cap = rate_cap_radps();
    const auto peak = [theta, cap](double a) noexcept { return std::fmin(std::sqrt(a * theta), cap); };
    const double alpha = design_alpha(e, 0.0, peak, true, false, qs, 3);
    if (!(alpha > 0.0)) return p;
    p.e = e;
    if (alpha * theta <= cap * cap) {  // triangular
      const double ta = std::sqrt(theta / alpha);
      p.sd[0] = alpha, p.du[0] = ta, p.sd[1] = -alpha, p.du[1] = ta;
      p.arcs = 2;
    } else {  // trapezoidal: accelerate to the cap, coast, brake
      const double ta = cap / alpha, th_a = 0.5 * cap * cap / alpha;
      p.sd[0] = alpha, p.du[0] = ta, p.sd[1] = 0.0, p.du[1] = (theta - 2.0 * th_a) / cap;
      p.sd[2] = -alpha, p.du[2] = ta;
      p.arcs = 3;
    }
    for (int a = 0; a < p.arcs; ++a) p.total_s += p.du[a];
    p.ok = true;
    return p;
  }
  //! Fly a plan made from the current attitude, thrust off.
  bool fly_slew(const SlewPlan& p) noexcept {
    if (!p.ok) return fail(ConnectStatus::StartRateTooHigh);
    return p.arcs == 0 || track_rotation(p.e, 0.0, p.sd, p.du, p.arcs, false);
  }

  //! Phase 3: rest-to-rest rotation to q_target about the fixed body axis of q⁻¹ q_target.
  bool slew(const Quat& q_target, bool thrust) noexcept {
    const SlewPlan p = plan_slew(quat(), q_target);
    if (!p.ok) return fail(ConnectStatus::StartRateTooHigh);
    if (p.arcs == 0) return true;
    return track_rotation(p.e, 0.0, p.sd, p.du, p.arcs, thrust);
  }


};

}  // namespace sbmpo::spacecraft::detail
