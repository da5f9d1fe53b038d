#pragma once
//! @file approach_capture.hpp
//! The docking mechanism's capture envelope (approach.capture, issue 20 item 3): whether a state
//! at contact is captured. With p the port, a its unit axis, g the goal (docking) attitude:
//!  - axial: |(r - p)·a| <= axial_m (the goal's position tolerance: the chaser has reached the
//!    port's plane);
//!  - lateral: |(r - p) - ((r - p)·a) a| <= lateral_m (offset of the centre from the port axis);
//!  - attitude: the rotation angle between q and g <= angle_deg (q ~ -q);
//!  - closing speed: -v·a in [closing_speed_min_mps, closing_speed_max_mps].
//! The closed loop (closed_loop.hpp) judges a run's end by it instead of the goal tolerance when
//! the problem has a capture block. Eigen only, noexcept, no allocation.

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/approach.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! A state's errors against the envelope (approach_capture.hpp), SI.
struct CaptureErrors {
  double axial_m = 0.0;
  double lateral_m = 0.0;
  double angle_rad = 0.0;
  double closing_speed_mps = 0.0;
};

struct CaptureRegion {
  bool enabled = false;
  Eigen::Vector3d port_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double axial_m = 0.1;
  CaptureEnvelope envelope{};

  CaptureErrors errors(const State& x) const noexcept {
    CaptureErrors e;
    const Eigen::Vector3d rel = x.segment<3>(kPos) - port_m;
    const double along = rel.dot(axis);
    e.axial_m = std::fabs(along);
    e.lateral_m = (rel - along * axis).norm();
    const Eigen::Vector4d q = x.segment<4>(kQuat);
    const double d = std::fabs(q.dot(envelope.attitude)) / (q.norm() * envelope.attitude.norm());
    e.angle_rad = 2.0 * std::acos(std::fmin(1.0, d));
    e.closing_speed_mps = -x.segment<3>(kVel).dot(axis);
    return e;
  }
  bool contains(const State& x) const noexcept {
    if (!enabled || !x.allFinite()) return false;
    const CaptureErrors e = errors(x);
    return e.axial_m <= axial_m && e.lateral_m <= envelope.lateral_m && e.angle_rad <= envelope.angle_rad &&
           e.closing_speed_mps >= envelope.closing_speed_min_mps && e.closing_speed_mps <= envelope.closing_speed_max_mps;
  }
};

//! The capture region of a set of rules (off without a capture block); `axial_m` the goal's
//! position tolerance, `docking_attitude` the goal's attitude.
inline CaptureRegion make_capture_region(const ApproachRules& rules, double axial_m,
                                         const Eigen::Vector4d& docking_attitude) noexcept {
  CaptureRegion c;
  if (!rules.enabled || !rules.capture.enabled) return c;
  c.enabled = true;
  c.port_m = rules.port_position_m;
  c.axis = rules.port_axis;
  c.axial_m = axial_m;
  c.envelope = rules.capture;
  c.envelope.attitude = docking_attitude;
  return c;
}

}  // namespace sbmpo::spacecraft
