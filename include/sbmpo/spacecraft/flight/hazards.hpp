#pragma once
//! @file hazards.hpp
//! What a fallback must stay clear of: the obstacles, the keep-out zones and, with a cone rule,
//! the cone's range ball outside the corridor (the ball is entered only through the corridor's
//! mouth: outside the corridor it is a keep-out zone), and nothing else (a coast that closes
//! faster than the approach's speed rule is still safe: that rule shapes a nominal approach,
//! not an abort).
//!
//! `hazards_of(checker)` gives the hazard checker of a problem's whole checker:
//!  - sbmpo::AllOf<ObstacleField, ApproachConstraints> (the CLI's environment): the obstacles
//!    with their planning margin (clearance_m), the keep-out zones and the cone's range ball outside
//!    the corridor with the approach's distance margin (ApproachCheckOptions::distance_margin_m);
//!  - any other checker: that checker itself (all of its rules are hazards).
//! The result refers to the checker (pointers): keep the checker alive and in place.
//!
//! A hazard checker is a Checker (model.hpp) with, optionally, `double min_clearance(const
//! State&) const` (m; < 0 inside): the supervisor ranks avoidance manoeuvres by it. All queries
//! are noexcept, allocation-free and bounded.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "sbmpo/constraints.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/flight/tracking.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The keep-out zones of a set of approach rules, and the cone's range ball, as a hazard: signed
//! distance >= the distance margin outside the corridor (approach.hpp), at states and along
//! edges. An edge is checked on its chord with the sag allowance |v_b - v_a| dt / 8 (the largest
//! distance of a constant-acceleration arc from its chord); no zone, or rules off: all is clear.
class KeepOutHazard {
 public:
  KeepOutHazard() = default;
  explicit KeepOutHazard(const ApproachConstraints* rules) noexcept : rules_(rules) {}

  bool state_valid(const State& x) const noexcept {
    return !active() || min_clearance(x) >= margin_m();
  }
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    if (!active()) return true;
    if (!state_valid(to)) return false;
    const Eigen::Vector3d a = from.segment<3>(kPos), b = to.segment<3>(kPos);
    if (rules_->in_corridor(a) && rules_->in_corridor(b)) return true;
    const Eigen::Vector3d ab = b - a;
    const double sag = (to.segment<3>(kVel) - from.segment<3>(kVel)).norm() * std::fabs(dt_s) / 8.0;
    if (ball_active()) {  // the cone's range ball, as a sphere about the port
      const Eigen::Vector3d c = rules_->rules().port_position_m;
      const Eigen::Vector3d p = closest_on_chord(a, ab, c);
      if (!rules_->in_corridor(p) && (p - c).norm() - rules_->rules().cone.range_m - sag < margin_m()) return false;
    }
    for (int i = 0; i < rules_->num_zones(); ++i) {
      const auto& z = rules_->zone(i);
      if (z.kind == KeepOutZone::Kind::Sphere) {
        const Eigen::Vector3d p = closest_on_chord(a, ab, z.center);
        if (!rules_->in_corridor(p) && z.signed_distance(p) - sag < margin_m()) return false;
        continue;
      }
      // An ellipsoid: the chord's points 0.1 m apart (at most 256), each in the corridor or
      // clear by the margin, the sag and half the spacing (the distance is 1-Lipschitz).
      const int k = std::max(1, std::min(256, static_cast<int>(std::ceil(ab.norm() / 0.1))));
      const double half = 0.5 * ab.norm() / k;
      for (int j = 0; j <= k; ++j) {
        const Eigen::Vector3d p = a + (static_cast<double>(j) / k) * ab;
        if (!rules_->in_corridor(p) && z.signed_distance(p) - sag - half < margin_m()) return false;
      }
    }
    return true;
  }
  //! The least signed distance to a keep-out zone or to the cone's range ball (m), +inf inside
  //! the corridor or without zones and cone.
  double min_clearance(const State& x) const noexcept {
    if (!active()) return std::numeric_limits<double>::infinity();
    const Eigen::Vector3d r = x.segment<3>(kPos);
    double m = rules_->num_zones() > 0 ? rules_->keep_out_margin_m(r) : std::numeric_limits<double>::infinity();
    if (ball_active() && !rules_->in_corridor(r))
      m = std::fmin(m, (r - rules_->rules().port_position_m).norm() - rules_->rules().cone.range_m);
    return m;
  }

 private:
  //! The point of the chord a + s ab, s in [0, 1], closest to c (a sphere about c is cleared by
  //! the chord when that point is).
  static Eigen::Vector3d closest_on_chord(const Eigen::Vector3d& a, const Eigen::Vector3d& ab,
                                          const Eigen::Vector3d& c) noexcept {
    const double L2 = ab.squaredNorm();
    const double s = L2 > 0.0 ? std::fmin(1.0, std::fmax(0.0, (c - a).dot(ab) / L2)) : 0.0;
    return a + s * ab;
  }
  bool active() const noexcept {
    return rules_ != nullptr && rules_->enabled() && (rules_->num_zones() > 0 || ball_active());
  }
  //! The cone rule makes the ball of range_m about the port a keep-out zone outside the
  //! corridor (it is entered only through the mouth): a fallback must not cut across it either.
  bool ball_active() const noexcept {
    return rules_ != nullptr && rules_->enabled() && rules_->rules().cone.enabled;
  }
  double margin_m() const noexcept { return rules_->options().distance_margin_m; }
  const ApproachConstraints* rules_ = nullptr;
};

