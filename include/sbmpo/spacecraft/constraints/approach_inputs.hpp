#pragma once
//! @file approach_inputs.hpp
//! Approach inputs that cannot work, refused before any search (issue 22, item 5). Each check
//! names the key to fix; the CLI turns the error into a one-line message and exit 2. Load time
//! only (it builds an obstacle field and allocates); not for the flight path.
//!
//! Refused, in this order (p the port, a its unit axis, g the goal):
//!  - approach.port.position: p inside (or on the surface of) an obstacle flagged `target: true`
//!    (the port is where the chaser's centre is at contact, outside the body);
//!  - approach.port.axis: the ray p + s a, 0 < s <= L (L = cone.range_m, or 1 m without a cone),
//!    enters an obstacle flagged `target: true`: the axis points into the target's body;
//!  - goal.position: g farther than goal.tolerance.position from p (a docking goal is the port);
//!  - goal.velocity: the contact closing speed -v_g·a exceeds the closing-speed limit at the
//!    goal, max(floor_mps, per_m |g - p|): the goal itself breaks the rule (the planner would
//!    search its whole budget for an arrival that keeps it).
//! An obstacle that is not flagged but contains the port point (the usual slip: the target's
//! body without the flag) is refused at approach.port.position with a hint at `target: true`.
//! The points are tested with a 1 mm chaser (the body geometry itself, not the chaser's box).

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <string>

#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::spacecraft {

namespace detail::approach_inputs {
inline std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace detail::approach_inputs

//! ProblemError{} (empty) when the approach inputs are coherent, else the key and what is wrong.
inline ProblemError check_approach_inputs(const Problem& problem) {
  using detail::approach_inputs::fmt;
  const ApproachRules& a = problem.approach;
  if (!a.enabled) return {};
  const Eigen::Vector3d p = a.port_position_m, axis = a.port_axis;
  // Point containment: the field of the problem's obstacles with a 1 mm chaser and no clearance.
  ObstacleField field;
  if (!problem.obstacles.empty()) {
    Problem probe = problem;
    probe.spacecraft.size_m = Eigen::Vector3d::Constant(1e-3);
    probe.planner.clearance_m = 0.0;
    probe.planner.imminent_collision = false;
    if (make_obstacle_field(probe, field)) field = ObstacleField{};  // reported by the caller's own checks
  }
  State x = State::Zero();
  x[kQuat] = 1.0;
  const auto clearance_at = [&](const Eigen::Vector3d& r, std::size_t i) {
    x.segment<3>(kPos) = r;
    return field.clearance(x, i);
  };
  const auto name = [&](std::size_t i) {
    return "obstacles[" + std::to_string(i) + "]." + problem.obstacles[i].kind_name();
  };
  for (std::size_t i = 0; i < field.num_obstacles(); ++i) {
    if (!(clearance_at(p, i) <= 0.0)) continue;
    if (problem.obstacles[i].target_body)
      return {"approach.port.position",
              "the port is inside the target's body (" + name(i) +
                  "): put it outside the body, where the chaser's centre is at contact"};
    return {"approach.port.position",
            "the port is inside " + name(i) + ": if that is the target's body the chaser docks to, flag it `target: true`"};
  }
  const double L = a.cone.enabled ? a.cone.range_m : 1.0;
  const int steps = static_cast<int>(std::fmin(4096.0, std::ceil(L / 0.01)));
  for (std::size_t i = 0; i < field.num_obstacles(); ++i) {
    if (!problem.obstacles[i].target_body) continue;
    for (int k = 1; k <= steps; ++k) {
      const double s = L * k / steps;
      if (clearance_at(p + s * axis, i) <= 0.0)
        return {"approach.port.axis", "the axis points into the target's body (" + name(i) + ", " + fmt(s) +
                                          " m from the port along it): it must point out of the port, away from the body"};
    }
  }
  const GoalRegion& g = problem.goal;
  const double off = (g.position_m - p).norm();
  if (off > g.tolerance.position_m)
    return {"goal.position", "the goal is " + fmt(off) + " m from approach.port.position (tolerance.position " +
                                 fmt(g.tolerance.position_m) + " m): a docking goal is the port"};
  if (a.closing_speed.enabled) {
    const double s = -g.velocity_mps.dot(axis);
    const double limit = a.closing_speed.limit_mps(off);
    if (s > limit)
      return {"goal.velocity", "the contact closing speed " + fmt(s) + " m/s along the port axis exceeds the " +
                                   "closing-speed limit at the port (approach.closing_speed.floor_mps, " + fmt(limit) +
                                   " m/s): the goal itself breaks the rule"};
  }
  return {};
}

}  // namespace sbmpo::spacecraft
