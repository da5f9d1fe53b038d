#pragma once
//! @file box.hpp
//! Box obstacle: a centre, edge lengths along its own axes, and its attitude, obstacle to
//! target frame (scalar-first unit quaternion).

#include <cmath>

#include <Eigen/Core>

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

}  // namespace sbmpo::spacecraft::obstacles
