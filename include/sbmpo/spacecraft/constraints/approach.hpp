#pragma once
//! @file approach.hpp
//! The docking-approach rules of a Problem: a port on the target with the axis the chaser must
//! arrive along, and the rules flown around it. Every rule is optional. Definitions (the
//! independent checker, scripts/verify/, uses exactly these), with p the port, a the unit axis
//! (pointing out of the port), range rho = |r - p| for the chaser's centre r, and the cone's
//! apex c = p - apex_offset_m a (at the port when the offset is 0; behind it otherwise, so that
//! the corridor keeps a width of apex_offset_m tan(half_angle) at the port):
//!  - corridor: the positions with rho <= cone.range_m and angle(r - c, a) <= cone.half_angle
//!    (r = c counts as inside);
//!  - cone rule: every position with rho <= cone.range_m is in the corridor (so the corridor is
//!    entered only through its mouth); tightened rules also ask angle <= half_angle out to
//!    range_m + cone.lead_in_m (a planning headroom, below);
//!  - closing speed s = -v·(r - p)/rho <= max(floor_mps, per_s * rho) everywhere;
//!  - keep-out zones (keep_out_sphere, keep_out_ellipsoid and the list keep_out): every
//!    position outside the corridor is outside every zone; a zone's margin is the Euclidean
//!    distance from r to its surface (negative inside), for an ellipsoid computed exactly
//!    (approach_geometry.hpp);
//!  - plume: within plume.range_m of the port, the exhaust of every firing thruster (u_k > 0
//!    exhausts along -e_k of the body, u_k < 0 along +e_k) makes an angle >= half_angle with the
//!    direction from the chaser to the port;
//!  - passive safety: from every waypoint outside the corridor, and for every velocity error of
//!    norm <= velocity_error_mps added to it, free drift (no thrust, no torque) under the
//!    problem's dynamics stays out of every keep-out zone for horizon_s (approach_drift.hpp);
//!  - capture (closed loop only): at the run's end the centre is within the goal's position
//!    tolerance of the port's plane, within lateral_m of the port axis, the attitude within
//!    angle_deg of the goal's and the closing speed -v·a in [closing_speed_min_mps,
//!    closing_speed_max_mps] (approach_capture.hpp).

#include <cmath>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

//! Capacities of the fixed-size rule lists (the rules are copied into checkers and connectors:
//! no heap).
inline constexpr int kMaxKeepOutZones = 8;

//! One keep-out zone: a sphere (semi-axes all radius) or an ellipsoid with semi-axes along the
//! columns of `axes` (orthonormal, zone to target frame; identity: the target frame's axes).
struct KeepOutZone {
  enum class Kind { Sphere, Ellipsoid } kind = Kind::Sphere;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d semi_axes_m = Eigen::Vector3d::Ones();  //!< sphere: radius, radius, radius
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();     //!< columns: the semi-axes' directions, T

  static KeepOutZone sphere(const Eigen::Vector3d& c, double radius_m) noexcept {
    KeepOutZone z;
    z.center_m = c;
    z.semi_axes_m = Eigen::Vector3d::Constant(radius_m);
    return z;
  }
  static KeepOutZone ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& semi_axes,
                               const Eigen::Matrix3d& ax = Eigen::Matrix3d::Identity()) noexcept {
    KeepOutZone z;
    z.kind = Kind::Ellipsoid;
    z.center_m = c;
    z.semi_axes_m = semi_axes;
    z.axes = ax;
    return z;
  }
  //! nullptr or the unusable field ("center", "semi_axes_m", "axes"; a sphere's "radius_m").
  const char* validate() const noexcept {
    if (!center_m.allFinite()) return "center";
    if (!semi_axes_m.allFinite() || !(semi_axes_m.minCoeff() > 0.0))
      return kind == Kind::Sphere ? "radius_m" : "semi_axes_m";
    if (!axes.allFinite() || !(axes.transpose() * axes - Eigen::Matrix3d::Identity()).isZero(1e-6)) return "axes";
    return nullptr;
  }
};

struct KeepOutZoneList {
  int count = 0;
  KeepOutZone zone[kMaxKeepOutZones];
  bool push(const KeepOutZone& z) noexcept {
    if (count >= kMaxKeepOutZones) return false;
    zone[count++] = z;
    return true;
  }
};

//! The docking mechanism's capture envelope at contact (approach.hpp comment).
struct CaptureEnvelope {
  bool enabled = false;
  double lateral_m = 0.0;               //!< largest offset of the centre from the port axis, m
  double angle_rad = 0.0;               //!< largest attitude misalignment, rad (YAML angle_deg)
  double closing_speed_min_mps = 0.0;   //!< least closing speed along -axis at contact, m/s
  double closing_speed_max_mps = 0.0;   //!< largest, m/s
  Eigen::Vector4d attitude = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  //!< docking attitude (the goal's), body to T
};

struct ApproachRules {
  bool enabled = false;  //!< false: no port and no rule (the paper's problem)
  Eigen::Vector3d port_position_m = Eigen::Vector3d::Zero();  //!< target frame
  Eigen::Vector3d port_axis = Eigen::Vector3d::UnitX();       //!< unit, out of the port, T

