#pragma once
//! @file cylinder.hpp
//! Cylinder obstacle: the axis is the obstacle's local z axis and the centre is the middle of
//! the axis; the attitude is obstacle to target frame (scalar-first unit quaternion).
//! `Cylinder` is the Problem's value type; `CylinderGeometry` its compiled form (kind
//! interface: obstacle_field.hpp).
//!
//! Clearance to the chaser's box: GJK (gjk.hpp) on the two support functions, with the proven
//! lower bound it keeps at every iteration (at most 64 iterations; its result is a valid
//! certificate even when the cap stops it early). Cheap bounds from the box's centre and from
//! the cylinder's axis settle the far poses first. No FCL, no allocation.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/gjk.hpp"

namespace sbmpo::spacecraft::obstacles {

struct Cylinder {
  static constexpr const char* kName = "cylinder";
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();            //!< target frame
  double radius_m = 1.0;
  double length_m = 1.0;                                         //!< along the local z axis
  Eigen::Vector4d attitude = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  //!< (w,x,y,z), obstacle to T

  const char* validate() const noexcept {
    if (!center_m.allFinite()) return "center";
    if (!(radius_m > 0.0) || !std::isfinite(radius_m)) return "radius";
    if (!(length_m > 0.0) || !std::isfinite(length_m)) return "length";
    if (!attitude.allFinite() || std::fabs(attitude.norm() - 1.0) > 1e-6) return "attitude";
    return nullptr;
  }
};

class CylinderGeometry {
 public:
  using Spec = Cylinder;

  static const char* build(const Spec& spec, CylinderGeometry& out) noexcept {
    if (const char* f = spec.validate()) return f;
    Eigen::Quaterniond q;
    if (!geometry::unit_quaternion(spec.attitude, q)) return "attitude";
    out.pose_.p = spec.center_m;
    out.pose_.R = q.toRotationMatrix();
    out.r_ = spec.radius_m;
    out.hl_ = 0.5 * spec.length_m;
    return nullptr;
  }

  geometry::Ball bounding_sphere() const noexcept { return {pose_.p, std::hypot(r_, hl_)}; }
  //! Exact AABB of the capped cylinder: the caps' discs plus the axis.
  geometry::Aabb bounds() const noexcept {
    const Eigen::Vector3d a = pose_.R.col(2);
    Eigen::Vector3d e;
    for (int i = 0; i < 3; ++i) e[i] = hl_ * std::fabs(a[i]) + r_ * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
    return {pose_.p - e, pose_.p + e};
  }

  //! Certificate of the distance between the chaser box (half extents `half` at `pose`) and
  //! the cylinder (geometry.hpp).
  double clearance(const Eigen::Vector3d& half, const geometry::Pose& pose, double cap,
                   geometry::WorkMeter& work) const noexcept {
    work.spend(1);
    const Eigen::Vector3d c = pose_.to_local(pose.p);  // chaser centre, cylinder frame
    const Eigen::Matrix3d R = pose_.R.transpose() * pose.R;
    const double centre = geometry::point_cylinder_signed_distance(c, r_, hl_) - half.norm();
    if (centre >= cap) return centre;
    // Along the axis: the box's extent on z against the caps.
    const double ext_z = R.row(2).cwiseAbs().dot(half);
    const double axial = std::fabs(c.z()) - hl_ - ext_z;
    if (axial >= cap) return axial;
    const geometry::BoxSupport chaser{half, c, R};
    const geometry::CylinderSupport self{r_, hl_};
    const geometry::GjkResult g = geometry::gjk_distance(chaser, self, c, cap, work);
    if (g.contact) return geometry::kContact;
    const double lb = std::max({centre, axial, g.lower});
    return lb > 0.0 ? lb : std::min(lb, geometry::kContact);
  }

  //! Exact signed distance from a target-frame point (negative inside). One unit.
  double signed_distance(const Eigen::Vector3d& p_T, double /*cap*/,
                         geometry::WorkMeter& work) const noexcept {
    work.spend(1);
    return geometry::point_cylinder_signed_distance(pose_.to_local(p_T), r_, hl_);
  }

  std::size_t memory_bytes() const noexcept { return sizeof(*this); }

  const geometry::Pose& pose() const noexcept { return pose_; }
  double radius() const noexcept { return r_; }
  double half_length() const noexcept { return hl_; }

 private:
  geometry::Pose pose_;
  double r_ = 1.0;
  double hl_ = 0.5;
};

}  // namespace sbmpo::spacecraft::obstacles
