#pragma once
//! @file connector.hpp
//! Analytic expansion for the rendezvous planner (the Connector interface of concepts.hpp): from
//! a selected vertex, an open-loop manoeuvre that ends at the goal at rest and aligned. This is
//! the "analytic expansion" of Hybrid A* / kinodynamic A*, a documented lever beyond the paper:
//! the planner integrates the proposal through the real model with its obstacle checks, and
//! keeps it only if every edge is valid and the end state is inside the goal tolerances.
//!
//! The manoeuvre is built in phases, each computed from the state the previous phase really
//! reaches (the connector integrates its own proposal with the same RK4 model):
//!   0. de-spin: torque against the body rate until it is zero;
//!   1. (min-distance and min-fuel) brake: thrust against the velocity, attitude held, until
//!      at rest, so the rest of the path is a straight line;
//!   2. slew: rest-to-rest eigen-axis rotation to the goal attitude (bang-bang on the angle);
//!   3. translate, with the attitude held:
//!      - min-time: the per-axis time-optimal bang-bang of eq. (6) (any goal velocity);
//!      - min-distance / min-fuel: a straight line to the goal, accelerate / (coast) / brake.
//! In min-time mode the thrust is not idle during phases 0 and 2: every segment applies the
//! current command of the per-axis bang-bang, rotated into the body frame at the segment's
//! mid-attitude and scaled into the thrust box.
//!
//! Exactness: for an isotropic inertia (the paper's cube) phases 0 and 2 are exact rotations
//! about a fixed axis; with a fixed attitude the translation under constant thrust is a
//! polynomial that RK4 integrates exactly. For an anisotropic inertia the gyroscopic torque is
//! fed forward per segment, which is approximate; the goal check then decides.
//!
//! Rotating segments are at most `segment_s` long; translation segments are split to at most
//! `segment_s` too so that obstacle checks along each edge keep their chord assumption.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

struct ConnectorOptions {
  Objective objective = Objective::MinTime;
  double segment_s = 2.0;  //!< longest segment of the proposal, s
  //! Decline (return 0) from vertices farther than this from the goal, m. Infinite: always try.
  double max_distance_m = std::numeric_limits<double>::infinity();
  //! Min-fuel and min-distance: cap on the cruise speed of the straight line, m/s (<= 0: none,
  //! i.e. accelerate then brake). A cap trades time for delta-v.
  double cruise_speed_mps = 0.0;
  //! Fraction of the thrust and torque boxes the proposal may use (< 1 leaves room for the
  //! small attitude errors of the rotation phases, so the body-frame command stays in the box).
  double authority = 0.999;
  //! Min-time: give the axes that are not the bottleneck a gentler bang-bang that ends at the
  //! same time as the slowest axis (same duration, straighter and shorter path; a rest-to-rest
  //! manoeuvre becomes a straight line).
  bool synchronize_axes = true;
  //! With synchronize_axes: alternate the straight (synchronised) and the per-axis (curved)
  //! profile from one attempt to the next, so a straight line blocked by an obstacle does not
  //! rule out the curved arc around it.
  bool alternate_profiles = true;
};

class RendezvousConnector {
 public:
  RendezvousConnector() : RendezvousConnector(SpacecraftParams{}, GoalRegion{}) {}
  //! `model_options` must be those of the planner's model, so that the connector's own
  //! integration of its proposal matches the planner's exactly.
  RendezvousConnector(const SpacecraftParams& params, const GoalRegion& goal,
                      const ConnectorOptions& options = ConnectorOptions{},
                      const ModelOptions& model_options = ModelOptions{})
      : model_(params, NoObstacles{}, model_options), goal_(goal), opt_(options) {
    const double k = opt_.authority;
    umax_ = params.max_thrust_N * k;
    taumax_ = params.max_torque_Nm * k;
    inv_m_ = 1.0 / params.mass_kg;
    J_ = params.inertia_kgm2;
  }

  const ConnectorOptions& options() const noexcept { return opt_; }
  ConnectorOptions& options() noexcept { return opt_; }

  //! Called by the planner at the start of every plan: the profile alternation restarts, so a
  //! plan depends only on its inputs and seed, not on the plans before it.
  void reset(std::uint64_t /*seed*/) noexcept { attempt_ = 0; }
  //! Called by the planner's set_goal(): the goal every proposal must end in.
  void set_goal(const GoalRegion& goal) noexcept { goal_ = goal; }

