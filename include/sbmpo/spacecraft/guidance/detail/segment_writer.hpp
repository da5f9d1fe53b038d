#pragma once
//! @file segment_writer.hpp
//! The analytic connector's state and its segment writer (guidance/connector.hpp): the limits,
//! the inverse rotational dynamics, and every way a segment is emitted (flown through the
//! model with the rate brought to its reference, or, for a held attitude under a rotating frame
//! with a closed-form translation, in closed form). The base of the connector's layers:
//! segment_writer -> rotation_phases -> translation_nominals -> translation_search ->
//! RendezvousConnector.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/detail/zoh_transfer.hpp"
#include "sbmpo/spacecraft/guidance/connector_types.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft::detail {

template <class Dynamics>
class ConnectorCore {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using Model = SpacecraftModel<NoObstacles, Dynamics>;

  ConnectorCore(const SpacecraftParams& params, const GoalRegion& goal, const ConnectorOptions& options,
                const ModelOptions& model_options, const Dynamics& dynamics)
      : model_(params, NoObstacles{}, model_options, dynamics), goal_(goal), opt_(options) {
    mass_kg_ = params.mass_kg;
    J_ = params.inertia_kgm2;
  }

 protected:
  using Vec3 = Eigen::Vector3d;

  // ---- limits and small helpers --------------------------------------------------------------
  const SpacecraftParams& params() const noexcept { return model_.params(); }
  Vec3 thrust_box_N() const noexcept { return params().max_thrust_N * authority(); }
  Vec3 torque_box_Nm() const noexcept { return params().max_torque_Nm * authority(); }
  Vec3 rotation_box_Nm() const noexcept {
    const double k = opt_.rotation_authority;
    return params().max_torque_Nm * std::fmin(k > 0.0 && k <= 1.0 ? k : 0.9, authority());
  }
  //! The authority option in (0, 1]: above 1 it is 1, unusable (<= 0, NaN) it is the default.
  double authority() const noexcept {
    const double k = opt_.authority;
    return k > 0.0 && k <= 1.0 ? k : (k > 1.0 ? 1.0 : 0.999);
  }
  double seg_s() const noexcept { return opt_.segment_s > 0.0 && std::isfinite(opt_.segment_s) ? opt_.segment_s : 2.0; }
  double rot_seg_s() const noexcept {
    const double r = opt_.rotation_segment_s > 0.0 && std::isfinite(opt_.rotation_segment_s) ? opt_.rotation_segment_s : 2.0;
    return std::fmin(r, seg_s());
  }
  //! M v and Mᵀ v for 3x3 M, summed in a fixed order: Eigen's Matrix3d * Vector3d product does
  //! not give the same bits with SSE2 and with AVX-512 (sbmpo/config.hpp: a plan must not
  //! change with -march=native), so every 3x3 product here goes through these.
  static Vec3 mul(const Eigen::Matrix3d& M, const Vec3& v) noexcept { return detail::mat3_vec(M, v); }
  static Vec3 mul_t(const Eigen::Matrix3d& M, const Vec3& v) noexcept { return detail::mat3t_vec(M, v); }
  //! Largest s >= 0 with |s b_i| <= lim_i for all i (inf for b = 0).
  static double box_scale(const Vec3& b, const Vec3& lim) noexcept {
    double s = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (b[i] != 0.0) s = std::fmin(s, lim[i] / std::fabs(b[i]));
    return s;
  }
  //! v scaled down uniformly into the box lim (direction kept); zero if not finite.
  static Vec3 into_box(const Vec3& v, const Vec3& lim) noexcept {
    if (!v.allFinite()) return Vec3::Zero();
    const double s = box_scale(v, lim);
    return s < 1.0 ? Vec3(v * s) : v;
  }
  //! Pieces of at most seg for a phase of T seconds, or -1 when T is not finite or needs more
  //! than `room` pieces (the float-to-int conversion is checked before it is made).
  static int pieces_for(double T, double seg, int room) noexcept {
    if (!(T >= 0.0) || !std::isfinite(T)) return -1;
    const double n = std::fmax(1.0, std::ceil(T / seg - 1e-9));
    if (!(n <= static_cast<double>(room))) return -1;
    return static_cast<int>(n);
  }
  int room() const noexcept { return cap_ - n_; }

