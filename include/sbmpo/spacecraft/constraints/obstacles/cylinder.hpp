#pragma once
//! @file cylinder.hpp
//! Cylinder obstacle: the axis is the obstacle's local z axis and the centre is the middle of
//! the axis; the attitude is obstacle to target frame (scalar-first unit quaternion).

#include <cmath>

#include <Eigen/Core>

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

}  // namespace sbmpo::spacecraft::obstacles
