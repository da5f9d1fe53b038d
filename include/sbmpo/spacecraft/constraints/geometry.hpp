#pragma once
//! @file geometry.hpp
//! The geometric vocabulary of the obstacle checks, Eigen only, allocation-free and noexcept:
//! rigid poses, bounding volumes, the work meter that bounds every query, point distances to
//! boxes, cylinders and triangles, the separating-axis lower bounds (box-box, box-triangle) and
//! the support functions GJK (gjk.hpp) runs on.
//!
//! ### The clearance certificate
//! Every narrow-phase routine returns a *clearance certificate* c for the chaser's box and one
//! obstacle, in metres:
//!  - for every need >= 0, c >= need proves that the Euclidean distance between the two solids
//!    is at least need;
//!  - c < 0 means contact (overlap or touching) was found or could not be excluded.
//! Spheres give the exact distance (negative: minus the penetration of the centre); boxes the
//! separating-axis bound refined by GJK (to 1e-7 m + 1e-6 of the distance); cylinders and
//! triangles GJK. A routine may stop refining once it has proven c >= cap, its `cap` argument.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sbmpo::spacecraft::geometry {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
//! What a certificate says when contact is proven but no depth is known (GJK): just below 0.
inline constexpr double kContact = -1e-300;

//! A rigid placement: position in the target frame (m) and rotation local -> target.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  //! A target-frame point in the local frame.
  Eigen::Vector3d to_local(const Eigen::Vector3d& x_T) const noexcept {
    return R.transpose() * (x_T - p);
  }
};

//! A bounding sphere (target frame, m).
struct Ball {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = 0.0;
};