  //! Connector interface. Returns the number of segments written, 0 to decline.
  int operator()(const State& from, Control* u, double* dt, int capacity) noexcept {
    if (!goal_.angular_velocity_radps.isZero(0.0)) return 0;  // only goals with zero body rate
    if ((from.segment<3>(kPos) - goal_.position_m).norm() > opt_.max_distance_m) return 0;
    out_u_ = u;
    out_dt_ = dt;
    cap_ = capacity;
    n_ = 0;
    x_ = from;
    const bool timed = opt_.objective == Objective::MinTime;
    sync_now_ = opt_.synchronize_axes && !(opt_.alternate_profiles && (attempt_++ & 1u));
    if (timed) synchronize();
    if (!despin(timed)) return 0;
    if (!timed && !brake()) return 0;
    if (!slew(timed)) return 0;
    if (!(timed ? translate_min_time() : translate_straight())) return 0;
    return n_;
  }

 private:
  // ---- helpers --------------------------------------------------------------------------------
  //! Pieces of at most segment_s for a phase of T seconds, or -1 when T is not finite or needs
  //! more pieces than the planner accepts (the float-to-int conversion stays in range).
  int pieces_for(double T) const noexcept {
    const double n = std::ceil(T / opt_.segment_s - 1e-9);
    if (!(n <= static_cast<double>(kMaxConnectSegments))) return -1;
    return n < 1.0 ? 1 : static_cast<int>(n);
  }
  //! Append (u, T) split into pieces of at most segment_s, integrating each through the model.
  bool emit(const Control& c, double T) noexcept {
    if (!(T > 0.0)) return true;
    if (!std::isfinite(T)) return false;
    const int pieces = pieces_for(T);
    if (pieces < 0 || n_ + pieces > cap_) return false;
    const double h = T / pieces;
    for (int i = 0; i < pieces; ++i) {
      out_u_[n_] = c;
      out_dt_[n_] = h;
      ++n_;
      x_ = model_.step(x_, c, h);
    }
    return true;
  }
  Eigen::Vector3d pos() const noexcept { return x_.segment<3>(kPos); }
  Eigen::Vector3d vel() const noexcept { return x_.segment<3>(kVel); }
  Quat quat() const noexcept { return x_.segment<4>(kQuat); }
  Eigen::Vector3d omega() const noexcept { return x_.segment<3>(kOmega); }

  //! Largest s >= 0 with |s b_i| <= lim_i for all i (s = inf for b = 0).
  static double box_scale(const Eigen::Vector3d& b, const Eigen::Vector3d& lim) noexcept {
    double s = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (b[i] != 0.0) s = std::min(s, lim[i] / std::fabs(b[i]));
    return s;
  }

  //! Per-target-axis acceleration bounds of the aligned vehicle, m/s^2.
  Eigen::Vector3d aligned_accel() const noexcept { return umax_ * inv_m_; }

  //! Body thrust for the target-frame acceleration a_T at attitude q, scaled into the box.
  Eigen::Vector3d thrust_for(const Eigen::Vector3d& a_T, const Quat& q) const noexcept {
    const Eigen::Vector3d b = rotation_matrix(q).transpose() * (a_T / inv_m_);
    const double s = box_scale(b, umax_);
    return s < 1.0 ? Eigen::Vector3d(b * s) : b;
  }

  //! Per-axis bang-bang profiles from the current state to the goal, with the per-axis
  //! acceleration bounds accel_[i] (set by synchronize()).
  void axis_profiles(BangBangProfile* out) const noexcept {
    for (int i = 0; i < 3; ++i)
      out[i] = bang_bang_profile(x_[kPos + i], x_[kVel + i], goal_.position_m[i],
                                 goal_.velocity_mps[i], accel_[i], accel_[i]);
  }

