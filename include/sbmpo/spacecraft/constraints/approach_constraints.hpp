#pragma once
//! @file approach_constraints.hpp
//! `ApproachConstraints`: the docking-approach rules of approach.hpp (cone, closing speed,
//! keep-out sphere, plume, passive safety) as a Checker of `SpacecraftModel` (model.hpp), to be
//! composed with the obstacle checker: `sbmpo::AllOf<ObstacleField, ApproachConstraints>`. The
//! planner core knows nothing of them. Eigen only; after configure() every query is const,
//! noexcept, allocation-free and bounded in work.
//!
//! ### Definitions (approach.hpp; p the port, a the unit axis, rho = |r - p|, all in T)
//!  - corridor: rho <= cone.range_m and angle(r - p, a) <= cone.half_angle (rho < 1e-9 counts
//!    as inside); no cone block: the corridor is empty;
//!  - cone rule: every position with rho <= cone.range_m lies in the corridor;
//!  - closing speed s = -v·(r - p)/rho <= max(floor_mps, per_m rho) (skipped at rho < 1e-9);
//!  - keep-out: |r - center| >= radius_m outside the corridor;
//!  - plume: within plume.range_m of the port, for every body axis k with |u_k| > 1e-9
//!    max_thrust_k, the exhaust direction -sign(u_k) R(q) e_k makes an angle >= half_angle with
//!    (p - r)/rho;
//!  - passive safety: from every planner state (waypoint) outside the corridor, free drift (no
//!    thrust) for horizon_s stays out of the keep-out sphere: the straight line r + v t in free
//!    space, the closed-form Clohessy-Wiltshire solution under HCW (mean motion n > 0).
//!
//! ### How they are applied
//!  - state_valid(x): cone, closing speed and keep-out at x, and passive safety from x.
//!  - edge_valid(from, u, to, dt): `to` as state_valid does (`from` was checked when it was
//!    created), and cone, closing speed, keep-out and plume at points of the edge spaced at most
//!    `resolution_m` apart (at most `max_points_per_edge`; a longer edge is rejected). Between
//!    its end states the edge is the cubic Hermite curve of their positions and velocities (exact
//!    for a constant target-frame acceleration, within millimetres of the integrated arc for a
//!    planning step), its attitude the slerp of their quaternions; the plume uses the edge's
//!    control u. Far from the port, the sphere and the speed limit (bounds on the whole curve),
//!    the edge is accepted without sampling.
//!  - edge_valid(from, to, dt) (no control known): the same without the plume rule.
//!  Every analytic connection goes through SpacecraftModel::propagate_connection, which asks
//!  AllOf::edge_collision_free, which falls back to these (the rules have no "pruning" part).
//!
//! ### Margins
//! The planner keeps small margins beyond each limit (ApproachCheckOptions, 0 allowed): they
//! cover the difference between the Hermite curve and the replayed trajectory that the
//! independent verifier (scripts/verify/) evaluates, so a plan that passes here passes there.
//!
//! ### Passive safety, how it is decided
//! Free space: the exact closest point of the segment r + v t, t in [0, horizon]. HCW: the drift
//! distance d(t) = |r(t) - center| is Lipschitz with the drift speed; [0, horizon] is cut into
//! `drift_samples` intervals, and an interval whose Lipschitz lower bound
//! (d_i + d_(i+1) - L h) / 2 falls below the radius (plus margin) is bisected (an explicit stack
//! of at most 2 x `max_drift_depth` intervals, no allocation) until it is proven clear or a
//! sampled point is inside; an interval still undecided at the deepest level counts as unsafe.
//! L is the larger end speed widened by h (4 n² |r| + 2 n |v|) (the CW acceleration bound).

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/approach.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Tuning of ApproachConstraints. Units in the names.
struct ApproachCheckOptions {
  double cone_margin_rad = 0.2 * 3.14159265358979323846 / 180.0;   //!< kept inside the cone
  double speed_margin_mps = 2e-4;     //!< kept below the closing-speed limit
  double distance_margin_m = 0.05;    //!< kept outside the keep-out sphere (states and drifts)
  double plume_margin_rad = 1.0 * 3.14159265358979323846 / 180.0;  //!< kept beyond the plume angle
  double resolution_m = 0.05;         //!< largest spacing of the points checked along an edge
  int max_points_per_edge = 2048;     //!< an edge needing more points is rejected
  int drift_samples = 64;             //!< HCW drift: initial intervals over the horizon
  int max_drift_depth = 16;           //!< HCW drift: bisection depth of an undecided interval
};