//! An axis-aligned box [lo, hi] (m).
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-kInf);
  void grow(const Eigen::Vector3d& x) noexcept {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  void grow(const Aabb& b) noexcept {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Eigen::Vector3d center() const noexcept { return 0.5 * (lo + hi); }
  Eigen::Vector3d half() const noexcept { return 0.5 * (hi - lo); }
  bool overlaps(const Aabb& b) const noexcept {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y() &&
           lo.z() <= b.hi.z() && b.lo.z() <= hi.z();
  }
  static Aabb of_ball(const Ball& b) noexcept {
    return {b.c - Eigen::Vector3d::Constant(b.r), b.c + Eigen::Vector3d::Constant(b.r)};
  }
};

//! Distance from a point to an AABB (0 inside).
inline double point_aabb_distance(const Eigen::Vector3d& x, const Aabb& b) noexcept {
  return (x - x.cwiseMax(b.lo).cwiseMin(b.hi)).norm();
}

//! True when the segment a + s (b - a), s in [0, 1], meets the AABB grown by `reach` on every
//! side (slab test). The grown box contains the capsule's Minkowski sum with the AABB, so this
//! never misses a capsule of radius `reach` that comes within reach of the box.
inline bool segment_hits_grown_aabb(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Aabb& box, double reach) noexcept {
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double lo = box.lo[i] - reach, hi = box.hi[i] + reach;
    const double d = b[i] - a[i];
    if (std::fabs(d) < 1e-300) {
      if (a[i] < lo || a[i] > hi) return false;
      continue;
    }
    double u0 = (lo - a[i]) / d, u1 = (hi - a[i]) / d;
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

//! segment_hits_grown_aabb() for one segment against many boxes: the slab divisions done once.
struct SegmentSlabs {
  Eigen::Vector3d a, inv_d;
  bool flat[3];
  SegmentSlabs(const Eigen::Vector3d& from, const Eigen::Vector3d& to) noexcept : a(from) {
    for (int i = 0; i < 3; ++i) {
      const double d = to[i] - from[i];
      flat[i] = !(std::fabs(d) >= 1e-300);
      inv_d[i] = flat[i] ? 0.0 : 1.0 / d;
    }
  }
  bool hits(const Aabb& box, double reach) const noexcept {
    double t0 = 0.0, t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
      const double lo = box.lo[i] - reach, hi = box.hi[i] + reach;
      if (flat[i]) {
        if (a[i] < lo || a[i] > hi) return false;
        continue;
      }
      double u0 = (lo - a[i]) * inv_d[i], u1 = (hi - a[i]) * inv_d[i];
      if (u0 > u1) std::swap(u0, u1);
      t0 = std::max(t0, u0);
      t1 = std::min(t1, u1);
      if (t0 > t1) return false;
    }
    return true;
  }
};

//! Squared distance from point c to the segment a + s ab, s in [0, 1] (inv_ab2 = 1/|ab|^2 or 0).
inline double point_segment_distance2(const Eigen::Vector3d& c, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& ab, double inv_ab2) noexcept {
  const Eigen::Vector3d ac = c - a;
  const double t = std::clamp(ac.dot(ab) * inv_ab2, 0.0, 1.0);
  return (ac - t * ab).squaredNorm();
}

//! Counts primitive tests against a cap: the bound on the work of one query (one edge check,
//! one state check). A unit is one box-sphere distance, one separating-axis test, one GJK
//! iteration, one bounding-volume node or one point-triangle distance.
struct WorkMeter {
  std::int64_t used = 0;
  std::int64_t cap = std::numeric_limits<std::int64_t>::max();
  //! Spend `n` units; false once the cap is exceeded (the query must then give up).
  bool spend(std::int64_t n = 1) noexcept {
    used += n;
    return used <= cap;
  }
  bool exhausted() const noexcept { return used > cap; }
};

//! Unit quaternion from (w, x, y, z); false for zero or non-finite input.
inline bool unit_quaternion(const Eigen::Vector4d& wxyz, Eigen::Quaterniond& q) noexcept {
  const double n2 = wxyz.squaredNorm();
  if (!(n2 > 1e-12) || !std::isfinite(n2)) return false;
  const double k = 1.0 / std::sqrt(n2);
  q = Eigen::Quaterniond(wxyz[0] * k, wxyz[1] * k, wxyz[2] * k, wxyz[3] * k);
  return true;
}

// ---- point distances ---------------------------------------------------------------------------

//! Signed distance from a point (box frame) to a box of half extents h (negative inside).
inline double point_box_signed_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& h) noexcept {
  const Eigen::Vector3d q = x.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

//! Signed distance from a point (cylinder frame) to a capped cylinder of radius r and half
//! length hl along local z (negative inside).
inline double point_cylinder_signed_distance(const Eigen::Vector3d& x, double r,
                                             double hl) noexcept {
  const double qr = std::hypot(x.x(), x.y()) - r;
  const double qz = std::fabs(x.z()) - hl;
  const double outside = std::hypot(std::max(qr, 0.0), std::max(qz, 0.0));
  const double inside = std::min(std::max(qr, qz), 0.0);
  return outside + inside;
}

//! Closest point of triangle (a, b, c) to p, by the triangle's Voronoi regions. `mask` gets the
//! vertices spanning the region (bit 0: a, 1: b, 2: c).
inline Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                           int& mask) noexcept {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    mask = 1;
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    mask = 2;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    mask = 3;
    const double den = d1 - d3;
    return a + (den > 0.0 ? d1 / den : 0.0) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    mask = 4;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    mask = 5;
    const double den = d2 - d6;
    return a + (den > 0.0 ? d2 / den : 0.0) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    mask = 6;
    const double den = (d4 - d3) + (d5 - d6);
    return b + (den > 0.0 ? (d4 - d3) / den : 0.0) * (c - b);
  }
  mask = 7;
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate (zero-area) triangle: fall back to its edges
    auto seg = [&p](const Eigen::Vector3d& s0, const Eigen::Vector3d& s1) noexcept {
      const Eigen::Vector3d d = s1 - s0;
      const double dd = d.squaredNorm();
      const double t = dd > 0.0 ? std::clamp((p - s0).dot(d) / dd, 0.0, 1.0) : 0.0;
      return Eigen::Vector3d(s0 + t * d);
    };
    const Eigen::Vector3d q0 = seg(a, b), q1 = seg(b, c), q2 = seg(a, c);
    const double e0 = (q0 - p).squaredNorm(), e1 = (q1 - p).squaredNorm(),
                 e2 = (q2 - p).squaredNorm();
    if (e0 <= e1 && e0 <= e2) {
      mask = 3;
      return q0;
    }
    if (e1 <= e2) {
      mask = 6;
      return q1;
    }
    mask = 5;
    return q2;
  }
  const double inv = 1.0 / sum;
  return a + ab * (vb * inv) + ac * (vc * inv);
}

//! Distance from a point to a triangle.
inline double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept {
  int mask = 0;
  return (closest_on_triangle(p, a, b, c, mask) - p).norm();
}

// ---- box-sphere ------------------------------------------------------------------------------

//! Exact Euclidean distance between a box (half extents h at `pose`) and a sphere (centre c_T,
//! radius r); minus r (or less) when the centre is inside the box.
inline double box_sphere_distance(const Eigen::Vector3d& h, const Pose& pose,
                                  const Eigen::Vector3d& c_T, double r) noexcept {
  const Eigen::Vector3d c = pose.to_local(c_T);
  const Eigen::Vector3d q = c.cwiseMax(-h).cwiseMin(h);
  const double d = (c - q).norm();
  if (d > 0.0) return d - r;
  return -r + std::min(0.0, (c.cwiseAbs() - h).maxCoeff());  // inside: minus the depth
}

// ---- separating axes -------------------------------------------------------------------------

