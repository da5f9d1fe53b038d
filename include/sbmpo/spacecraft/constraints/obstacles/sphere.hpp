#pragma once
//! @file sphere.hpp
//! Sphere obstacle: a centre and a radius, in the target frame. `Sphere` is the Problem's value
//! type; `SphereGeometry` is its compiled form in an ObstacleField (the kind interface is
//! documented in obstacle_field.hpp). The clearance is exact: the Euclidean distance between
//! the chaser's box and the ball.

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/geometry.hpp"

namespace sbmpo::spacecraft::obstacles {

struct Sphere {
  static constexpr const char* kName = "sphere";  //!< as the YAML names the kind
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  //!< target frame
  double radius_m = 1.0;

  //! nullptr, or the name of the first unusable field (as the YAML names it).
  const char* validate() const noexcept {
    if (!center_m.allFinite()) return "center";
    if (!(radius_m > 0.0) || !std::isfinite(radius_m)) return "radius";
    return nullptr;
  }
};

class SphereGeometry {
 public:
  using Spec = Sphere;

  //! nullptr, or the offending field of `spec`.
  static const char* build(const Spec& spec, SphereGeometry& out) noexcept {
    if (const char* f = spec.validate()) return f;
    out.c_ = spec.center_m;
    out.r_ = spec.radius_m;
    return nullptr;
  }

  geometry::Ball bounding_sphere() const noexcept { return {c_, r_}; }
  geometry::Aabb bounds() const noexcept { return geometry::Aabb::of_ball({c_, r_}); }

  //! Exact distance between the box (half extents `half` at `pose`) and the sphere; negative
  //! when they overlap (see the certificate in geometry.hpp). One work unit.
  double clearance(const Eigen::Vector3d& half, const geometry::Pose& pose, double /*cap*/,
                   geometry::WorkMeter& work) const noexcept {
    work.spend(1);
    return geometry::box_sphere_distance(half, pose, c_, r_);
  }

  //! Signed distance from a target-frame point to the sphere (negative inside). One unit.
  double signed_distance(const Eigen::Vector3d& p_T, double /*cap*/,
                         geometry::WorkMeter& work) const noexcept {
    work.spend(1);
    return (p_T - c_).norm() - r_;
  }

  std::size_t memory_bytes() const noexcept { return sizeof(*this); }

 private:
  Eigen::Vector3d c_ = Eigen::Vector3d::Zero();
  double r_ = 1.0;
};

}  // namespace sbmpo::spacecraft::obstacles
