#pragma once
//! @file approach_constraints.hpp
//! `ApproachConstraints`: the docking-approach rules of approach.hpp (cone, closing speed,
//! keep-out zones, plume, passive safety) as a Checker of `SpacecraftModel` (model.hpp), to be
//! composed with the obstacle checker: `sbmpo::AllOf<ObstacleField, ApproachConstraints>`. The
//! planner core knows nothing of them. Eigen only; after configure() every query is const,
//! noexcept, allocation-free and bounded in work.
//!
//! ### Definitions (approach.hpp; p the port, a the unit axis, rho = |r - p|, all in T)
//!  - corridor: rho <= cone.range_m and angle(r - c, a) <= cone.half_angle, c = p - apex_offset_m a
//!    the cone's apex (r = c counts as inside); no cone block: the corridor is empty;
//!  - cone rule: every position with rho <= cone.range_m lies in the corridor;
//!  - closing speed s = -v·(r - p)/rho <= max(floor_mps, per_m rho) (skipped at rho < 1e-9);
//!  - keep-out: outside the corridor, the signed Euclidean distance to every zone's surface (the
//!    keep_out_sphere and keep_out_ellipsoid shorthands and the keep_out list) is >= 0;
//!  - plume: within plume.range_m of the port, for every body axis k with |u_k| > 1e-9
//!    max_thrust_k, the exhaust direction -sign(u_k) R(q) e_k makes an angle >= half_angle with
//!    (p - r)/rho;
//!  - passive safety: from every state of the path outside the corridor, free drift (no
//!    thrust) for horizon_s, from the state and from every velocity within
//!    passive_safety.velocity_error_mps of it, stays out of every zone (approach_drift.hpp).
//!
//! ### How they are applied
//!  - state_valid(x): cone, closing speed and keep-out at x, and passive safety from x.
//!  - both edge_valid, with passive_spacing_s > 0 (default 1 s; 0: off): passive safety also from the
//!    edge's interior Hermite states at most that far apart (at most 256 per edge), before any
//!    other test: the rule then holds between the waypoints too, sampled (not bounded).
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
//! approach_drift.hpp: a Lipschitz certificate of the dispersed drift's distance bound over the
//! horizon (exact closest point for a sphere in free space without errors).

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/approach.hpp"
#include "sbmpo/spacecraft/constraints/approach_drift.hpp"
#include "sbmpo/spacecraft/constraints/approach_geometry.hpp"
#include "sbmpo/spacecraft/constraints/approach_hermite.hpp"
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
  //! Passive safety between an edge's end states: from its Hermite states at most this far
  //! apart in time, s (at most 256 per edge; 0: only at the states the planner creates). The
  //! default 1 s is the whole-path rule of issue 22, the spacing the verifier checks, so a plan
  //! the planner calls solved keeps passive safety between its waypoints too.
  double passive_spacing_s = 1.0;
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
    if (!invalid_ && rules_.enabled) {
      KeepOutZone z[kMaxZonesTotal];
      nzones_ = rules_.zones(z);
      for (int i = 0; i < nzones_; ++i) zones_[i] = approach_geometry::ZoneFrame(z[i]);
    }
    apex_ = rules_.cone_apex_m();
    drift_.n = n_;
  }

  const char* invalid_rule() const noexcept { return invalid_; }  //!< nullptr or the unusable field (limits.hpp)
  const ApproachRules& rules() const noexcept { return rules_; }
  const ApproachCheckOptions& options() const noexcept { return options_; }
  double mean_motion_radps() const noexcept { return n_; }
  bool enabled() const noexcept { return rules_.enabled; }

  //! The corridor (file comment), exactly (no margin).
  bool in_corridor(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || !rules_.cone.enabled) return false;
    if ((r - rules_.port_position_m).norm() > rules_.cone.range_m) return false;
    return corridor_angle(r) <= rules_.cone.half_angle_rad;
  }
  //! The angle of r from the corridor's axis seen from its apex, rad (0 at the apex).
  double corridor_angle(const Eigen::Vector3d& r) const noexcept {
    const Eigen::Vector3d rel = r - apex_;
    return rel.norm() < kTinyRange ? 0.0 : angle_between(rel, rules_.port_axis);
  }
  int num_zones() const noexcept { return nzones_; }  //!< keep-out zones (ApproachRules::zones order)
  const approach_geometry::ZoneFrame& zone(int i) const noexcept { return zones_[i]; }
  const FreeDrift& drift() const noexcept { return drift_; }

  // ---- margins of single points (exact definitions, no planner margin) ----------------------

  //! Cone rule margin at r, rad (+inf when rho > range_m + lead_in_m or no cone).
  double cone_margin_rad(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || !rules_.cone.enabled) return kInf;
    if ((r - rules_.port_position_m).norm() > rules_.cone.rule_range_m()) return kInf;
    return rules_.cone.half_angle_rad - corridor_angle(r);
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
  //! Keep-out clearance at r: the least signed distance to a zone's surface, m (exact; +inf
  //! inside the corridor or without zones).
  double keep_out_margin_m(const Eigen::Vector3d& r) const noexcept {
    if (!rules_.enabled || nzones_ == 0 || in_corridor(r)) return kInf;
    double m = kInf;
    for (int i = 0; i < nzones_; ++i) m = std::fmin(m, zones_[i].signed_distance(r));
    return m;
  }
  //! The same for zone i alone.
  double keep_out_margin_m(const Eigen::Vector3d& r, int i) const noexcept {
    if (!rules_.enabled || i < 0 || i >= nzones_ || in_corridor(r)) return kInf;
    return zones_[i].signed_distance(r);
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
  //! Passive safety margin from (r, v): over the zones and over the ball of velocity errors
  //! (passive_safety.velocity_error_mps), the least of the dispersed drift's distance bound
  //! (approach_drift.hpp) over [0, horizon], by dense sampling: for reports, not for the search
  //! (+inf when off or inside the corridor). `pos_err_m`: a ball of position errors besides.
  double passive_safety_margin_m(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double pos_err_m = 0.0) const noexcept {
    if (!passive_on() || in_corridor(r)) return kInf;
    double m = kInf;
    for (int i = 0; i < nzones_; ++i)
      m = std::fmin(m, drift_min_margin(drift_, zones_[i], r, v, rules_.passive_safety.horizon_s, pos_err_m,
                                        rules_.passive_safety.velocity_error_mps));
    return m;
  }

  //! Free drift position after t_s seconds from (r, v): r + v t (free space) or closed-form CW.
  Eigen::Vector3d drift_position(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    return drift_.position(r, v, t_s);
  }
  Eigen::Vector3d drift_velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    return drift_.velocity(r, v, t_s);
  }

  //! The search's decision (approach_drift.hpp): true when every drift from within pos_err_m
  //! and passive_safety.velocity_error_mps of (r, v) is proven to keep distance_margin_m from
  //! every zone over the horizon (or the rule does not apply).
  bool passively_safe(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double pos_err_m = 0.0) const noexcept {
    if (!passive_on() || in_corridor(r)) return true;
    const DriftSearch search{options_.drift_samples, options_.max_drift_depth};
    for (int i = 0; i < nzones_; ++i)
      if (!drift_clear(drift_, zones_[i], r, v, rules_.passive_safety.horizon_s, options_.distance_margin_m, pos_err_m,
                       rules_.passive_safety.velocity_error_mps, search))
        return false;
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
  //! at every state and at interior Hermite states at least every second (at most 256 per edge),
  //! so the reported margin is the least over the whole path at that spacing. Degrees for the angles. For summaries; allocation-free, not bounded.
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
      const EdgeHermite h(x, states[i + 1], dt);
      const int pieces = passive_on() ? std::max(passive_pieces(dt), static_cast<int>(std::fmin(256.0, std::ceil(dt)))) : 1;
      for (int k = 1; k < pieces; ++k) {  // passive safety between the states, at least every 1 s
        const double s = static_cast<double>(k) / pieces;
        passive = std::fmin(passive, passive_safety_margin_m(h.position(s), h.velocity(s)));
      }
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

  bool passive_on() const noexcept { return rules_.enabled && rules_.passive_safety.enabled && nzones_ > 0; }

  static double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }
  static Eigen::Matrix3d rotation(const Eigen::Vector4d& q) noexcept {
    Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
    e.normalize();
    return e.toRotationMatrix();
  }
  //! The cone, speed and keep-out rules at one point, with the planner's margins.
  PointFlags point_flags(const Eigen::Vector3d& r, const Eigen::Vector3d& v) const noexcept {
    PointFlags f;
    const Eigen::Vector3d rel = r - rules_.port_position_m;
    const double rho = rel.norm();
    bool corridor = false;
    if (rules_.cone.enabled && rho <= rules_.cone.rule_range_m()) {
      const double ang = corridor_angle(r);
      corridor = rho <= rules_.cone.range_m && ang <= rules_.cone.half_angle_rad;
      f.cone = ang <= rules_.cone.half_angle_rad - options_.cone_margin_rad || (r - apex_).norm() < kTinyRange;
    }
    if (rules_.closing_speed.enabled && rho >= kTinyRange)
      f.speed = -v.dot(rel) / rho <= rules_.closing_speed.limit_mps(rho) - options_.speed_margin_mps;
    if (!corridor)
      for (int i = 0; i < nzones_ && f.keep_out; ++i) {
        const double need = options_.distance_margin_m;
        f.keep_out = zones_[i].distance_lower_bound(r) >= need || zones_[i].signed_distance(r) >= need;
      }
    return f;
  }

  //! How many pieces an edge is cut into for passive safety between its ends.
  int passive_pieces(double dt_s) const noexcept {
    if (!(options_.passive_spacing_s > 0.0) || !(dt_s > 0.0)) return 1;
    const double k = std::ceil(dt_s / options_.passive_spacing_s);
    return k >= 256.0 ? 256 : std::max(1, static_cast<int>(k));
  }
  //! Passive safety from the edge's interior Hermite states (passive_spacing_s apart).
  bool path_passively_safe(const EdgeHermite& h) const noexcept {
    const int K = passive_pieces(h.dt);
    for (int k = 1; k < K; ++k) {
      const double s = static_cast<double>(k) / K;
      if (!passively_safe(h.position(s), h.velocity(s))) return false;
    }
    return true;
  }

  bool edge_check(const State& from, const Control* u, const State& to, double dt_s) const noexcept {
    if (!rules_.enabled) return true;
    if (first_violation(to) != ApproachRule::None) return false;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return true;  // a zero-length edge: `to` alone
    const EdgeHermite h(from, to, dt_s);
    if (passive_on() && !path_passively_safe(h)) return false;
    // Whole-curve bounds: skip the sampling when no rule can bite anywhere along the edge.
    const double reach = h.reach_from_start();
    const Eigen::Vector3d p0 = h.p0;
    const double rho0 = (p0 - rules_.port_position_m).norm();
    const double rho_min = std::fmax(0.0, rho0 - reach);
    bool near = false;
    if (rules_.cone.enabled && rho_min <= rules_.cone.rule_range_m()) near = true;
    if (rules_.plume.enabled && u != nullptr && rho_min <= rules_.plume.range_m) near = true;
    for (int i = 0; i < nzones_ && !near; ++i)
      if (zones_[i].distance_lower_bound(p0) - reach <= options_.distance_margin_m) near = true;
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
  approach_geometry::ZoneFrame zones_[kMaxZonesTotal];
  int nzones_ = 0;
  Eigen::Vector3d apex_ = Eigen::Vector3d::Zero();  // the cone's apex, T
  FreeDrift drift_{};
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
