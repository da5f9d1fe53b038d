#pragma once
//! @file gjk.hpp
//! Distance between two convex solids given by their support functions: the
//! Gilbert-Johnson-Keerthi iteration on the Minkowski difference D = A - B, with a fixed-size
//! simplex (at most 4 points, on the stack), a bounded number of iterations and no allocation.
//!
//! Besides the usual upper bound (the distance of the closest point of the current simplex,
//! which lies in D), every iteration gives a *proven* lower bound: w = s_D(-v) minimises x . v
//! over D, so every point of D has x . v / |v| >= w . v / |v|. The result reports the largest
//! such bound, which is what the obstacle checks rely on: a lower bound >= need proves the
//! solids are at least `need` apart, whatever the rounding or the iteration cap did to the rest.
//! Contact (the origin inside a full simplex, or at distance below 1e-12 m) is reported as such.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/geometry.hpp"

namespace sbmpo::spacecraft::geometry {

struct GjkResult {
  double lower = -kInf;  //!< proven lower bound of the distance (m); kContact on contact
  double upper = kInf;   //!< distance of a point of D (m): an upper bound; 0 on contact
  int iterations = 0;
  bool contact = false;  //!< the solids overlap or touch
};

namespace detail::gjk {

//! Closest point to the origin of the simplex pts[0..n) (n = 1..4); reduces pts to the
//! vertices of the feature it lies on. Returns false when the origin is inside the tetrahedron.
inline bool closest_and_reduce(Eigen::Vector3d* pts, int& n, Eigen::Vector3d& v) noexcept {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  if (n == 1) {
    v = pts[0];
    return true;
  }
  if (n == 2) {
    const Eigen::Vector3d d = pts[1] - pts[0];
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp(-pts[0].dot(d) / dd, 0.0, 1.0) : 0.0;
    if (t <= 0.0) {
      n = 1;
      v = pts[0];
    } else if (t >= 1.0) {
      pts[0] = pts[1];
      n = 1;
      v = pts[0];
    } else {
      v = pts[0] + t * d;
    }
    return true;
  }
  if (n == 3) {
    int mask = 0;
    v = closest_on_triangle(o, pts[0], pts[1], pts[2], mask);
    Eigen::Vector3d keep[3];
    int m = 0;
    for (int i = 0; i < 3; ++i)
      if (mask & (1 << i)) keep[m++] = pts[i];
    for (int i = 0; i < m; ++i) pts[i] = keep[i];
    n = m;
    return true;
  }
  // n == 4: the faces the origin lies outside of (opposite their fourth vertex). A flat
  // tetrahedron (volume below 1e-9 of its edge cube) cannot be trusted to contain the origin:
  // then every face is tried and the nearest wins.
  static constexpr int kFace[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  const Eigen::Vector3d e1 = pts[1] - pts[0], e2 = pts[2] - pts[0], e3 = pts[3] - pts[0];
  const double edge = std::max({e1.norm(), e2.norm(), e3.norm(), (pts[2] - pts[1]).norm(),
                                (pts[3] - pts[1]).norm(), (pts[3] - pts[2]).norm()});
  const bool flat = !(std::fabs(e1.cross(e2).dot(e3)) > 1e-9 * edge * edge * edge);
  double best = kInf;
  int best_face = -1, best_mask = 0;
  Eigen::Vector3d best_v = Eigen::Vector3d::Zero();
  for (const auto& f : kFace) {
    const Eigen::Vector3d& a = pts[f[0]];
    const Eigen::Vector3d& b = pts[f[1]];
    const Eigen::Vector3d& c = pts[f[2]];
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    const double sp = -nrm.dot(a);
    const double sd = nrm.dot(pts[f[3]] - a);
    if (!flat && sp * sd > 0.0) continue;  // the origin is on the inner side of this face
    int mask = 0;
    const Eigen::Vector3d q = closest_on_triangle(o, a, b, c, mask);
    const double d2 = q.squaredNorm();
    if (d2 < best) {
      best = d2;
      best_face = static_cast<int>(&f - kFace);
      best_mask = mask;
      best_v = q;
    }
  }
  if (best_face < 0) return false;  // inside every face: the origin is in the tetrahedron
  Eigen::Vector3d keep[3];
  int m = 0;
  for (int i = 0; i < 3; ++i)
    if (best_mask & (1 << i)) keep[m++] = pts[kFace[best_face][i]];
  for (int i = 0; i < m; ++i) pts[i] = keep[i];
  n = m;
  v = best_v;
  return true;
}

}  // namespace detail::gjk

//! Distance between convex solids A and B (support functions `sa`, `sb`: direction -> the
//! solid's farthest point, both in one frame). `dir` is a first guess of the direction from B to
//! A (any non-zero vector). Stops when the lower bound reaches `cap` (the caller needs no more),
//! when upper - lower <= tol_m (+ 1e-6 of the distance), after `max_iterations`, or when `work`
//! runs out (one unit per iteration). The lower bound is valid in every case.
template <class SupportA, class SupportB>
GjkResult gjk_distance(const SupportA& sa, const SupportB& sb, Eigen::Vector3d dir, double cap,
                       WorkMeter& work, double tol_m = 1e-7, int max_iterations = 64) noexcept {
  constexpr double kTiny2 = 1e-24;  // (1e-12 m)^2: the origin is on the simplex
  GjkResult res;
  if (!(dir.squaredNorm() > 0.0) || !dir.allFinite()) dir = Eigen::Vector3d::UnitX();
  Eigen::Vector3d pts[4];
  int n = 1;
  pts[0] = sa(dir) - sb(-dir);
  Eigen::Vector3d v = pts[0];
  for (int it = 0; it < max_iterations; ++it) {
    res.iterations = it + 1;
    if (!work.spend(1)) break;
    const double vv = v.squaredNorm();
    if (!(vv > kTiny2)) {
      if (res.lower > 0.0) return res;
      res.contact = true;
      res.lower = kContact;
      res.upper = 0.0;
      return res;
    }
    const double nv = std::sqrt(vv);
    res.upper = std::min(res.upper, nv);
    const Eigen::Vector3d w = sa(-v) - sb(v);
    res.lower = std::max(res.lower, v.dot(w) / nv);
    if (res.lower >= cap || res.upper - res.lower <= tol_m + 1e-6 * res.upper) return res;
    bool repeated = false;
    for (int i = 0; i < n; ++i) repeated = repeated || (pts[i] - w).squaredNorm() <= kTiny2;
    if (repeated) return res;  // no new support point: converged as far as rounding allows
    pts[n++] = w;
    Eigen::Vector3d v_new;
    if (!detail::gjk::closest_and_reduce(pts, n, v_new)) {
      if (res.lower > 0.0) return res;  // separation already proven: rounding, not contact
      res.contact = true;
      res.lower = kContact;
      res.upper = 0.0;
      return res;
    }
    if (!(v_new.squaredNorm() < vv)) return res;  // no progress (rounding)
    v = v_new;
  }
  res.upper = std::min(res.upper, v.norm());
  return res;
}

}  // namespace sbmpo::spacecraft::geometry
