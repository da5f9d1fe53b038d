#pragma once
//! @file mesh.hpp
//! Triangle-mesh obstacle: a triangle soup in its own frame and units, scaled uniformly, then
//! placed at `position_m` with `attitude` (obstacle to target frame). The triangles are held in
//! memory (io/mesh_io.hpp loads STL and OBJ files into them); `file` only names where they came
//! from, for messages and summaries.

#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "sbmpo/io/mesh_io.hpp"

namespace sbmpo::spacecraft::obstacles {

struct Mesh {
  static constexpr const char* kName = "mesh";
  std::string file;                                    //!< source file, as given
  std::shared_ptr<const TriangleMesh> triangles;       //!< the loaded triangles (mesh frame)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();            //!< mesh origin, target frame
  Eigen::Vector4d attitude = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  //!< (w,x,y,z), mesh to T
  double scale = 1.0;                                  //!< applied before the pose

  const char* validate() const noexcept {
    if (!triangles || triangles->triangles.empty()) return "file";
    if (!position_m.allFinite()) return "position";
    if (!attitude.allFinite() || std::fabs(attitude.norm() - 1.0) > 1e-6) return "attitude";
    if (!(scale > 0.0) || !std::isfinite(scale)) return "scale";
    return nullptr;
  }
};

}  // namespace sbmpo::spacecraft::obstacles