//! Separating-axis lower bound of the distance between two boxes: half extents ha at pose a,
//! hb at pose b. The largest gap along the 15 candidate axes (3 + 3 face normals, 9 edge-edge
//! cross products, each normalised); a gap along a unit axis bounds the distance from below.
//! <= 0 exactly when the boxes overlap or touch (the separating-axis theorem for boxes).
inline double box_box_sat_gap(const Eigen::Vector3d& ha, const Pose& a, const Eigen::Vector3d& hb,
                              const Pose& b) noexcept {
  const Eigen::Matrix3d R = a.R.transpose() * b.R;  // b's axes in a's frame (columns)
  const Eigen::Vector3d t = a.R.transpose() * (b.p - a.p);
  const Eigen::Matrix3d A = R.cwiseAbs();
  double gap = -kInf;
  for (int i = 0; i < 3; ++i) gap = std::max(gap, std::fabs(t[i]) - (ha[i] + A.row(i).dot(hb)));
  for (int j = 0; j < 3; ++j)
    gap = std::max(gap, std::fabs(t.dot(R.col(j))) - (A.col(j).dot(ha) + hb[j]));
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const double l2 = 1.0 - R(i, j) * R(i, j);  // |e_i x b_j|^2
      if (!(l2 > 1e-10)) continue;                 // near-parallel edges: the faces decide
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * A(i2, j) + ha[i2] * A(i1, j);
      const double rb = hb[j1] * A(i, j2) + hb[j2] * A(i, j1);
      const double d = std::fabs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      gap = std::max(gap, (d - ra - rb) / std::sqrt(l2));
    }
  }
  return gap;
}

//! Separating-axis lower bound of the distance between a box of half extents h centred at the
//! origin of its own frame and a triangle (v0, v1, v2) given in that frame: the largest gap
//! along the 13 candidate axes (3 box normals, the triangle normal, 9 edge cross products).
//! <= 0 exactly when they overlap or touch.
inline double box_triangle_sat_gap(const Eigen::Vector3d& h, const Eigen::Vector3d& v0,
                                   const Eigen::Vector3d& v1, const Eigen::Vector3d& v2) noexcept {
  double gap = -kInf;
  const auto axis = [&](const Eigen::Vector3d& u, double inv_len) noexcept {
    const double p0 = u.dot(v0), p1 = u.dot(v1), p2 = u.dot(v2);
    const double lo = std::min({p0, p1, p2}), hi = std::max({p0, p1, p2});
    const double r = h.x() * std::fabs(u.x()) + h.y() * std::fabs(u.y()) + h.z() * std::fabs(u.z());
    gap = std::max(gap, std::max(lo - r, -r - hi) * inv_len);
  };
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min({v0[i], v1[i], v2[i]}), hi = std::max({v0[i], v1[i], v2[i]});
    gap = std::max(gap, std::max(lo - h[i], -h[i] - hi));
  }
  const Eigen::Vector3d f[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Eigen::Vector3d n = f[0].cross(f[1]);
  const double nn = n.squaredNorm();
  if (nn > 1e-300) axis(n, 1.0 / std::sqrt(nn));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d u = Eigen::Vector3d::Unit(i).cross(f[j]);
      const double uu = u.squaredNorm();
      if (!(uu > 1e-10 * f[j].squaredNorm()) || !(uu > 1e-300)) continue;
      axis(u, 1.0 / std::sqrt(uu));
    }
  }
  return gap;
}

// ---- support functions (for GJK) -------------------------------------------------------------

//! A box of half extents h at (c, R) in some common frame.
struct BoxSupport {
  Eigen::Vector3d h;
  Eigen::Vector3d c;
  Eigen::Matrix3d R;
  Eigen::Vector3d operator()(const Eigen::Vector3d& d) const noexcept {
    const Eigen::Vector3d dl = R.transpose() * d;
    const Eigen::Vector3d s(dl.x() >= 0.0 ? h.x() : -h.x(), dl.y() >= 0.0 ? h.y() : -h.y(),
                            dl.z() >= 0.0 ? h.z() : -h.z());
    return c + R * s;
  }
};

//! A capped cylinder of radius r and half length hl along z, centred at the origin (its frame).
struct CylinderSupport {
  double r;
  double hl;
  Eigen::Vector3d operator()(const Eigen::Vector3d& d) const noexcept {
    const double n = std::hypot(d.x(), d.y());
    const double z = d.z() >= 0.0 ? hl : -hl;
    if (n > 0.0) return Eigen::Vector3d(r * d.x() / n, r * d.y() / n, z);
    return Eigen::Vector3d(0.0, 0.0, z);
  }
};

//! A triangle (its three vertices).
struct TriangleSupport {
  const Eigen::Vector3d* v;  // 3 vertices
  Eigen::Vector3d operator()(const Eigen::Vector3d& d) const noexcept {
    const double a = d.dot(v[0]), b = d.dot(v[1]), c = d.dot(v[2]);
    if (a >= b && a >= c) return v[0];
    return b >= c ? v[1] : v[2];
  }
};

}  // namespace sbmpo::spacecraft::geometry
