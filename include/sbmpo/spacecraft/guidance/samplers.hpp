#pragma once
//! @file samplers.hpp
//! The rendezvous planner's control sampler (step 2 of SBMPO, "sample input space"), and the
//! step schedule: which controls each expansion tries and how long each edge holds them.
//!
//! The n samples of one expansion are, in order:
//!   1. `guided` goal-directed controls (none in the paper; 0 turns them off): the control of the
//!      heuristic's own optimal manoeuvre from this vertex, averaged over the edge:
//!        - translation: the per-axis time-optimal bang-bang of eq. (6) toward the goal state
//!          (minimum time), or, for the path-length and fuel objectives, the straight line to
//!          the goal (accelerate toward it, brake on the stopping curve v = sqrt(2 a d), cancel
//!          the velocity across the line); the target-frame acceleration is rotated into the
//!          body frame and scaled into the thrust box, so it is feasible at any attitude;
//!        - attitude: a per-body-axis bang-bang on the rotation vector to the goal attitude and
//!          the rate to the goal rate, with the gyroscopic torque ω × Jω fed forward, scaled
//!          into the torque box.
//!      The second guided sample uses the other translation law. The third and later ones are
//!      detours, at angles spread around the line to the goal:
//!        - when an obstacle (its bounding sphere, inflated by the chaser's half diagonal and the
//!          clearance; set_obstacle_hints()) blocks the line to the goal, the chaser flies
//!          toward aim points on a ring around the first such obstacle, with the speed that
//!          still stops within the path through the aim point to the goal;
//!        - otherwise toward aim points beside the goal, offset across the line by `aim_offset`
//!          × the distance (the offset shrinks with the distance, so a chain that keeps choosing
//!          one curves around what the hints do not show, and still ends at the goal);
//!   2. `corners` bang-bang corners of the thrust box (zero torque), and single-axis torques,
//!      walked from a per-vertex offset so every corner is used;
//!   3. the rest uniform in the thrust and torque boxes (seeded; or Halton).
//!
//! Step schedule (all samples of one expansion share it; a function of the vertex's state, so
//! plans stay deterministic): dt = clamp(step_fraction × T, min_step_s, max_step_s), where T is
//! the per-axis bang-bang time to go of the translation and the attitude. Far from the goal the
//! search takes long steps (few vertices per metre); near it, short ones, fine enough to meet
//! the goal tolerances. step_fraction = 0 gives fixed steps of max_step_s (the paper's).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_bound.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Translation law of a goal-directed sample.
enum class GuidanceLaw {
  PerAxisBangBang,  //!< eq. (6) per target axis: the minimum-time law
  StraightLine,     //!< along the line to the goal, braking on the stopping curve
};

//! The control of the goal-directed laws (file comment) at state x for an edge of dt seconds.
//! `torque_scale` in [0, 1] scales the attitude command. Allocation-free; the result lies in
//! the thrust and torque boxes of `p`. Under a dynamics policy with natural accelerations
//! (HCW), the laws plan the relative motion as if free and the thrust cancels the natural
//! acceleration at the edge's start (feedback linearisation); the search corrects the rest.
template <class Dynamics = FreeSpace>
class BasicGuidanceLaws {
 public:
  BasicGuidanceLaws() : BasicGuidanceLaws(SpacecraftParams{}) {}
  explicit BasicGuidanceLaws(const SpacecraftParams& p, const Dynamics& dynamics = Dynamics{}) noexcept
      : umax_(p.max_thrust_N), taumax_(p.max_torque_Nm), J_(p.inertia_kgm2), mass_(p.mass_kg),
        dynamics_(dynamics) {
    Jinv_ = J_.inverse();
    // Per-axis angular acceleration a body axis can always have: tau_i / J_ii (diagonal part).
    for (int i = 0; i < 3; ++i) alpha_[i] = taumax_[i] / J_(i, i);
    accel_ = umax_.minCoeff() / mass_;  // per target axis, m/s^2 (feasible when aligned)
  }

