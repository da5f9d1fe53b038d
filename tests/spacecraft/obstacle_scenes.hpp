#pragma once
// Scenes and reference path lengths for the tests of the obstacle bound (guidance/
// obstacle_bound.hpp): random spheres and boxes, walls with a hole; the exact shortest path
// around one ball; and an upper bound on the shortest collision-free path anywhere, from a
// dense roadmap (any roadmap path that stays clear of the inflated obstacles is a real path, so
// it can only be longer than the shortest one: a bound that exceeds it is not a lower bound).

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/kinds.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace obs_scene {

namespace sc = sbmpo::spacecraft;

inline sc::Obstacle sphere(const Eigen::Vector3d& c, double r) {
  sc::Obstacle o;
  o.shape = sc::obstacles::Sphere{c, r};
  return o;
}
inline sc::Obstacle box(const Eigen::Vector3d& c, const Eigen::Vector3d& size,
                        const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  sc::Obstacle o;
  sc::obstacles::Box b;
  b.center_m = c;
  b.size_m = size;
  b.attitude = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  o.shape = b;
  return o;
}

//! A square wall in the plane x = wx of the frame `q` (rotation about the origin), half-width
//! `half`, 1 m thick, with a square hole of side `gap` centred at (gy, gz): four boxes.
inline std::vector<sc::Obstacle> wall(const Eigen::Quaterniond& q, double wx, double half, double gy, double gz,
                                      double gap, double thick = 1.0) {
  std::vector<sc::Obstacle> out;
  const double h = 0.5 * gap;
  const double pieces[4][4] = {{0.5 * (gy - h - half), 0.0, (gy - h) + half, 2 * half},
                               {0.5 * (gy + h + half), 0.0, half - (gy + h), 2 * half},
                               {gy, 0.5 * (gz + h + half), gap, half - (gz + h)},
                               {gy, 0.5 * (gz - h - half), gap, (gz - h) + half}};
  for (const auto& p : pieces) {
    if (p[2] <= 0.01 || p[3] <= 0.01) continue;
    out.push_back(box(q * Eigen::Vector3d(wx, p[0], p[1]), Eigen::Vector3d(thick, p[2], p[3]), q));
  }
  return out;
}

//! Signed distance of a point to obstacle `o` (exact for spheres and boxes).
inline double sd(const sc::Obstacle& o, const Eigen::Vector3d& p) {
  if (const auto* s = std::get_if<sc::obstacles::Sphere>(&o.shape)) return (p - s->center_m).norm() - s->radius_m;
  const auto& b = std::get<sc::obstacles::Box>(o.shape);
  const Eigen::Quaterniond q(b.attitude[0], b.attitude[1], b.attitude[2], b.attitude[3]);
  const Eigen::Vector3d l = q.conjugate() * (p - b.center_m);
  const Eigen::Vector3d d = l.cwiseAbs() - 0.5 * b.size_m;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

//! Whether p keeps `rho` from every obstacle.
inline bool free_point(const std::vector<sc::Obstacle>& obs, double rho, const Eigen::Vector3d& p) {
  for (const sc::Obstacle& o : obs)
    if (sd(o, p) < rho) return false;
  return true;
}

//! The segment a-b keeps `rho` (checked every `step` m; sd is 1-Lipschitz, so a sample at
//! distance >= rho + step/2 covers its neighbourhood).
inline bool free_segment(const std::vector<sc::Obstacle>& obs, double rho, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double step = 0.05) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= n; ++k)
    if (!free_point(obs, rho + 0.5 * step, a + (b - a) * (static_cast<double>(k) / n))) return false;
  return true;
}

//! Exact shortest path from a to b outside the open ball (c, r) (a and b outside it).
inline double sphere_geodesic(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d pa = a - c, pb = b - c;
  const double da = pa.norm(), db = pb.norm();
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp(-pa.dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  if ((pa + t * ab).norm() >= r) return ab.norm();
  const double theta = std::acos(std::clamp(pa.dot(pb) / (da * db), -1.0, 1.0));
  const double arc = theta - std::acos(r / da) - std::acos(r / db);
  if (arc <= 0.0) return ab.norm();
  return std::sqrt(da * da - r * r) + std::sqrt(db * db - r * r) + r * arc;
}

//! A roadmap in the box [lo, hi]: `n` random free points plus `extra` (e.g. the goal first),
//! joined when within `radius` and the segment is free; Dijkstra from node 0. Returns the
//! nodes and their path lengths to node 0 (+inf: not connected).
struct Roadmap {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<double> dist;
};
inline Roadmap roadmap(const std::vector<sc::Obstacle>& obs, double rho, const Eigen::Vector3d& lo,
                       const Eigen::Vector3d& hi, int n, double radius, const std::vector<Eigen::Vector3d>& extra,
                       std::uint64_t seed) {
  Roadmap r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  r.nodes = extra;
  while (static_cast<int>(r.nodes.size()) < n) {
    const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));
    if (free_point(obs, rho + 0.05, p)) r.nodes.push_back(p);
  }
  const std::size_t m = r.nodes.size();
  std::vector<std::vector<std::pair<std::size_t, double>>> adj(m);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      const double d = (r.nodes[i] - r.nodes[j]).norm();
      if (d > radius || !free_segment(obs, rho, r.nodes[i], r.nodes[j])) continue;
      adj[i].push_back({j, d});
      adj[j].push_back({i, d});
    }
  r.dist.assign(m, std::numeric_limits<double>::infinity());
  using E = std::pair<double, std::size_t>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> q;
  r.dist[0] = 0.0;
  q.push({0.0, 0});
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > r.dist[i]) continue;
    for (const auto& [j, w] : adj[i])
      if (d + w < r.dist[j]) {
        r.dist[j] = d + w;
        q.push({r.dist[j], j});
      }
  }
  return r;
}

}  // namespace obs_scene