//! The worst margin of each rule along a trajectory (margins_along); NaN: the rule is off or no
//! point falls under it. >= 0 means satisfied.
struct ApproachMargins {
  double cone_deg = std::numeric_limits<double>::quiet_NaN();            //!< half angle - angle
  double closing_speed_mps = std::numeric_limits<double>::quiet_NaN();   //!< limit - speed
  double keep_out_m = std::numeric_limits<double>::quiet_NaN();          //!< |r - c| - radius
  double plume_deg = std::numeric_limits<double>::quiet_NaN();           //!< angle - half angle
  double passive_safety_m = std::numeric_limits<double>::quiet_NaN();    //!< drift min distance - radius
};

//! Which rule a state breaks (first_violation).
enum class ApproachRule { None, Cone, ClosingSpeed, KeepOut, Plume, PassiveSafety, InvalidRules };

inline const char* to_string(ApproachRule r) noexcept {
  switch (r) {
    case ApproachRule::None: return "none";
    case ApproachRule::Cone: return "cone";
    case ApproachRule::ClosingSpeed: return "closing_speed";
    case ApproachRule::KeepOut: return "keep_out_sphere";
    case ApproachRule::Plume: return "plume";
    case ApproachRule::PassiveSafety: return "passive_safety";
    case ApproachRule::InvalidRules: return "invalid_rules";
  }
  return "unknown";
}

class ApproachConstraints {
 public:
  static constexpr double kTinyRange = 1e-9;  //!< m: no direction to the port below this

  //! No rules: accepts everything.
  ApproachConstraints() = default;
  //! `rules` (approach.hpp; off when !rules.enabled), the chaser (its thrust limits decide which
  //! thruster fires), the mean motion n (rad/s; 0: free space, > 0: HCW drift).
  ApproachConstraints(const ApproachRules& rules, const SpacecraftParams& craft, double mean_motion_radps,
                      const ApproachCheckOptions& options = ApproachCheckOptions{}) noexcept
      : rules_(rules), options_(options), n_(mean_motion_radps > 0.0 ? mean_motion_radps : 0.0) {
    if (!rules_.enabled) rules_ = ApproachRules{};
    fire_threshold_N_ = 1e-9 * craft.max_thrust_N;
    invalid_ = rules_.validate();  // nullptr when not enabled
    if (!invalid_ && rules_.enabled && rules_.passive_safety.enabled &&
        !(rules_.passive_safety.horizon_s <= limits::kMaxPassiveSafetyHorizon_s)) invalid_ = "passive_safety.horizon_s";
  }

  const char* invalid_rule() const noexcept { return invalid_; }  //!< nullptr or the unusable field (limits.hpp)
  const ApproachRules& rules() const noexcept { return rules_; }
  const ApproachCheckOptions& options() const noexcept { return options_; }
  double mean_motion_radps() const noexcept { return n_; }
  bool enabled() const noexcept { return rules_.enabled; }

