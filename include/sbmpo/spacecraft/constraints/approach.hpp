#pragma once
//! @file approach.hpp
//! The docking-approach rules of a Problem: a port on the target with the axis the chaser must
//! arrive along, and the rules flown around it. Every rule is optional. Definitions (the
//! independent checker, scripts/verify/, uses exactly these), with p the port, a the unit axis
//! (pointing out of the port) and range rho = |r - p| for the chaser's centre r:
//!  - corridor: the positions with rho <= cone.range_m and angle(r - p, a) <= cone.half_angle;
//!  - cone rule: every position with rho <= cone.range_m is in the corridor (so the corridor is
//!    entered only through its mouth);
//!  - closing speed s = -v·(r - p)/rho <= max(floor_mps, per_s * rho) everywhere;
//!  - keep-out sphere: |r - center| >= radius_m everywhere outside the corridor;
//!  - plume: within plume.range_m of the port, the exhaust of every firing thruster (u_k > 0
//!    exhausts along -e_k of the body, u_k < 0 along +e_k) makes an angle >= half_angle with the
//!    direction from the chaser to the port;
//!  - passive safety: from every waypoint outside the corridor, free drift (no thrust, no
//!    torque) under the problem's dynamics stays out of the keep-out sphere for horizon_s.

#include <cmath>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

struct ApproachRules {
  bool enabled = false;  //!< false: no port and no rule (the paper's problem)
  Eigen::Vector3d port_position_m = Eigen::Vector3d::Zero();  //!< target frame
  Eigen::Vector3d port_axis = Eigen::Vector3d::UnitX();       //!< unit, out of the port, T

  struct Cone {
    bool enabled = false;
    double half_angle_rad = 0.0;
    double range_m = 0.0;
  } cone;
  struct ClosingSpeed {
    bool enabled = false;
    double per_s = 0.0;      //!< the YAML's per_m: allowed closing speed per metre of range, 1/s
    double floor_mps = 0.0;  //!< allowed closing speed at any range, m/s
    double limit_mps(double range_m) const noexcept { return std::fmax(floor_mps, per_s * range_m); }
  } closing_speed;
  struct KeepOutSphere {
    bool enabled = false;
    Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
    double radius_m = 0.0;
  } keep_out;
  struct Plume {
    bool enabled = false;
    double range_m = 0.0;
    double half_angle_rad = 0.0;
  } plume;
  struct PassiveSafety {
    bool enabled = false;
    double horizon_s = 0.0;
  } passive_safety;

  //! nullptr, or the first unusable field, named as the YAML names it under `approach`.
  const char* validate() const noexcept {
    if (!enabled) return nullptr;
    if (!port_position_m.allFinite()) return "port.position";
    if (!port_axis.allFinite() || std::fabs(port_axis.norm() - 1.0) > 1e-9) return "port.axis";
    constexpr double kPi = 3.14159265358979323846;
    if (cone.enabled) {
      if (!(cone.half_angle_rad > 0.0) || !(cone.half_angle_rad < 0.5 * kPi))
        return "cone.half_angle_deg";
      if (!(cone.range_m > 0.0) || !std::isfinite(cone.range_m)) return "cone.range_m";
    }
    if (closing_speed.enabled) {
      if (!(closing_speed.per_s >= 0.0) || !std::isfinite(closing_speed.per_s))
        return "closing_speed.per_m";
      if (!(closing_speed.floor_mps > 0.0) || !std::isfinite(closing_speed.floor_mps))
        return "closing_speed.floor_mps";
    }
    if (keep_out.enabled) {
      if (!keep_out.center_m.allFinite()) return "keep_out_sphere.center";
      if (!(keep_out.radius_m > 0.0) || !std::isfinite(keep_out.radius_m))
        return "keep_out_sphere.radius_m";
    }
    if (plume.enabled) {
      if (!(plume.range_m > 0.0) || !std::isfinite(plume.range_m)) return "plume.range_m";
      if (!(plume.half_angle_rad >= 0.0) || !(plume.half_angle_rad < kPi))
        return "plume.half_angle_deg";
    }
    if (passive_safety.enabled) {
      if (!(passive_safety.horizon_s > 0.0) || !std::isfinite(passive_safety.horizon_s))
        return "passive_safety.horizon_s";
      if (!keep_out.enabled) return "passive_safety";  // needs the keep-out sphere
    }
    return nullptr;
  }
};

}  // namespace sbmpo::spacecraft
