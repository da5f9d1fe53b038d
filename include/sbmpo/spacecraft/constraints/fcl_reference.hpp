#pragma once
//! @file fcl_reference.hpp
//! FCL as an independent reference for the obstacle kinds: the same obstacle (a Problem's
//! Obstacle) and the same chaser box, handed to fcl::collide and fcl::distance. Used by the
//! agreement tests (tests/fcl/) and the benchmarks; needs the `sbmpo::fcl` target. It is not
//! in the planner's path: ObstacleField (obstacle_field.hpp) never calls FCL.
//!
//! Nothing here catches exceptions: an FCL failure is the test's failure, never a verdict.

#include <memory>
#include <type_traits>
#include <variant>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::spacecraft::fcl_reference {

//! One obstacle as FCL sees it.
struct FclObstacle {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
};

inline fcl::Transform3d transform(const Eigen::Vector3d& p, const Eigen::Vector4d& wxyz) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
  tf.translation() = p;
  return tf;
}

inline fcl::Transform3d transform(const geometry::Pose& pose) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = pose.R;
  tf.translation() = pose.p;
  return tf;
}

//! The FCL geometry of an obstacle shape (a mesh becomes a BVHModel<OBBRSS>).
inline FclObstacle make(const ObstacleShape& shape) {
  return std::visit(
      [](const auto& s) -> FclObstacle {
        using T = std::decay_t<decltype(s)>;
        FclObstacle o;
        if constexpr (std::is_same_v<T, obstacles::Sphere>) {
          o.geometry = std::make_shared<fcl::Sphered>(s.radius_m);
          o.tf.translation() = s.center_m;
        } else if constexpr (std::is_same_v<T, obstacles::Box>) {
          o.geometry = std::make_shared<fcl::Boxd>(s.size_m.x(), s.size_m.y(), s.size_m.z());
          o.tf = transform(s.center_m, s.attitude);
        } else if constexpr (std::is_same_v<T, obstacles::Cylinder>) {
          o.geometry = std::make_shared<fcl::Cylinderd>(s.radius_m, s.length_m);
          o.tf = transform(s.center_m, s.attitude);
        } else {
          auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
          std::vector<fcl::Vector3d> vs;
          std::vector<fcl::Triangle> ts;
          for (const auto& v : s.triangles->vertices) vs.push_back(s.scale * v);
          for (const auto& t : s.triangles->triangles) ts.emplace_back(t[0], t[1], t[2]);
          bvh->beginModel();
          bvh->addSubModel(vs, ts);
          bvh->endModel();
          o.geometry = bvh;
          o.tf = transform(s.position_m, s.attitude);
        }
        o.geometry->computeLocalAABB();
        return o;
      },
      shape);
}

//! fcl::collide between the chaser box (edge lengths `size_m`, at `pose`) and the obstacle.
inline bool collide(const FclObstacle& o, const Eigen::Vector3d& size_m, const geometry::Pose& pose) {
  const fcl::Boxd box(size_m.x(), size_m.y(), size_m.z());
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  return fcl::collide(o.geometry.get(), o.tf, &box, transform(pose), req, res) > 0;
}

//! fcl::distance between the chaser box and the obstacle; <= 0 when FCL reports contact.
//! Measured against a dense brute force (tests/fcl/test_fcl_agreement.cpp): FCL 0.7's libccd
//! solver is exact for box-box (to 1e-14 m) but approximates cylinders to ~1e-6 m; its GST_INDEP
//! solver is accurate on cylinders (~1e-9 m) but overestimates box-box distances by up to
//! centimetres (fcl issue #508). Meshes use FCL's own triangle distance either way.
inline double distance(const FclObstacle& o, const Eigen::Vector3d& size_m, const geometry::Pose& pose,
                       fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
  const fcl::Boxd box(size_m.x(), size_m.y(), size_m.z());
  fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-9, solver);
  fcl::DistanceResultd res;
  return fcl::distance(o.geometry.get(), o.tf, &box, transform(pose), req, res);
}

}  // namespace sbmpo::spacecraft::fcl_reference
