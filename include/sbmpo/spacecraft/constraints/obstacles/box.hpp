#pragma once
//! @file box.hpp
//! Box obstacle: a centre, edge lengths along its own axes, and its attitude, obstacle to
//! target frame (scalar-first unit quaternion). `Box` is the Problem's value type;
//! `BoxGeometry` its compiled form (kind interface: obstacle_field.hpp).
//!
//! Clearance to the chaser's box: the separating-axis test over the 15 candidate axes decides
//! overlap exactly and its largest gap bounds the distance from below; when that bound is
//! positive but below what the caller needs, GJK (gjk.hpp) refines it to the Euclidean
//! distance (to 1e-7 m + 1e-6 of it, from below). No FCL, no allocation.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/gjk.hpp"

namespace sbmpo::spacecraft::obstacles {

struct Box {
  static constexpr const char* kName = "box";
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();            //!< target frame
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();              //!< edge lengths, obstacle axes
  Eigen::Vector4d attitude = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  //!< (w,x,y,z), obstacle to T

  const char* validate() const noexcept {
    if (!center_m.allFinite()) return "center";
    if (!size_m.allFinite() || !(size_m.minCoeff() > 0.0)) return "size";
    if (!attitude.allFinite() || std::fabs(attitude.norm() - 1.0) > 1e-6) return "attitude";
    return nullptr;
  }
};

class BoxGeometry {
 public:
  using Spec = Box;

  static const char* build(const Spec& spec, BoxGeometry& out) noexcept {
    if (const char* f = spec.validate()) return f;
    Eigen::Quaterniond q;
    if (!geometry::unit_quaternion(spec.attitude, q)) return "attitude";
    out.pose_.p = spec.center_m;
    out.pose_.R = q.toRotationMatrix();
    out.h_ = 0.5 * spec.size_m;
    return nullptr;
  }

  geometry::Ball bounding_sphere() const noexcept { return {pose_.p, h_.norm()}; }
  geometry::Aabb bounds() const noexcept {
    const Eigen::Vector3d e = pose_.R.cwiseAbs() * h_;
    return {pose_.p - e, pose_.p + e};
  }

  //! Certificate of the distance between the chaser box (half extents `half` at `pose`) and
  //! this box: exact overlap decision, a lower bound refined by GJK when below `cap`.
  double clearance(const Eigen::Vector3d& half, const geometry::Pose& pose, double cap,
                   geometry::WorkMeter& work) const noexcept {
    // Every point of the chaser lies within its half diagonal of its centre.
    work.spend(1);
    const double rho = half.norm();
    const double centre = geometry::point_box_signed_distance(pose_.to_local(pose.p), h_) - rho;
    if (centre >= cap) return centre;
    work.spend(1);
    const double sat = geometry::box_box_sat_gap(half, pose, h_, pose_);
    if (!(sat > 0.0)) return std::min(sat, geometry::kContact);
    if (sat >= cap) return sat;
    // GJK in this box's frame: the chaser box relative to it, this box at the origin.
    const geometry::BoxSupport chaser{half, pose_.to_local(pose.p), pose_.R.transpose() * pose.R};
    const geometry::BoxSupport self{h_, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
    const geometry::GjkResult g = geometry::gjk_distance(chaser, self, chaser.c, cap, work);
    return std::max(sat, g.lower);
  }

  //! Exact signed distance from a target-frame point (negative inside). One unit.
  double signed_distance(const Eigen::Vector3d& p_T, double /*cap*/,
                         geometry::WorkMeter& work) const noexcept {
    work.spend(1);
    return geometry::point_box_signed_distance(pose_.to_local(p_T), h_);
  }

  std::size_t memory_bytes() const noexcept { return sizeof(*this); }

  const geometry::Pose& pose() const noexcept { return pose_; }
  const Eigen::Vector3d& half_extents() const noexcept { return h_; }

 private:
  geometry::Pose pose_;
  Eigen::Vector3d h_ = Eigen::Vector3d::Constant(0.5);
};

}  // namespace sbmpo::spacecraft::obstacles