  void set_goal(const GoalRegion& g) noexcept { goal_ = g; }
  const GoalRegion& goal() const noexcept { return goal_; }

  //! Bounding sphere of an obstacle, already inflated for the chaser (target frame, m).
  struct Hint {
    Eigen::Vector3d center_m;
    double radius_m;
  };
  //! The obstacles the detour aims go around (copied; allocates). At most kMaxHints are kept:
  //! beyond that the detours ignore obstacles (the search still checks every one).
  static constexpr std::size_t kMaxHints = 256;
  void set_obstacle_hints(const std::vector<Hint>& hints) {
    hints_.assign(hints.begin(), hints.begin() + static_cast<std::ptrdiff_t>(std::min(hints.size(), kMaxHints)));
  }

  //! The first hint the segment from x to the goal passes through (nearest along the segment),
  //! or -1.
  int blocking_hint(const State& x) const noexcept {
    const Eigen::Vector3d a = x.segment<3>(kPos);
    const Eigen::Vector3d ab = goal_.position_m - a;
    const double ab2 = ab.squaredNorm();
    if (!(ab2 > 0.0)) return -1;
    int best = -1;
    double best_t = 2.0;
    for (std::size_t i = 0; i < hints_.size(); ++i) {
      const Hint& h = hints_[i];
      const Eigen::Vector3d ac = h.center_m - a;
      const double t = std::clamp(ac.dot(ab) / ab2, 0.0, 1.0);
      if ((ac - t * ab).squaredNorm() >= h.radius_m * h.radius_m) continue;
      if ((ac).squaredNorm() < h.radius_m * h.radius_m) continue;  // already beside it: let it be
      if (t < best_t) {
        best_t = t;
        best = static_cast<int>(i);
      }
    }
    return best;
  }

