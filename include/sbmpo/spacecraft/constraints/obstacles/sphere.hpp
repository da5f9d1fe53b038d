#pragma once
//! @file sphere.hpp
//! Sphere obstacle: a centre and a radius, in the target frame.

#include <cmath>

#include <Eigen/Core>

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

}  // namespace sbmpo::spacecraft::obstacles