  //! Set accel_ to the aligned bounds, then (synchronize_axes) lower the bound of each
  //! non-bottleneck axis to the smallest that still arrives with the bottleneck axis, by
  //! bisection (the minimum time falls monotonically as the bound grows).
  void synchronize() noexcept {
    accel_ = aligned_accel();
    if (!sync_now_) return;
    BangBangProfile p[3];
    axis_profiles(p);
    double T = 0.0;
    for (int i = 0; i < 3; ++i)
      if (p[i].feasible) T = std::max(T, p[i].total());
    for (int i = 0; i < 3; ++i) {
      if (!p[i].feasible || p[i].total() >= T * (1.0 - 1e-9)) continue;
      double lo = 0.0, hi = accel_[i];
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        const BangBangProfile q = bang_bang_profile(x_[kPos + i], x_[kVel + i],
                                                    goal_.position_m[i], goal_.velocity_mps[i],
                                                    mid, mid);
        if (q.feasible && q.total() <= T) hi = mid;
        else lo = mid;
      }
      accel_[i] = hi;
    }
  }

  //! Current command of the per-axis time-optimal bang-bang toward the goal (target frame).
  Eigen::Vector3d bang_bang_command(double horizon_s) const noexcept {
    BangBangProfile prof[3];
    axis_profiles(prof);
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const BangBangProfile& p = prof[i];
      if (!p.feasible) continue;
      // average acceleration over the next horizon_s (so a switch inside it is not overshot)
      const double h1 = std::min(p.t1, horizon_s);
      const double h2 = std::min(p.t2, std::max(0.0, horizon_s - h1));
      a[i] = (p.a1 * h1 + p.a2 * h2) / horizon_s;
    }
    return a;
  }

  //! Control with body thrust for a_T (or none) and body torque tau over the next h seconds;
  //! the thrust is rotated at the mid-segment attitude predicted for that torque.
  Control control_for(const Eigen::Vector3d& a_T, bool thrust, const Eigen::Vector3d& tau,
                      double h) const noexcept {
    Control c = Control::Zero();
    c.segment<3>(kTorque) = tau;
    if (thrust) {
      const State mid = model_.step(x_, c, 0.5 * h);
      c.segment<3>(kThrust) = thrust_for(a_T, mid.segment<4>(kQuat));
    }
    return c;
  }

  //! Torque giving angular acceleration alpha_B about the current rate (feeds forward w x Jw).
  Eigen::Vector3d torque_for(const Eigen::Vector3d& alpha_B) const noexcept {
    const Eigen::Vector3d w = omega();
    return J_ * alpha_B + w.cross(J_ * w);
  }

  // ---- phases ---------------------------------------------------------------------------------
  //! Phase 0: bring the body rate to zero along its own direction.
  bool despin(bool thrust) noexcept {
    for (int guard = 0; guard < 4; ++guard) {
      const Eigen::Vector3d w = omega();
      const double wn = w.norm();
      if (wn < 1e-12) return true;
      const Eigen::Vector3d e = w / wn;
      const double alpha = box_scale(J_ * e, taumax_);  // |J e alpha| within the torque box
      if (!(alpha > 0.0) || !std::isfinite(alpha)) return false;
      double T = wn / alpha;
      const int pieces = pieces_for(T);
      if (pieces < 0) return false;
      const double h = T / pieces;
      for (int i = 0; i < pieces; ++i) {
        const Eigen::Vector3d tau = torque_for(-alpha * e);
        if (box_scale(tau, params_torque()) < 1.0) return false;
        const Control c = control_for(bang_bang_command(h), thrust, tau, h);
        if (!emit(c, h)) return false;
      }
    }
    return omega().norm() < 1e-9;
  }

  //! Phase 1: thrust against the velocity, attitude held, until at rest.
  bool brake() noexcept {
    const Eigen::Vector3d v = vel();
    const double vn = v.norm();
    if (vn < 1e-12) return true;
    const Eigen::Vector3d b = rotation_matrix(quat()).transpose() * (-v / vn);  // body direction
    const double umag = box_scale(b, umax_);  // N along b
    const double a = umag * inv_m_;
    Control c = Control::Zero();
    c.segment<3>(kThrust) = b * umag;
    return emit(c, vn / a);
  }

  //! Phase 2: rest-to-rest rotation about the fixed body axis of q^-1 q_goal.
  bool slew(bool thrust) noexcept {
    const Quat dq = quat_multiply(quat_conjugate(quat()), goal_.attitude);
    const Eigen::Vector3d phi = rotation_vector_rad(dq);  // body frame
    const double theta = phi.norm();
    if (theta < 1e-12) return true;
    const Eigen::Vector3d e = phi / theta;
    const double alpha = box_scale(J_ * e, taumax_);
    if (!(alpha > 0.0) || !std::isfinite(alpha)) return false;
    const double half = std::sqrt(theta / alpha);
    const int pieces = pieces_for(half);
    if (pieces < 0) return false;
    const double h = half / pieces;
    for (int sign : {1, -1}) {
      for (int i = 0; i < pieces; ++i) {
        const Eigen::Vector3d tau = torque_for(sign * alpha * e);
        if (box_scale(tau, params_torque()) < 1.0) return false;
        const Control c = control_for(bang_bang_command(h), thrust, tau, h);
        if (!emit(c, h)) return false;
      }
    }
    return true;
  }

  //! Phase 3, min-time: per-axis bang-bang with the attitude held (reached goal attitude).
  bool translate_min_time() noexcept {
    double t1[3], t2[3], a1[3], a2[3];
    double breaks[8];
    int nb = 0;
    synchronize();  // from the state the rotation phases really reached
    BangBangProfile prof[3];
    axis_profiles(prof);
    for (int i = 0; i < 3; ++i) {
      const BangBangProfile& p = prof[i];
      if (!p.feasible) return false;
      a1[i] = p.a1;
      t1[i] = p.t1;
      a2[i] = p.a2;
      t2[i] = p.t2;
      breaks[nb++] = p.t1;
      breaks[nb++] = p.t1 + p.t2;
    }
    std::sort(breaks, breaks + nb);
    const Quat q = quat();
    double t = 0.0;
    for (int k = 0; k < nb; ++k) {
      const double T = breaks[k] - t;
      if (T <= 1e-12) continue;
      const double mid = t + 0.5 * T;
      Eigen::Vector3d a_T;
      for (int i = 0; i < 3; ++i)
        a_T[i] = mid < t1[i] ? a1[i] : (mid < t1[i] + t2[i] ? a2[i] : 0.0);
      Control c = Control::Zero();
      c.segment<3>(kThrust) = thrust_for(a_T, q);
      if (!emit(c, T)) return false;
      t = breaks[k];
    }
    return true;
  }

  //! Phase 3, min-distance / min-fuel: straight line to the goal, from (near) rest.
  bool translate_straight() noexcept {
    if (!goal_.velocity_mps.isZero(0.0)) return translate_min_time();
    const Eigen::Vector3d d = goal_.position_m - pos();
    const double L = d.norm();
    if (L < 1e-12) return true;
    const Eigen::Vector3d dir = d / L;
    const Eigen::Vector3d b = rotation_matrix(quat()).transpose() * dir;
    const double umag = box_scale(b, umax_);
    const double a = umag * inv_m_;
    double t_acc = std::sqrt(L / a), t_coast = 0.0;
    if (opt_.cruise_speed_mps > 0.0 && a * t_acc > opt_.cruise_speed_mps) {
      t_acc = opt_.cruise_speed_mps / a;
      t_coast = (L - a * t_acc * t_acc) / opt_.cruise_speed_mps;
    }
    Control c = Control::Zero();
    c.segment<3>(kThrust) = b * umag;
    if (!emit(c, t_acc)) return false;
    if (!emit(Control::Zero(), t_coast)) return false;
    c.segment<3>(kThrust) = -b * umag;
    return emit(c, t_acc);
  }

  Eigen::Vector3d params_torque() const noexcept { return model_.params().max_torque_Nm; }

  SpacecraftModel<NoObstacles> model_;
  GoalRegion goal_;
  ConnectorOptions opt_;
  Eigen::Vector3d umax_, taumax_;
  Eigen::Vector3d accel_ = Eigen::Vector3d::Zero();  //!< per-axis bounds of the current profile
  Eigen::Matrix3d J_;
  double inv_m_ = 0.01;
  // per-call scratch (the connector is used by one planner, one call at a time)
  Control* out_u_ = nullptr;
  double* out_dt_ = nullptr;
  int cap_ = 0, n_ = 0;
  bool sync_now_ = true;
  std::uint32_t attempt_ = 0;
  State x_ = State::Zero();
};

}  // namespace sbmpo::spacecraft
