#pragma once
// Independent brute-force geometry for the obstacle tests: written here from the definitions,
// sharing no code with the library. Distances between the chaser box and an obstacle are taken
// over a dense grid of points on the box's surface (an upper bound of the true distance that
// converges with the grid), with contact also detected from points of the obstacle inside the box.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/problem.hpp"

namespace brute {

using V = Eigen::Vector3d;
using M = Eigen::Matrix3d;

struct Pose {
  V p = V::Zero();
  M R = M::Identity();
};

inline M rotation(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

// Points on the surface of a box (half extents h at pose): an n x n grid on each face.
inline std::vector<V> box_surface(const V& h, const Pose& pose, int n) {
  std::vector<V> out;
  out.reserve(static_cast<std::size_t>(6 * (n + 1) * (n + 1)));
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (double side : {-1.0, 1.0}) {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          V x;
          x[axis] = side * h[axis];
          x[a1] = h[a1] * (2.0 * i / n - 1.0);
          x[a2] = h[a2] * (2.0 * j / n - 1.0);
          out.push_back(pose.p + pose.R * x);
        }
      }
    }
  }
  return out;
}

// Largest distance from any surface point to the nearest grid point: the grid's error bound.
inline double grid_error(const V& h, int n) {
  const V cell = 2.0 * h / n;
  double e = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    e = std::max(e, 0.5 * std::hypot(cell[a1], cell[a2]));
  }
  return e;
}

inline bool inside_box(const V& x, const V& h, const Pose& pose) {
  const V l = pose.R.transpose() * (x - pose.p);
  return std::fabs(l.x()) <= h.x() && std::fabs(l.y()) <= h.y() && std::fabs(l.z()) <= h.z();
}

// Signed distances from a point (negative inside), from the definitions.
inline double point_sphere(const V& x, const V& c, double r) { return (x - c).norm() - r; }

inline double point_box(const V& x, const V& c, const M& R, const V& h) {
  const V l = R.transpose() * (x - c);
  V out;
  bool inside = true;
  double depth = 1e300;
  for (int i = 0; i < 3; ++i) {
    const double e = std::fabs(l[i]) - h[i];
    out[i] = std::max(e, 0.0);
    if (e > 0.0) inside = false;
    depth = std::min(depth, -e);
  }
  return inside ? -depth : out.norm();
}

inline double point_cylinder(const V& x, const V& c, const M& R, double r, double hl) {
  const V l = R.transpose() * (x - c);
  const double dr = std::sqrt(l.x() * l.x() + l.y() * l.y()) - r;
  const double dz = std::fabs(l.z()) - hl;
  if (dr <= 0.0 && dz <= 0.0) return std::max(dr, dz);
  if (dr > 0.0 && dz > 0.0) return std::sqrt(dr * dr + dz * dz);
  return std::max(dr, dz);
}

inline double point_segment(const V& x, const V& a, const V& b) {
  const V d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((x - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (x - (a + t * d)).norm();
}

// Point-triangle distance: the plane when the projection falls inside, else the edges.
inline double point_triangle(const V& x, const V& a, const V& b, const V& c) {
  const V n = (b - a).cross(c - a);
  const double nn = n.norm();
  if (nn > 1e-300) {
    const V u = n / nn;
    const V q = x - u.dot(x - a) * u;
    const double s0 = (b - a).cross(q - a).dot(u), s1 = (c - b).cross(q - b).dot(u),
                 s2 = (a - c).cross(q - c).dot(u);
    if (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) return std::fabs(u.dot(x - a));
  }
  return std::min({point_segment(x, a, b), point_segment(x, b, c), point_segment(x, c, a)});
}

// A few points of the obstacle, to catch an obstacle lying inside the box.
inline std::vector<V> obstacle_points(const sbmpo::spacecraft::ObstacleShape& shape) {
  namespace ob = sbmpo::spacecraft::obstacles;
  std::vector<V> out;
  if (const auto* s = std::get_if<ob::Sphere>(&shape)) out.push_back(s->center_m);
  if (const auto* s = std::get_if<ob::Box>(&shape)) out.push_back(s->center_m);
  if (const auto* s = std::get_if<ob::Cylinder>(&shape)) out.push_back(s->center_m);
  if (const auto* s = std::get_if<ob::Mesh>(&shape)) {
    const M R = rotation(s->attitude);
    for (const auto& t : s->triangles->triangles)
      for (int k = 0; k < 3; ++k) {
        const V v0 = s->position_m + R * (s->scale * s->triangles->vertices[t[k]]);
        const V v1 = s->position_m + R * (s->scale * s->triangles->vertices[t[(k + 1) % 3]]);
        for (int i = 0; i <= 8; ++i) out.push_back(v0 + (i / 8.0) * (v1 - v0));
      }
  }
  return out;
}

// Signed distance from a point to an obstacle (a mesh: unsigned, a surface).
inline double point_obstacle(const V& x, const sbmpo::spacecraft::ObstacleShape& shape) {
  namespace ob = sbmpo::spacecraft::obstacles;
  if (const auto* s = std::get_if<ob::Sphere>(&shape)) return point_sphere(x, s->center_m, s->radius_m);
  if (const auto* s = std::get_if<ob::Box>(&shape))
    return point_box(x, s->center_m, rotation(s->attitude), 0.5 * s->size_m);
  if (const auto* s = std::get_if<ob::Cylinder>(&shape))
    return point_cylinder(x, s->center_m, rotation(s->attitude), s->radius_m, 0.5 * s->length_m);
  const auto& m = std::get<ob::Mesh>(shape);
  const M R = rotation(m.attitude);
  double best = 1e300;
  for (const auto& t : m.triangles->triangles) {
    const V a = m.position_m + R * (m.scale * m.triangles->vertices[t[0]]);
    const V b = m.position_m + R * (m.scale * m.triangles->vertices[t[1]]);
    const V c = m.position_m + R * (m.scale * m.triangles->vertices[t[2]]);
    best = std::min(best, point_triangle(x, a, b, c));
  }
  return best;
}

// Brute-force distance between the box (half extents h at pose) and the obstacle: the minimum
// over the surface grid (an upper bound within grid_error(h, n) of the truth), or -1 when an
// obstacle point lies inside the box (contact).
inline double box_obstacle(const V& h, const Pose& pose, const sbmpo::spacecraft::ObstacleShape& shape,
                           int n) {
  for (const V& x : obstacle_points(shape))
    if (inside_box(x, h, pose)) return -1.0;
  double best = 1e300;
  for (const V& x : box_surface(h, pose, n)) best = std::min(best, point_obstacle(x, shape));
  return best;
}

// Random helpers.
inline Eigen::Vector4d random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector4d q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  if (q[0] < 0.0) q = -q;
  return q;
}

inline Pose random_pose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose p;
  p.p = extent * V(u(rng), u(rng), u(rng));
  p.R = rotation(random_quaternion(rng));
  return p;
}

inline Eigen::Vector4d quat_of(const M& R) {
  const Eigen::Quaterniond q(R);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

}  // namespace brute