  //! The corridor (file comment), exactly (no margin).
  bool in_corridor(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || !rules_.cone.enabled) return false;
    const Eigen::Vector3d rel = r - rules_.port_position_m;
    const double rho = rel.norm();
    if (rho > rules_.cone.range_m) return false;
    if (rho < kTinyRange) return true;
    return angle_between(rel, rules_.port_axis) <= rules_.cone.half_angle_rad;
  }

  // ---- margins of single points (exact definitions, no planner margin) ----------------------

  //! Cone rule margin at r, rad (+inf when rho > range_m or no cone).
  double cone_margin_rad(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || !rules_.cone.enabled) return kInf;
    const Eigen::Vector3d rel = r - rules_.port_position_m;
    const double rho = rel.norm();
    if (rho > rules_.cone.range_m) return kInf;
    const double ang = rho < kTinyRange ? 0.0 : angle_between(rel, rules_.port_axis);
    return rules_.cone.half_angle_rad - ang;
  }
  //! Closing speed margin (limit - speed) at (r, v), m/s (+inf at the port or no rule).
  double closing_speed_margin_mps(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const noexcept {
    if (!rules_.enabled || !rules_.closing_speed.enabled) return kInf;
    const Eigen::Vector3d rel = r - rules_.port_position_m;
    const double rho = rel.norm();
    if (rho < kTinyRange) return kInf;
    const double s = -v.dot(rel) / rho;
    return rules_.closing_speed.limit_mps(rho) - s;
  }
  //! Keep-out clearance |r - c| - radius at r, m (+inf inside the corridor or no sphere).
  double keep_out_margin_m(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || !rules_.keep_out.enabled) return kInf;
    if (in_corridor(r)) return kInf;
    return (r - rules_.keep_out.center_m).norm() - rules_.keep_out.radius_m;
  }
  //! Plume margin (angle - half angle) at a pose with body thrust u_N, rad (+inf: no thruster
  //! fires, out of range, or no rule). `q` body to T, scalar first.
  double plume_margin_rad(const Eigen::Vector3d& r, const Eigen::Vector4d& q,
                          const Eigen::Vector3d& u_N) const noexcept {
    if (!rules_.enabled || !rules_.plume.enabled) return kInf;
    const Eigen::Vector3d to_port = rules_.port_position_m - r;
    const double rho = to_port.norm();
    if (rho > rules_.plume.range_m || rho < kTinyRange) return kInf;
    bool any = false;
    for (int k = 0; k < 3; ++k) any = any || std::fabs(u_N[k]) > fire_threshold_N_[k];
    if (!any) return kInf;
    const Eigen::Matrix3d R = rotation(q);
    double worst = kInf;
    for (int k = 0; k < 3; ++k) {
      if (!(std::fabs(u_N[k]) > fire_threshold_N_[k])) continue;
      const Eigen::Vector3d exhaust = (u_N[k] > 0.0 ? -1.0 : 1.0) * R.col(k);
      worst = std::fmin(worst, angle_between(exhaust, to_port) - rules_.plume.half_angle_rad);
    }
    return worst;
  }
  //! Passive safety: the drift's smallest |r(t) - c| - radius over [0, horizon], m, found by
  //! dense sampling (one point a second, at least 2048) and golden-section refinement around
  //! the lowest sample: for reports, not for the search (+inf when off or inside the corridor).
  double passive_safety_margin_m(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const noexcept {
    if (!passive_on() || in_corridor(r)) return kInf;
    const Eigen::Vector3d c = rules_.keep_out.center_m;
    const double H = rules_.passive_safety.horizon_s;
    if (n_ == 0.0) return line_min_distance(r - c, v, H) - rules_.keep_out.radius_m;
    const int k = static_cast<int>(std::fmin(limits::kMaxDriftReportSamples, std::fmax(2048.0, std::ceil(H))));
    double best = kInf, tbest = 0.0;
    for (int i = 0; i <= k; ++i) {
      const double t = H * i / k;
      const double d = (drift_position(r, v, t) - c).norm();
      if (d < best) {
        best = d;
        tbest = t;
      }
    }
    double lo = std::fmax(0.0, tbest - H / k), hi = std::fmin(H, tbest + H / k);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 80; ++it) {
      const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
      if ((drift_position(r, v, a) - c).norm() < (drift_position(r, v, b) - c).norm()) hi = b;
      else lo = a;
    }
    best = std::fmin(best, (drift_position(r, v, 0.5 * (lo + hi)) - c).norm());
    return best - rules_.keep_out.radius_m;
  }

  //! Free drift position after t_s seconds from (r, v): r + v t (free space) or closed-form CW.
  Eigen::Vector3d drift_position(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    if (n_ == 0.0) return r + v * t_s;
    const double n = n_, th = n * t_s, s = std::sin(th), c = std::cos(th);
    return Eigen::Vector3d((4.0 - 3.0 * c) * r[0] + s / n * v[0] + 2.0 * (1.0 - c) / n * v[1],
                           6.0 * (s - th) * r[0] + r[1] - 2.0 * (1.0 - c) / n * v[0] + (4.0 * s - 3.0 * th) / n * v[1],
                           c * r[2] + s / n * v[2]);
  }
  Eigen::Vector3d drift_velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    if (n_ == 0.0) return v;
    const double n = n_, th = n * t_s, s = std::sin(th), c = std::cos(th);
    return Eigen::Vector3d(3.0 * n * s * r[0] + c * v[0] + 2.0 * s * v[1],
                           -6.0 * n * (1.0 - c) * r[0] - 2.0 * s * v[0] + (4.0 * c - 3.0) * v[1],
                           -n * s * r[2] + c * v[2]);
  }

  //! The search's decision (file comment): true when the drift from (r, v) keeps at least
  //! radius + distance_margin_m from the centre over the horizon (or the rule does not apply).
  bool passively_safe(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const noexcept {
    if (!passive_on() || in_corridor(r)) return true;
    const Eigen::Vector3d c = rules_.keep_out.center_m;
    const double need = rules_.keep_out.radius_m + options_.distance_margin_m;
    const double H = rules_.passive_safety.horizon_s;
    if (n_ == 0.0) return line_min_distance(r - c, v, H) >= need;
    struct Interval {
      double t0, t1, d0, d1, s0, s1;  // times, distances, speeds at the ends
      int depth;
    };
    constexpr int kStack = 64;
    Interval stack[kStack];
    const int K = options_.drift_samples > 0 ? std::min(options_.drift_samples, limits::kMaxDriftEvaluations / 2) : 1;
    long evaluations = 0;  // the work meter
    const int max_depth = options_.max_drift_depth < 0 ? 0 : options_.max_drift_depth;
    auto sample = [&](double t, double& d, double& s) noexcept {
      ++evaluations;
      const Eigen::Vector3d p = drift_position(r, v, t);
      d = (p - c).norm();
      s = drift_velocity(r, v, t).norm();
    };
    double t_prev = 0.0, d_prev = 0.0, s_prev = 0.0;
    sample(0.0, d_prev, s_prev);
    if (d_prev < need) return false;
    for (int i = 1; i <= K; ++i) {
      const double t = H * i / K;
      double d = 0.0, s = 0.0;
      sample(t, d, s);
      if (d < need) return false;
      int top = 0;
      stack[top++] = {t_prev, t, d_prev, d, s_prev, s, 0};
      while (top > 0) {
        const Interval iv = stack[--top];
        const double h = iv.t1 - iv.t0;
        const double rr = std::fmax(iv.d0, iv.d1) + (c.norm());
        const double lip = std::fmax(iv.s0, iv.s1) + h * (4.0 * n_ * n_ * rr + 2.0 * n_ * std::fmax(iv.s0, iv.s1));
        if (0.5 * (iv.d0 + iv.d1 - lip * h) >= need) continue;  // proven clear
        if (iv.depth >= max_depth || top + 2 > kStack || evaluations >= limits::kMaxDriftEvaluations)
          return false;  // undecided (or out of work): unsafe
        const double tm = 0.5 * (iv.t0 + iv.t1);
        double dm = 0.0, sm = 0.0;
        sample(tm, dm, sm);
        if (dm < need) return false;
        stack[top++] = {iv.t0, tm, iv.d0, dm, iv.s0, sm, iv.depth + 1};
        stack[top++] = {tm, iv.t1, dm, iv.d1, sm, iv.s1, iv.depth + 1};
      }
      t_prev = t;
      d_prev = d;
      s_prev = s;
    }
    return true;
  }

  // ---- the Checker interface (model.hpp) ----------------------------------------------------

  bool state_valid(const State& x) const noexcept { return first_violation(x) == ApproachRule::None; }

  //! The first rule the state `x` breaks with the planner's margins (ApproachRule::None if none);
  //! the plume needs a control and is not asked here.
  ApproachRule first_violation(const State& x) const noexcept {
    if (!rules_.enabled) return ApproachRule::None;
    if (invalid_ != nullptr) return ApproachRule::InvalidRules;
    const Eigen::Vector3d r = x.segment<3>(kPos), v = x.segment<3>(kVel);
    if (!r.allFinite() || !v.allFinite()) return ApproachRule::Cone;
    const PointFlags f = point_flags(r, v);
    if (!f.cone) return ApproachRule::Cone;
    if (!f.speed) return ApproachRule::ClosingSpeed;
    if (!f.keep_out) return ApproachRule::KeepOut;
    if (!passively_safe(r, v)) return ApproachRule::PassiveSafety;
    return ApproachRule::None;
  }

  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    return edge_check(from, nullptr, to, dt_s);
  }
  bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    return edge_check(from, &u, to, dt_s);
  }

  // ---- reports -------------------------------------------------------------------------------

  //! The worst exact margin of each rule along a trajectory (states, the controls held after
  //! each, their times): at every state and at points of each edge no farther apart than
  //! resolution_m (at most 4096 per edge) on the Hermite curve (file comment); passive safety
  //! at every state. Degrees for the angles. For summaries; allocation-free, not bounded.
  ApproachMargins margins_along(const std::vector<State>& states, const std::vector<Control>& controls,
                                const std::vector<double>& times_s, double resolution_m = 0.0) const noexcept {
    ApproachMargins m;
    if (!rules_.enabled) return m;
    const double res = resolution_m > 0.0 ? resolution_m : options_.resolution_m;
    double cone = kInf, speed = kInf, keep = kInf, plume = kInf, passive = kInf;
    const auto at = [&](const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Eigen::Vector4d& q,
                        const Control* u) noexcept {
      cone = std::fmin(cone, cone_margin_rad(r));
      speed = std::fmin(speed, closing_speed_margin_mps(r, v));
      keep = std::fmin(keep, keep_out_margin_m(r));
      if (u != nullptr) plume = std::fmin(plume, plume_margin_rad(r, q, u->segment<3>(kThrust)));
    };
    for (std::size_t i = 0; i < states.size(); ++i) {
      const State& x = states[i];
      const Control* u = i < controls.size() ? &controls[i] : nullptr;
      at(x.segment<3>(kPos), x.segment<3>(kVel), x.segment<4>(kQuat), u);
      passive = std::fmin(passive, passive_safety_margin_m(x.segment<3>(kPos), x.segment<3>(kVel)));
      if (i + 1 >= states.size()) break;
      if (i > 0 && i - 1 < controls.size()) {  // the end of the previous edge under its control
        at(x.segment<3>(kPos), x.segment<3>(kVel), x.segment<4>(kQuat), &controls[i - 1]);
      }
      const double dt = (i + 1 < times_s.size() && i < times_s.size()) ? times_s[i + 1] - times_s[i] : 0.0;
      if (!(dt > 0.0)) continue;
      const Hermite h(x, states[i + 1], dt);
      const double n = std::ceil(h.length_bound() / res);
      const int steps = n >= 4096.0 ? 4096 : std::max(1, static_cast<int>(n));
      for (int k = 1; k < steps; ++k) {
        const double s = static_cast<double>(k) / steps;
        at(h.position(s), h.velocity(s), h.attitude(s), u);
      }
    }
    const double deg = 180.0 / 3.14159265358979323846;
    const auto fin = [](double v, double scale) noexcept {
      return std::isfinite(v) ? v * scale : std::numeric_limits<double>::quiet_NaN();
    };
    m.cone_deg = fin(cone, deg);
    m.closing_speed_mps = fin(speed, 1.0);
    m.keep_out_m = fin(keep, 1.0);
    m.plume_deg = fin(plume, deg);
    m.passive_safety_m = fin(passive, 1.0);
    return m;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  struct PointFlags {
    bool cone = true, speed = true, keep_out = true;
  };

  //! Cubic Hermite curve of an edge (positions and velocities at its ends, s in [0, 1]) and the
  //! slerp of its attitudes.
  struct Hermite {
    Eigen::Vector3d p0, p1, m0, m1;  // m = v dt
    double dt;
    Eigen::Quaterniond q0, q1;
    Hermite(const State& a, const State& b, double dt_s) noexcept
        : p0(a.segment<3>(kPos)), p1(b.segment<3>(kPos)), m0(a.segment<3>(kVel) * dt_s),
          m1(b.segment<3>(kVel) * dt_s), dt(dt_s),
          q0(a[kQuat], a[kQuat + 1], a[kQuat + 2], a[kQuat + 3]),
          q1(b[kQuat], b[kQuat + 1], b[kQuat + 2], b[kQuat + 3]) {
      q0.normalize();
      q1.normalize();
    }
    Eigen::Vector3d position(double s) const noexcept {
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    }
    Eigen::Vector3d velocity(double s) const noexcept {
      const double s2 = s * s;
      return ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / dt;
    }
    Eigen::Vector4d attitude(double s) const noexcept {
      const Eigen::Quaterniond q = q0.slerp(s, q1);
      return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    }
    //! An upper bound of the curve's length: its speed is bounded by the control points' hull.
    double length_bound() const noexcept {
      // Bezier control points b0 = p0, b1 = p0 + m0/3, b2 = p1 - m1/3, b3 = p1: length <= polygon.
      const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
      return (b1 - p0).norm() + (b2 - b1).norm() + (p1 - b2).norm();
    }
    //! Largest distance of the curve from p0 (hull bound) and largest speed bound (m/s).
    double reach_from_start() const noexcept {
      const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
      return std::fmax(std::fmax((b1 - p0).norm(), (b2 - p0).norm()), (p1 - p0).norm());
    }
    double speed_bound() const noexcept {
      // The derivative is a quadratic Bezier with control points 3(b1-b0), 3(b2-b1), 3(b3-b2).
      const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
      return 3.0 * std::fmax(std::fmax((b1 - p0).norm(), (b2 - b1).norm()), (p1 - b2).norm()) / dt;
    }
  };

  bool passive_on() const noexcept {
    return rules_.enabled && rules_.passive_safety.enabled && rules_.keep_out.enabled;
  }

  static double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }
  static Eigen::Matrix3d rotation(const Eigen::Vector4d& q) noexcept {
    Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
    e.normalize();
    return e.toRotationMatrix();
  }
  static double line_min_distance(const Eigen::Vector3d& rel, const Eigen::Vector3d& v, double H) noexcept {
    const double vv = v.squaredNorm();
    double t = vv > 0.0 ? -rel.dot(v) / vv : 0.0;
    t = std::fmin(std::fmax(t, 0.0), H);
    return (rel + v * t).norm();
  }

  //! The cone, speed and keep-out rules at one point, with the planner's margins.
  PointFlags point_flags(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const noexcept {
    PointFlags f;
    const Eigen::Vector3d rel = r - rules_.port_position_m;
    const double rho = rel.norm();
    bool corridor = false;
    if (rules_.cone.enabled && rho <= rules_.cone.range_m) {
      const double ang = rho < kTinyRange ? 0.0 : angle_between(rel, rules_.port_axis);
      corridor = ang <= rules_.cone.half_angle_rad;
      f.cone = ang <= rules_.cone.half_angle_rad - options_.cone_margin_rad || rho < kTinyRange;
    }
    if (rules_.closing_speed.enabled && rho >= kTinyRange)
      f.speed = -v.dot(rel) / rho <= rules_.closing_speed.limit_mps(rho) - options_.speed_margin_mps;
    if (rules_.keep_out.enabled && !corridor)
      f.keep_out = (r - rules_.keep_out.center_m).norm() >= rules_.keep_out.radius_m + options_.distance_margin_m;
    return f;
  }

  bool edge_check(const State& from, const Control* u, const State& to, double dt_s) const noexcept {
    if (!rules_.enabled) return true;
    if (first_violation(to) != ApproachRule::None) return false;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return true;  // a zero-length edge: `to` alone
    const Hermite h(from, to, dt_s);
    // Whole-curve bounds: skip the sampling when no rule can bite anywhere along the edge.
    const double reach = h.reach_from_start();
    const Eigen::Vector3d p0 = h.p0;
    const double rho0 = (p0 - rules_.port_position_m).norm();
    const double rho_min = std::fmax(0.0, rho0 - reach);
    bool near = false;
    if (rules_.cone.enabled && rho_min <= rules_.cone.range_m) near = true;
    if (rules_.plume.enabled && u != nullptr && rho_min <= rules_.plume.range_m) near = true;
    if (rules_.keep_out.enabled &&
        (p0 - rules_.keep_out.center_m).norm() - reach <= rules_.keep_out.radius_m + options_.distance_margin_m)
      near = true;
    if (rules_.closing_speed.enabled &&
        h.speed_bound() > rules_.closing_speed.limit_mps(rho_min) - options_.speed_margin_mps)
      near = true;
    if (!near) return true;
    const double n = std::ceil(h.length_bound() / options_.resolution_m);
    if (!(n <= static_cast<double>(options_.max_points_per_edge))) return false;
    const int steps = std::max(1, static_cast<int>(n));
    const bool plume = rules_.plume.enabled && u != nullptr;
    const Eigen::Vector3d thrust = u != nullptr ? Eigen::Vector3d(u->segment<3>(kThrust)) : Eigen::Vector3d::Zero();
    for (int k = 0; k <= steps; ++k) {
      const double s = static_cast<double>(k) / steps;
      const Eigen::Vector3d r = h.position(s);
      if (k > 0 && k < steps) {
        const PointFlags f = point_flags(r, h.velocity(s));
        if (!f.cone || !f.speed || !f.keep_out) return false;
      }
      if (plume && plume_margin_rad(r, h.attitude(s), thrust) < options_.plume_margin_rad) return false;
    }
    return true;
  }

  ApproachRules rules_{};
  const char* invalid_ = nullptr;
  ApproachCheckOptions options_{};
  double n_ = 0.0;
  Eigen::Vector3d fire_threshold_N_ = Eigen::Vector3d::Zero();
};

//! The approach checker a Problem implies: its rules, its chaser, and its dynamics' drift.
inline ApproachConstraints make_approach_constraints(const Problem& problem,
                                                     const ApproachCheckOptions& options = ApproachCheckOptions{}) noexcept {
  const double n =
      problem.dynamics.model == DynamicsChoice::Model::Hcw ? problem.dynamics.mean_motion_radps : 0.0;
  return ApproachConstraints(problem.approach, problem.spacecraft, n, options);
}

}  // namespace sbmpo::spacecraft