//! Obstacles and keep-out zones (file comment).
class ObstacleHazards {
 public:
  ObstacleHazards(const ObstacleField* obstacles, const ApproachConstraints* rules) noexcept
      : obstacles_(obstacles), keep_out_(rules) {}

  bool state_valid(const State& x) const noexcept { return obstacles_->state_valid(x) && keep_out_.state_valid(x); }
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    return obstacles_->edge_collision_free(from, to, dt_s) && keep_out_.edge_valid(from, to, dt_s);
  }
  bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    return obstacles_->edge_collision_free(from, u, to, dt_s) && keep_out_.edge_valid(from, to, dt_s);
  }
  //! The smaller of the obstacle clearance (the box's Euclidean distance) and the keep-out one, m.
  double min_clearance(const State& x) const noexcept {
    return std::fmin(obstacles_->min_clearance(x), keep_out_.min_clearance(x));
  }

 private:
  const ObstacleField* obstacles_;
  KeepOutHazard keep_out_;
};

//! Any checker, by reference, as its own hazard checker.
template <class C>
class CheckerHazards {
 public:
  explicit CheckerHazards(const C* c) noexcept : c_(c) {}
  bool state_valid(const State& x) const noexcept { return static_cast<bool>(c_->state_valid(x)); }
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    return sbmpo::detail::constraints::collision_free(*c_, from, to, dt_s);
  }
  bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    return sbmpo::detail::constraints::collision_free(*c_, from, u, to, dt_s);
  }
  const C& checker() const noexcept { return *c_; }

 private:
  const C* c_;
};

inline ObstacleHazards hazards_of(const sbmpo::AllOf<ObstacleField, ApproachConstraints>& c) noexcept {
  return ObstacleHazards(&c.get<0>(), &c.get<1>());
}
inline ObstacleHazards hazards_of(const ObstacleField& c) noexcept { return ObstacleHazards(&c, nullptr); }
template <class C>
CheckerHazards<C> hazards_of(const C& c) noexcept {
  return CheckerHazards<C>(&c);
}

//! The obstacles alone (no keep-out zone) of the CLI's environment; any other checker: its
//! hazards_of. What a committed final approach must not touch (guidance.hpp, arrival.hpp): a
//! centimetre outside the corridor in the last metre is inside the keep-out sphere, but the
//! target's body is the hazard there.
inline ObstacleHazards obstacle_hazards_of(const sbmpo::AllOf<ObstacleField, ApproachConstraints>& c) noexcept {
  return ObstacleHazards(&c.get<0>(), nullptr);
}
template <class C>
auto obstacle_hazards_of(const C& c) noexcept {
  return hazards_of(c);
}

//! The unit axis of the docking port (out of the port, T) when the checker has approach rules
//! with a port, else zero.
inline Eigen::Vector3d approach_axis_of(const sbmpo::AllOf<ObstacleField, ApproachConstraints>& c) noexcept {
  return c.get<1>().enabled() ? c.get<1>().rules().port_axis : Eigen::Vector3d::Zero();
}
inline Eigen::Vector3d approach_axis_of(const ApproachConstraints& c) noexcept {
  return c.enabled() ? c.rules().port_axis : Eigen::Vector3d::Zero();
}
template <class C>
Eigen::Vector3d approach_axis_of(const C&) noexcept {
  return Eigen::Vector3d::Zero();
}

