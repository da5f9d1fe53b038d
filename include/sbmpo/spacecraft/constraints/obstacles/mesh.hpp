#pragma once
//! @file mesh.hpp
//! Triangle-mesh obstacle: a triangle soup in its own frame and units, scaled uniformly, then
//! placed at `position_m` with `attitude` (obstacle to target frame). `Mesh` is the Problem's
//! value type: the triangles are held in memory (io/mesh_io.hpp loads STL and OBJ files into
//! them); `file` only names where they came from, for messages and summaries. `MeshGeometry` is
//! its compiled form in an ObstacleField (kind interface: obstacle_field.hpp).
//!
//! ### Geometry
//! Built once (configure time, allocates): the scaled triangles, stored vertex by vertex for
//! locality, and a static AABB tree over them (aabb_tree.hpp). Queries allocate nothing:
//!  - clearance to the chaser's box: branch and bound over the tree, nearest nodes first, each
//!    node bounded from below by the gap between its box and the chaser's box's AABB and by its
//!    distance to the chaser's centre minus the half diagonal; at the leaves the box-triangle
//!    separating-axis test (13 axes) decides overlap exactly and bounds the distance, refined by
//!    GJK when needed. The search stops at the caller's cap: values above it are not needed.
//!  - point distance (eq. 10): the same tree with point-box bounds and exact point-triangle
//!    distances.
//! A mesh is a surface: a box lying entirely inside a closed mesh does not touch it and is not
//! reported. Edges are swept continuously, so a path can never cross the surface undetected;
//! only a start state already inside goes unnoticed.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/aabb_tree.hpp"
#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/gjk.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/triangle_mesh.hpp"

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

class MeshGeometry {
 public:
  using Spec = Mesh;

  //! One triangle, its vertices in the obstacle frame (scaled).
  struct Triangle {
    Eigen::Vector3d v[3];
  };

  //! Allocates (the triangles and the tree). nullptr, or the offending field: "file" for an
  //! empty mesh, an index out of range or a non-finite vertex.
  static const char* build(const Spec& spec, MeshGeometry& out) {
    if (const char* f = spec.validate()) return f;
    Eigen::Quaterniond q;
    if (!geometry::unit_quaternion(spec.attitude, q)) return "attitude";
    const TriangleMesh& m = *spec.triangles;
    out.tris_.clear();
    out.tris_.reserve(m.triangles.size());
    std::vector<geometry::Aabb> boxes;
    boxes.reserve(m.triangles.size());
    out.local_ = geometry::Aabb{};
    for (const auto& t : m.triangles) {
      Triangle tri;
      geometry::Aabb b;
      for (std::size_t k = 0; k < 3; ++k) {
        if (t[k] >= m.vertices.size()) return "file";
        tri.v[k] = spec.scale * m.vertices[t[k]];
        if (!tri.v[k].allFinite()) return "file";
        b.grow(tri.v[k]);
      }
      out.tris_.push_back(tri);
      boxes.push_back(b);
      out.local_.grow(b);
    }
    out.tree_.build(boxes);
    out.pose_.p = spec.position_m;
    out.pose_.R = q.toRotationMatrix();
    const Eigen::Vector3d lc = out.local_.center();
    double r = 0.0;
    for (const Triangle& tri : out.tris_)
      for (const Eigen::Vector3d& v : tri.v) r = std::max(r, (v - lc).norm());
    out.ball_ = {out.pose_.p + out.pose_.R * lc, r};
    return nullptr;
  }

  geometry::Ball bounding_sphere() const noexcept { return ball_; }
  geometry::Aabb bounds() const noexcept {
    const Eigen::Vector3d c = pose_.p + pose_.R * local_.center();
    const Eigen::Vector3d e = pose_.R.cwiseAbs() * local_.half();
    return {c - e, c + e};
  }

  //! Certificate of the distance between the chaser box (half extents `half` at `pose`) and
  //! the surface (geometry.hpp). Values at or above `cap` are not refined.
  double clearance(const Eigen::Vector3d& half, const geometry::Pose& pose, double cap,
                   geometry::WorkMeter& work) const noexcept {
    const Eigen::Vector3d c = pose_.to_local(pose.p);  // chaser centre, mesh frame
    const Eigen::Matrix3d R = pose_.R.transpose() * pose.R;
    const Eigen::Vector3d e = R.cwiseAbs() * half;  // the chaser box's AABB, mesh frame
    const double rho = half.norm();
    const auto bound = [&](const geometry::Aabb& b) noexcept {
      const Eigen::Vector3d gap = (b.lo - (c + e)).cwiseMax((c - e) - b.hi);
      return std::max(gap.maxCoeff(), geometry::point_aabb_distance(c, b) - rho);
    };
    const auto leaf = [&](std::uint32_t i, double& best) noexcept {
      work.spend(1);
      const Triangle& t = tris_[i];
      const Eigen::Vector3d v[3] = {R.transpose() * (t.v[0] - c), R.transpose() * (t.v[1] - c),
                                    R.transpose() * (t.v[2] - c)};
      const double sat = geometry::box_triangle_sat_gap(half, v[0], v[1], v[2]);
      if (!(sat > 0.0)) {
        best = std::min({best, sat, geometry::kContact});
        return;
      }
      if (sat >= best) return;
      const geometry::BoxSupport box{half, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
      const geometry::TriangleSupport tri{v};
      const geometry::GjkResult g =
          geometry::gjk_distance(box, tri, -(v[0] + v[1] + v[2]), best, work);
      best = std::min(best, std::max(sat, g.lower));
    };
    double best = std::max(cap, 1e-12);  // > 0: a result >= 0 then proves the solids disjoint
    if (!tree_.nearest(bound, leaf, best, work)) return geometry::kContact;  // cut short: no proof
    return best;
  }

  //! Distance from a target-frame point to the surface (unsigned: a mesh has no inside), exact
  //! below `cap`; an upper bound of it if `work` runs out.
  double signed_distance(const Eigen::Vector3d& p_T, double cap,
                         geometry::WorkMeter& work) const noexcept {
    const Eigen::Vector3d x = pose_.to_local(p_T);
    double best = cap;
    tree_.nearest(
        [&](const geometry::Aabb& b) noexcept { return geometry::point_aabb_distance(x, b); },
        [&](std::uint32_t i, double& b) noexcept {
          work.spend(1);
          const Triangle& t = tris_[i];
          b = std::min(b, geometry::point_triangle_distance(x, t.v[0], t.v[1], t.v[2]));
        },
        best, work);
    return best;
  }

  std::size_t memory_bytes() const noexcept {
    return sizeof(*this) + tris_.capacity() * sizeof(Triangle) + tree_.memory_bytes();
  }

  std::size_t num_triangles() const noexcept { return tris_.size(); }
  const std::vector<Triangle>& triangles() const noexcept { return tris_; }
  const geometry::Pose& pose() const noexcept { return pose_; }

 private:
  std::vector<Triangle> tris_;
  geometry::AabbTree tree_;
  geometry::Aabb local_;
  geometry::Pose pose_;
  geometry::Ball ball_;
};

}  // namespace sbmpo::spacecraft::obstacles
