#pragma once
//! @file triangle_mesh.hpp
//! An indexed triangle soup, the in-memory form of a mesh obstacle. Loading one from a file is
//! the I/O layer's job (io/mesh_io.hpp); the obstacle checks need only this type.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

//! An indexed triangle soup in the mesh's own frame and units.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;                ///< vertex positions
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into `vertices`
};

}  // namespace sbmpo::spacecraft