//! The thrusters the checker's plume and closing-speed rules let fire at the pose of `x` and over the next
//! `lookahead_s` seconds of straight flight at its velocity (a command is held that long, and
//! the rule applies from the first instant inside the plume range): those whose exhaust keeps
//! the rule's angle (plus the planner's plume margin) from the direction to the port at both
//! ends, and, within the plume range (+1 m) when closing faster than half the closing-speed
//! floor or within 4 mm/s of the limit, none whose force pushes toward the port (the tracking
//! law cannot brake there, so every push would be kept: the final approach coasts in); every
//! one for a checker without the rules or out of range.
inline ThrustMask thrust_mask_of(const ApproachConstraints& a, const State& x, double lookahead_s = 0.0) noexcept {
  ThrustMask m;
  if (!a.enabled() || !a.rules().plume.enabled) return m;
  const Eigen::Vector3d r = x.segment<3>(kPos);
  const Eigen::Vector3d ahead = r + x.segment<3>(kVel) * std::fmax(lookahead_s, 0.0);
  const Eigen::Vector4d q = x.segment<4>(kQuat);
  // Within the plume range (and a metre), an estimate a few centimetres from the port may lie
  // on the wrong side of it: the exhaust must also keep the angle from the port's axis pointing
  // back at the port (-axis), where the chaser's real direction to the port is.
  const ApproachRules& ru = a.rules();
  const bool near_port = (r - ru.port_position_m).norm() <= ru.plume.range_m + 1.0 ||
                         (ahead - ru.port_position_m).norm() <= ru.plume.range_m + 1.0;
  const Eigen::Matrix3d R = rotation_matrix(Quat(q));
  const double keep = ru.plume.half_angle_rad + a.options().plume_margin_rad;
  // No push toward the port in the plume range once closing at half the closing-speed floor:
  // the final approach coasts in (the braking thrusters are off, so any push would be kept).
  const Eigen::Vector3d rel = ru.port_position_m - r;
  const Eigen::Vector3d to_port = rel.norm() > 1e-9 ? Eigen::Vector3d(rel.normalized()) : Eigen::Vector3d(-ru.port_axis);
  const double closing_mps = x.segment<3>(kVel).dot(to_port);
  const double floor_mps = ru.closing_speed.enabled ? ru.closing_speed.floor_mps : 0.0;
  const bool closing_near_limit = near_port && (closing_mps > 0.5 * floor_mps ||
                                                a.closing_speed_margin_mps(r, x.segment<3>(kVel)) < 0.004);
  for (int k = 0; k < 3; ++k)
    for (int sgn = 0; sgn < 2; ++sgn) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u[k] = sgn == 0 ? 1.0 : -1.0;  // any thrust above the firing threshold: its exhaust direction
      bool ok = a.plume_margin_rad(r, q, u) >= a.options().plume_margin_rad &&
                a.plume_margin_rad(ahead, q, u) >= a.options().plume_margin_rad;
      const Eigen::Vector3d exhaust = -(sgn == 0 ? 1.0 : -1.0) * R.col(k);
      if (ok && near_port) {
        const Eigen::Vector3d back = -ru.port_axis;
        ok = std::atan2(exhaust.cross(back).norm(), exhaust.dot(back)) >= keep;
      }
      // The closing-speed governor: no thruster whose force (against its exhaust) pushes toward
      // the port fires (above).
      if (ok && closing_near_limit && (-exhaust).dot(to_port) > 0.5) ok = false;
      m.allowed[k][sgn] = ok;
    }
  return m;
}
inline ThrustMask thrust_mask_of(const sbmpo::AllOf<ObstacleField, ApproachConstraints>& c, const State& x,
                                 double lookahead_s = 0.0) noexcept {
  return thrust_mask_of(c.get<1>(), x, lookahead_s);
}
template <class C>
ThrustMask thrust_mask_of(const C&, const State&, double = 0.0) noexcept {
  return ThrustMask{};
}

}  // namespace sbmpo::spacecraft