  struct Cone {
    bool enabled = false;
    double half_angle_rad = 0.0;
    double range_m = 0.0;
    double apex_offset_m = 0.0;  //!< the apex lies this far behind the port (along -axis), m
    //! Planning headroom (tightened(); 0 for the rules as written, not a YAML key): within
    //! range_m + lead_in_m of the port the chaser must be within the half angle, while the
    //! corridor (and what it exempts) ends at range_m. A path outside the corridor then keeps
    //! lead_in_m from the real rule's ball, and the cone is entered along its axis from farther out.
    double lead_in_m = 0.0;
    double rule_range_m() const noexcept { return range_m + lead_in_m; }  //!< where the angle rule applies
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
    double velocity_error_mps = 0.0;  //!< radius of the ball of velocity errors drifted from, m/s
  } passive_safety;
  //! The keep-out list (`keep_out`, and the `keep_out_ellipsoid` shorthand), beside the
  //! `keep_out_sphere` shorthand above (zones() lists them all, the sphere first).
  KeepOutZoneList keep_out_zones;
  CaptureEnvelope capture;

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
      if (!(cone.lead_in_m >= 0.0) || !std::isfinite(cone.lead_in_m)) return "cone.lead_in_m";
      if (!(cone.apex_offset_m >= 0.0) || !std::isfinite(cone.apex_offset_m)) return "cone.apex_offset_m";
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
      if (!(passive_safety.velocity_error_mps >= 0.0) || !(passive_safety.velocity_error_mps <= 1.0))
        return "passive_safety.velocity_error_mps";
      if (!keep_out.enabled && keep_out_zones.count == 0) return "passive_safety";  // needs a zone
    }
    if (keep_out_zones.count < 0 || keep_out_zones.count > kMaxKeepOutZones) return "keep_out";
    for (int i = 0; i < keep_out_zones.count; ++i)
      if (keep_out_zones.zone[i].validate() != nullptr) return "keep_out";
    if (capture.enabled) {
      if (!(capture.lateral_m > 0.0) || !std::isfinite(capture.lateral_m)) return "capture.lateral_m";
      if (!(capture.angle_rad > 0.0) || !(capture.angle_rad <= kPi)) return "capture.angle_deg";
      if (!(capture.closing_speed_min_mps >= 0.0) || !std::isfinite(capture.closing_speed_min_mps))
        return "capture.closing_speed_min_mps";
      if (!(capture.closing_speed_max_mps > capture.closing_speed_min_mps) ||
          !std::isfinite(capture.closing_speed_max_mps))
        return "capture.closing_speed_max_mps";
      if (!capture.attitude.allFinite() || std::fabs(capture.attitude.norm() - 1.0) > 1e-6) return "capture.attitude";
    }
    return nullptr;
  }

  //! Every keep-out zone: the keep_out_sphere shorthand first (when on), then the list.
  //! Returns how many were written to `out` (at most kMaxKeepOutZones + 1).
  int zones(KeepOutZone* out) const noexcept {
    int k = 0;
    if (keep_out.enabled) out[k++] = KeepOutZone::sphere(keep_out.center_m, keep_out.radius_m);
    for (int i = 0; i < keep_out_zones.count && i < kMaxKeepOutZones; ++i) out[k++] = keep_out_zones.zone[i];
    return k;
  }
  bool any_zone() const noexcept { return keep_out.enabled || keep_out_zones.count > 0; }
  //! The cone's apex (target frame).
  Eigen::Vector3d cone_apex_m() const noexcept { return port_position_m - port_axis * cone.apex_offset_m; }
};

//! Room for ApproachRules::zones().
inline constexpr int kMaxZonesTotal = kMaxKeepOutZones + 1;

//! The rules tightened by the fraction f in [0, 0.5] (clamped), for the plans a closed loop
//! flies (they aim inside every limit so that the tracking errors stay within the real rules):
//! the cone's half angle x (1 - f), the closing-speed gain and floor x (1 - f) (the floor kept
//! at least `min_floor_mps`, the goal's closing speed, so the goal stays reachable), the cone's
//! lead-in f range_m (the angle rule out to (1 + f) range_m, the corridor unchanged: a path
//! outside it keeps f range_m from the real rule's ball), every keep-out zone's semi-axes
//! x (1 + f), the plume half angle + f (90 deg - half angle). The port, the apex, the corridor's
//! range, the horizons and the capture envelope are unchanged.
inline ApproachRules tightened(const ApproachRules& in, double f, double min_floor_mps = 0.0) noexcept {
  ApproachRules a = in;
  if (!(f > 0.0)) return a;
  f = f > 0.5 ? 0.5 : f;
  a.cone.half_angle_rad *= 1.0 - f;
  a.cone.lead_in_m = in.cone.lead_in_m + f * in.cone.range_m;
  a.closing_speed.per_s *= 1.0 - f;
  a.closing_speed.floor_mps = std::fmax(a.closing_speed.floor_mps * (1.0 - f),
                                        std::fmin(min_floor_mps, a.closing_speed.floor_mps));
  a.keep_out.radius_m *= 1.0 + f;
  for (int i = 0; i < a.keep_out_zones.count; ++i) a.keep_out_zones.zone[i].semi_axes_m *= 1.0 + f;
  constexpr double kHalfPi = 1.57079632679489661923;
  if (a.plume.half_angle_rad < kHalfPi) a.plume.half_angle_rad += f * (kHalfPi - a.plume.half_angle_rad);
  return a;
}

}  // namespace sbmpo::spacecraft