  Vec3 pos() const noexcept { return x_.segment<3>(kPos); }
  Vec3 vel() const noexcept { return x_.segment<3>(kVel); }
  Quat quat() const noexcept { return x_.segment<4>(kQuat); }
  Vec3 omega() const noexcept { return x_.segment<3>(kOmega); }
  const Dynamics& dyn() const noexcept { return model_.dynamics(); }
  //! The natural acceleration the model adds (model.hpp: only under a rotating frame).
  Vec3 natural_accel(const Vec3& r, const Vec3& v) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)r;
      (void)v;
      return Vec3::Zero();
    } else {
      return dyn().natural_acceleration_mps2(r, v);
    }
  }

  //! The model's rotational equation solved for the torque (file comment, "Rotations").
  Vec3 inverse_dynamics(const Vec3& w, const Quat& q, const Vec3& wdot, const Vec3& r) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)q;
      (void)r;
      return mul(J_, wdot) + w.cross(mul(J_, w));
    } else {
      const Vec3 cB = mul_t(rotation_matrix(q), dyn().frame_rate_T_radps());
      const Vec3 wI = w + cB;
      return mul(J_, wdot - w.cross(cB)) + wI.cross(mul(J_, wI)) - dyn().natural_torque_Nm(r, q, J_);
    }
  }

  // ---- emission ------------------------------------------------------------------------------
  //! Fly (u, h) through the model from x_ and append it; false (status set) when the model
  //! rejects the edge or the buffer is full.
  bool append(const Control& c, double h, const State& next) noexcept {
    if (n_ >= cap_) return fail(ConnectStatus::ExceedsCapacity);
    out_u_[n_] = c;
    out_dt_[n_] = h;
    ++n_;
    x_ = next;
    report_.duration_s += h;
    report_.delta_v_mps += c.segment<3>(kThrust).norm() * h / mass_kg_;
    return true;
  }
  bool fail(ConnectStatus s) noexcept {
    status_ = s;
    return false;
  }

  //! One segment of h seconds with body thrust `thrust_B` and the torque that brings the body
  //! rate to `w_target` at the segment's end while following the reference (mid-point rate
  //! and attitude `q_mid`): inverse-dynamics feed-forward, then Newton steps on the end rate.
  bool emit_tracked(const Vec3& thrust_B, const Vec3& w_target, const Quat& q_mid, double h) noexcept {
    if (!(h > 0.0) || !std::isfinite(h)) return fail(ConnectStatus::ExceedsCapacity);
    if (n_ >= cap_) return fail(ConnectStatus::ExceedsCapacity);
    const Vec3 w0 = omega();
    const Vec3 w_mid = 0.5 * (w0 + w_target);
    Vec3 tau = inverse_dynamics(w_mid, q_mid, (w_target - w0) / h, pos());
    if constexpr (Dynamics::kRotatingFrame) tau += tau_carry_;
    Control c = Control::Zero();
    c.segment<3>(kThrust) = clamp_box(thrust_B, thrust_box_N());
    State next;
    // Rate tolerance at the segment's end. Under a rotating frame the mid-point feed-forward
    // misses by ~1e-8 relative (the frame-rate terms turn with the body within the segment) and
    // each Newton step gains only ~1/(n h): 1e-8 relative there (a rate error below 1e-9 rad/s
    // per segment, which the next segment removes), 1e-13 otherwise.
    const double tol = 1e-15 + (Dynamics::kRotatingFrame ? 1e-8 : 1e-13) * w_target.norm();
    const Vec3 tau_first = tau;
    for (int it = 0; it < 4; ++it) {
      c.segment<3>(kTorque) = clamp_box(tau, torque_box_Nm());
      if (!model_.propagate(x_, c, h, next)) return fail(ConnectStatus::ModelRejected);
      const Vec3 err = w_target - next.segment<3>(kOmega);
      if (!(err.norm() > tol)) break;
      tau += mul(J_, err) / h;
    }
    // What the Newton steps added changes little from one segment of a rotation to the next
    // (the frame-rate coupling turns slowly): the next segment starts from it.
    if constexpr (Dynamics::kRotatingFrame) tau_carry_ += tau - tau_first;
    return append(c, h, next);
  }
  //! A segment at the held attitude q (rate brought to, and kept at, zero). Under a rotating
  //! frame whose translation has a closed form (dynamics/traits.hpp) it is flown in closed form
  //! (emit_held_closed_form); otherwise through the model.
  bool emit_held(const Vec3& thrust_B, const Quat& q, double h) noexcept {
    if constexpr (Dynamics::kRotatingFrame && kClosedFormTranslation<Dynamics>) {
      const int r = emit_held_closed_form(thrust_B, q, h);
      if (r >= 0) return r == 1;
    }
    return emit_tracked(thrust_B, Vec3::Zero(), q, h);
  }
  //! The held segment in closed form: the torque is the inverse dynamics that keeps the body at
  //! rest in T (and removes the start's residual rate, ~1e-12 rad/s after a tracked rotation);
  //! the attitude stays, the rate ends at zero, and [r; v] goes through Φ(h), Γ(h) with the
  //! constant a = R(q) u / m, exactly what the model's equations give for a body at rest
  //! (the planner's RK4 replay agrees to its truncation, ~1e-11 relative). 1: emitted; 0:
  //! failed (status set); -1: not applicable (the torque does not fit the box: fly it).
  int emit_held_closed_form(const Vec3& thrust_B, const Quat& q, double h) noexcept {
    if (!(h > 0.0) || !std::isfinite(h) || n_ >= cap_) {
      fail(ConnectStatus::ExceedsCapacity);
      return 0;
    }
    const Vec3 w0 = omega();
    const Vec3 tau = inverse_dynamics(0.5 * w0, q, -w0 / h, pos());
    const Vec3 lim = torque_box_Nm();
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(tau[i]) <= lim[i])) return -1;
    Control c = Control::Zero();
    c.segment<3>(kThrust) = clamp_box(thrust_B, thrust_box_N());
    c.segment<3>(kTorque) = tau;
    if (!(h == held_zoh_.step_s)) held_zoh_ = cw::zoh(dyn(), h);
    const Vec3 a = mul(rotation_matrix(q), c.segment<3>(kThrust)) / mass_kg_;
    State next = x_;
    for (int i = 0; i < 6; ++i) {
      double v = 0.0;
      for (int j = 0; j < 6; ++j) v += held_zoh_.ad(i, j) * x_[j];
      next[i] = v + (held_zoh_.bd(i, 0) * a[0] + held_zoh_.bd(i, 1) * a[1] + held_zoh_.bd(i, 2) * a[2]);
    }
    next.segment<3>(kOmega).setZero();
    if (!next.allFinite()) {
      fail(ConnectStatus::ModelRejected);
      return 0;
    }
    return append(c, h, next) ? 1 : 0;
  }
  static Vec3 clamp_box(const Vec3& v, const Vec3& lim) noexcept {
    Vec3 o;
    for (int i = 0; i < 3; ++i) {
      const double x = std::isfinite(v[i]) ? v[i] : 0.0;
      o[i] = x > lim[i] ? lim[i] : (x < -lim[i] ? -lim[i] : x);
    }
    return o;
  }

  //! Body thrust (N) for the target-frame acceleration a_T at attitude q, scaled into the box.
  Vec3 thrust_for(const Vec3& a_T, const Quat& q) const noexcept {
    return into_box(mul_t(rotation_matrix(q), a_T * mass_kg_), thrust_box_N());
  }

  //! Min-time head start during rotations: the per-axis bang-bang acceleration toward x_pre
  //! averaged over the next h seconds, with the bound every attitude allows (min_i b_i), minus
  //! the natural acceleration (target frame, m/s²).
  Vec3 head_start_accel(double h) const noexcept {
    const Vec3 box = thrust_box_N();
    const double b = box.minCoeff() / mass_kg_;
    Vec3 a = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const BangBangProfile p =
          bang_bang_profile(x_[kPos + i], x_[kVel + i], xpre_[i], xpre_[3 + i], b, b);
      if (!p.feasible) continue;
      const double h1 = std::fmin(p.t1, h);
      const double h2 = std::fmin(p.t2, std::fmax(0.0, h - h1));
      a[i] = (p.a1 * h1 + p.a2 * h2) / h;
    }
    return a - natural_accel(pos(), vel());
  }

  Model model_;
  GoalRegion goal_;
  ConnectorOptions opt_;
  double mass_kg_ = 100.0;
  Eigen::Matrix3d J_ = Eigen::Matrix3d::Identity();
  ConnectReport report_{};
  // Per-call scratch (one planner, one call at a time).
  Control* out_u_ = nullptr;
  double* out_dt_ = nullptr;
  int cap_ = 0, n_ = 0, reserve_ = 0;
  ConnectStatus status_ = ConnectStatus::Connected;
  std::uint32_t attempt_ = 0, attempt_now_ = 0;
  State x_ = State::Zero();
  double xpre_[6] = {};
  //! Rotating frames: the Newton correction of the last tracked segment, carried to the next
  //! (reset at the start of every rotation and of every held phase).
  Vec3 tau_carry_ = Vec3::Zero();
  //! Φ(h), Γ(h) of the last closed-form held segment (consecutive segments share h).
  cw::Zoh held_zoh_{};
};

}  // namespace sbmpo::spacecraft::detail