  //! The detour of angle `angle_rad` (file comment), as a control.
  Control detour(const State& x, double dt, double aim_offset, double angle_rad) const noexcept {
    const int b = blocking_hint(x);
    if (b < 0) return control(x, dt, GuidanceLaw::StraightLine, 1.0, aim_offset, angle_rad);
    const Hint& h = hints_[static_cast<std::size_t>(b)];
    const Eigen::Vector3d r = x.segment<3>(kPos);
    const Eigen::Vector3d e = (goal_.position_m - r).normalized();
    const Eigen::Vector3d ref =
        std::fabs(e.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d a = e.cross(ref).normalized(), c = e.cross(a);
    return steer_via(x, dt, h.center_m + (1.25 * h.radius_m + 1.0) * (std::cos(angle_rad) * a + std::sin(angle_rad) * c));
  }

  //! The geometric path the detours follow (obstacle_bound.hpp; shared, read-only here), or
  //! nullptr. No allocation.
  void set_path_field(std::shared_ptr<const ObstacleBound> field) noexcept { field_ = std::move(field); }
  //! The next waypoint of that path from x (ObstacleBound::waypoint, within `lookahead_m`);
  //! false when there is no path field, or x is outside it.
  bool path_waypoint(const State& x, double lookahead_m, Eigen::Vector3d& aim_m) const noexcept {
    return field_ && field_->ready() && field_->waypoint(x.segment<3>(kPos), lookahead_m, aim_m);
  }
  //! A detour along the geometric path: toward `waypoint_m`, offset across the line to it by
  //! `ring_m` at angle `angle_rad` (0: the waypoint itself).
  Control along_path(const State& x, double dt, const Eigen::Vector3d& waypoint_m, double ring_m,
                     double angle_rad) const noexcept {
    if (!(ring_m > 0.0)) return steer_via(x, dt, waypoint_m);
    const Eigen::Vector3d d = waypoint_m - x.segment<3>(kPos);
    const double dn = d.norm();
    if (!(dn > 1e-6)) return steer_via(x, dt, waypoint_m);
    const Eigen::Vector3d e = d / dn;
    const Eigen::Vector3d ref = std::fabs(e.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d a = e.cross(ref).normalized(), c = e.cross(a);
    return steer_via(x, dt, waypoint_m + ring_m * (std::cos(angle_rad) * a + std::sin(angle_rad) * c));
  }

  //! Fly toward `aim` with the speed that still stops (or reaches the goal speed) over the path
  //! through the aim to the goal; the attitude law of the straight-line sample.
  Control steer_via(const State& x, double dt, const Eigen::Vector3d& aim) const noexcept {
    const Eigen::Vector3d r = x.segment<3>(kPos);
    Control u = control(x, dt, GuidanceLaw::StraightLine, 1.0);  // the attitude law, and a default
    const Eigen::Vector3d to_aim = aim - r;
    const double la = to_aim.norm();
    if (!(la > 1e-6)) return u;
    const double total = la + (goal_.position_m - aim).norm();
    const double vg = goal_.velocity_mps.norm();
    const double speed = std::sqrt(vg * vg + 2.0 * 0.9 * accel_ * total);
    Eigen::Vector3d acc = (to_aim * (speed / la) - x.segment<3>(kVel)) / std::fmax(dt, 1e-9);
    const double n = acc.norm();
    if (n > accel_) acc *= accel_ / n;
    if constexpr (Dynamics::kRotatingFrame)
      acc -= dynamics_.natural_acceleration_mps2(r, x.segment<3>(kVel));
    Eigen::Vector3d f_B = rotation_matrix(x.segment<4>(kQuat)).transpose() * (mass_ * acc);
    u.segment<3>(kThrust) = f_B * box_scale(f_B, umax_);
    return u;
  }

  //! Time-to-go estimate used by the step schedule, s: the larger of the per-axis translation
  //! bang-bang time and the per-axis attitude bang-bang time.
  double time_to_go_s(const State& x) const noexcept {
    double t = 0.0;
    for (int i = 0; i < 3; ++i)
      t = std::fmax(t, bang_bang_min_time(x[kPos + i], x[kVel + i], goal_.position_m[i],
                                          goal_.velocity_mps[i], accel_, accel_));
    const Eigen::Vector3d phi = attitude_error_body(x);
    for (int i = 0; i < 3; ++i)
      t = std::fmax(t, bang_bang_min_time(0.0, x[kOmega + i], phi[i],
                                          goal_.angular_velocity_radps[i], alpha_[i], alpha_[i]));
    return t;
  }

  //! `aim_angle_rad` and `aim_offset` (fraction of the distance): the straight-line law toward
  //! an aim point beside the goal (file comment); offset 0 aims at the goal.
  Control control(const State& x, double dt, GuidanceLaw law, double torque_scale,
                  double aim_offset = 0.0, double aim_angle_rad = 0.0) const noexcept {
    Control u = Control::Zero();
    Eigen::Vector3d a_T =
        law == GuidanceLaw::PerAxisBangBang ? bang_bang_accel(x, dt)
                                            : line_accel(x, dt, aim_offset, aim_angle_rad);
    if constexpr (Dynamics::kRotatingFrame)
      a_T -= dynamics_.natural_acceleration_mps2(x.segment<3>(kPos), x.segment<3>(kVel));
    const Quat q = x.segment<4>(kQuat);
    Eigen::Vector3d f_B = rotation_matrix(q).transpose() * (mass_ * a_T);
    u.segment<3>(kThrust) = f_B * box_scale(f_B, umax_);
    if (torque_scale > 0.0) {
      const Eigen::Vector3d alpha = attitude_accel(x, dt);
      const Eigen::Vector3d w = x.segment<3>(kOmega);
      Eigen::Vector3d tau = J_ * alpha + w.cross(J_ * w);
      tau *= torque_scale * box_scale(tau, taumax_);
      u.segment<3>(kTorque) = tau;
    }
    return u;
  }

 private:
  //! Largest s in [0, 1] with |s b_i| <= lim_i.
  static double box_scale(const Eigen::Vector3d& b, const Eigen::Vector3d& lim) noexcept {
    double s = 1.0;
    for (int i = 0; i < 3; ++i)
      if (std::fabs(b[i]) * s > lim[i]) s = lim[i] / std::fabs(b[i]);
    return s;
  }

  //! Mean acceleration of a bang-bang profile over the next h seconds (zero after its end).
  static double mean_accel(const BangBangProfile& p, double h) noexcept {
    if (!p.feasible || !(h > 0.0)) return 0.0;
    const double h1 = std::fmin(p.t1, h);
    const double h2 = std::fmin(p.t2, std::fmax(0.0, h - h1));
    return (p.a1 * h1 + p.a2 * h2) / h;
  }

  Eigen::Vector3d bang_bang_accel(const State& x, double h) const noexcept {
    Eigen::Vector3d a;
    for (int i = 0; i < 3; ++i)
      a[i] = mean_accel(bang_bang_profile(x[kPos + i], x[kVel + i], goal_.position_m[i],
                                          goal_.velocity_mps[i], accel_, accel_),
                        h);
    return a;
  }

  //! Straight-line law: the velocity wanted is along the line to the goal with the speed that
  //! still stops (or reaches the goal velocity) within the remaining distance; the command is
  //! the acceleration that reaches it within the edge, capped at the thrust acceleration.
  Eigen::Vector3d line_accel(const State& x, double h, double offset, double angle) const noexcept {
    Eigen::Vector3d d = goal_.position_m - x.segment<3>(kPos);
    if (offset > 0.0) {
      const double dn = d.norm();
      if (dn > 1e-6) {
        // A basis across the line, a smooth function of the line's direction.
        const Eigen::Vector3d e = d / dn;
        const Eigen::Vector3d ref =
            std::fabs(e.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
        const Eigen::Vector3d a = e.cross(ref).normalized(), b = e.cross(a);
        d += offset * dn * (std::cos(angle) * a + std::sin(angle) * b);
      }
    }
    const double L = d.norm();
    const Eigen::Vector3d v = x.segment<3>(kVel);
    Eigen::Vector3d v_want = goal_.velocity_mps;
    if (L > 1e-9) {
      const double vg = goal_.velocity_mps.norm();
      // Speed from which braking at 0.9 a over L ends at the goal speed (the margin absorbs the
      // thrust the attitude cannot point along the line).
      const double s = std::sqrt(vg * vg + 2.0 * 0.9 * accel_ * L);
      v_want = d * (s / L);
    }
    Eigen::Vector3d a = (v_want - v) / std::fmax(h, 1e-9);
    const double n = a.norm();
    if (n > accel_) a *= accel_ / n;
    return a;
  }

  Eigen::Vector3d attitude_error_body(const State& x) const noexcept {
    // Rotation from the current attitude to the goal, in the body frame: q ⊗ exp(phi) = q_goal.
    return rotation_vector_rad(quat_multiply(quat_conjugate(x.segment<4>(kQuat)), goal_.attitude));
  }

  Eigen::Vector3d attitude_accel(const State& x, double h) const noexcept {
    const Eigen::Vector3d phi = attitude_error_body(x);
    Eigen::Vector3d a;
    for (int i = 0; i < 3; ++i)
      a[i] = mean_accel(bang_bang_profile(0.0, x[kOmega + i], phi[i],
                                          goal_.angular_velocity_radps[i], alpha_[i], alpha_[i]),
                        h);
    return a;
  }

  Eigen::Vector3d umax_, taumax_;
  Eigen::Matrix3d J_, Jinv_;
  Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();
  double mass_ = 100.0;
  double accel_ = 0.01;
  Dynamics dynamics_{};
  GoalRegion goal_{};
  std::vector<Hint> hints_;
  std::shared_ptr<const ObstacleBound> field_;
};

using GuidanceLaws = BasicGuidanceLaws<FreeSpace>;
//! The obstacle hint type (independent of the dynamics).
using GuidanceHint = BasicGuidanceLaws<FreeSpace>::Hint;

//! Settings of RendezvousSampler (the `planner:` keys of the same names).
struct SamplerOptions {
  SamplerKind kind = SamplerKind::CornersUniform;
  int corners = 8;             //!< bang-bang corners per expansion (CornersUniform)
  int guided = 0;              //!< goal-directed samples per expansion (0: the paper's sampling)
  double aim_offset = 0.3;     //!< detour aims: offset across the line, fraction of the distance
  GuidanceLaw law = GuidanceLaw::PerAxisBangBang;  //!< the objective's own translation law
  double max_step_s = 5.0;     //!< longest edge, s
  double min_step_s = 5.0;     //!< shortest edge, s
  double step_fraction = 0.0;  //!< dt = clamp(step_fraction × time to go, min, max); 0: max_step_s
  //! With a path field (set_path_field: the obstacle bound's lattice path), this many of the
  //! detours aim along the path: at its next waypoint seen from the vertex (at most
  //! path_lookahead_m along it), then on a ring around it of path_ring_fraction x its distance.
  int path_samples = 4;
  double path_lookahead_m = 40.0;
  double path_ring_fraction = 0.15;
  //! With a path field, unless the path's waypoint is the goal itself: the first two guided
  //! samples (the objective's own laws toward the goal) aim at the waypoint instead.
  bool follow_path = true;
};

//! The sampler of the rendezvous facade (file comment); meets the Sampler interface of
//! concepts.hpp with chosen durations.
template <class Dynamics = FreeSpace>
class BasicRendezvousSampler {
 public:
  BasicRendezvousSampler() : BasicRendezvousSampler(SpacecraftParams{}, SamplerOptions{}) {}
  BasicRendezvousSampler(const SpacecraftParams& p, const SamplerOptions& o,
                         const Dynamics& dynamics = Dynamics{})
      : opt_(o),
        laws_(p, dynamics),
        uniform_(lower(p), upper(p)),
        halton_(lower(p), upper(p)),
        corners_(make_corners(p)) {}

  void set_goal(const GoalRegion& g) noexcept { laws_.set_goal(g); }
  //! The geometric path the detours follow (BasicGuidanceLaws::set_path_field).
  void set_path_field(std::shared_ptr<const ObstacleBound> field) noexcept { laws_.set_path_field(std::move(field)); }
  void set_obstacle_hints(const std::vector<GuidanceHint>& hints) {
    std::vector<typename BasicGuidanceLaws<Dynamics>::Hint> h;
    h.reserve(hints.size());
    for (const GuidanceHint& g : hints) h.push_back({g.center_m, g.radius_m});
    laws_.set_obstacle_hints(h);
  }
  void reset(std::uint64_t seed) noexcept {
    uniform_.reset(seed);
    halton_.reset(seed);
  }
  const SamplerOptions& options() const noexcept { return opt_; }
  const BasicGuidanceLaws<Dynamics>& laws() const noexcept { return laws_; }

  //! The edge duration from x (file comment).
  double step_s(const State& x) const noexcept {
    if (!(opt_.step_fraction > 0.0)) return opt_.max_step_s;
    const double t = opt_.step_fraction * laws_.time_to_go_s(x);
    return std::fmin(opt_.max_step_s, std::fmax(opt_.min_step_s, t));
  }

  void operator()(const State& x, std::uint32_t node, int k, int n, Control& out,
                  double& dt_s) noexcept {
    if (k == 0 || node != last_node_) {  // one schedule (and one path waypoint) per expansion
      last_node_ = node;
      last_dt_ = step_s(x);
      has_waypoint_ = opt_.guided > 2 && laws_.path_waypoint(x, opt_.path_lookahead_m, waypoint_);
      // The path bends (or goes on) before the goal: the own laws follow it too.
      follow_path_ = has_waypoint_ && opt_.follow_path && (waypoint_ - laws_.goal().position_m).squaredNorm() > 1e-6;
    }
    dt_s = last_dt_;
    if (k < opt_.guided) {
      constexpr double kTwoPi = 6.283185307179586;
      if (k < 2 && follow_path_) {
        out = laws_.along_path(x, dt_s, waypoint_, 0.0, 0.0);
      } else if (k < 2) {
        const GuidanceLaw other = opt_.law == GuidanceLaw::PerAxisBangBang
                                      ? GuidanceLaw::StraightLine
                                      : GuidanceLaw::PerAxisBangBang;
        out = laws_.control(x, dt_s, k == 1 ? other : opt_.law, 1.0);
      } else if (has_waypoint_ && k < 2 + path_samples()) {
        // Along the geometric path: its waypoint, then a ring around it.
        const int j = k - 2, m = path_samples() - 1;
        const double ring = j == 0 ? 0.0 : opt_.path_ring_fraction * (waypoint_ - x.segment<3>(kPos)).norm();
        out = laws_.along_path(x, dt_s, waypoint_, ring, m > 0 ? kTwoPi * (j - 1) / m : 0.0);
      } else {
        const int first = has_waypoint_ ? 2 + path_samples() : 2;
        const int m = opt_.guided - first;
        const double angle = kTwoPi * static_cast<double>(k - first) / static_cast<double>(m);
        out = laws_.detour(x, dt_s, opt_.aim_offset, angle);
      }
      return;
    }
    k -= opt_.guided;
    n -= opt_.guided;
    switch (opt_.kind) {
      case SamplerKind::Uniform: uniform_(x, node, k, n, out); return;
      case SamplerKind::Halton: halton_(x, node, k, n, out); return;
      case SamplerKind::CornersUniform:
        if (k < opt_.corners && !corners_.empty()) {
          // walk the corner set from a per-vertex offset so every corner gets used
          const std::size_t i =
              (static_cast<std::size_t>(node) * 7u + static_cast<std::size_t>(k)) % corners_.size();
          out = corners_[i];
        } else {
          uniform_(x, node, k, n, out);
        }
        return;
    }
  }

 private:
  static Control lower(const SpacecraftParams& p) {
    Control c;
    c << -p.max_thrust_N, -p.max_torque_Nm;
    return c;
  }
  static Control upper(const SpacecraftParams& p) {
    Control c;
    c << p.max_thrust_N, p.max_torque_Nm;
    return c;
  }
  //! Thrust corners (8) with zero torque, the 6 single-axis torques, and zero.
  static std::vector<Control> make_corners(const SpacecraftParams& p) {
    std::vector<Control> out;
    const Eigen::Vector3d u = p.max_thrust_N, t = p.max_torque_Nm;
    for (int m = 0; m < 8; ++m) {
      Control c = Control::Zero();
      for (int i = 0; i < 3; ++i) c[kThrust + i] = ((m >> i) & 1) ? u[i] : -u[i];
      out.push_back(c);
    }
    for (int i = 0; i < 3; ++i)
      for (double s : {1.0, -1.0}) {
        Control c = Control::Zero();
        c[kTorque + i] = s * t[i];
        out.push_back(c);
      }
    out.push_back(Control::Zero());
    return out;
  }

  //! How many detour samples follow the path field when it has a waypoint.
  int path_samples() const noexcept { return std::min(opt_.path_samples, opt_.guided - 2); }

  SamplerOptions opt_;
  BasicGuidanceLaws<Dynamics> laws_;
  UniformBoxSampler<Control> uniform_;
  HaltonSampler<Control> halton_;
  std::vector<Control> corners_;
  std::uint32_t last_node_ = 0xFFFFFFFFu;
  double last_dt_ = 0.0;
  bool has_waypoint_ = false, follow_path_ = false;
  Eigen::Vector3d waypoint_ = Eigen::Vector3d::Zero();
};

using RendezvousSampler = BasicRendezvousSampler<FreeSpace>;

}  // namespace sbmpo::spacecraft
