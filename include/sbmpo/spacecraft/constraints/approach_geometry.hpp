#pragma once
//! @file approach_geometry.hpp
//! Distances to the keep-out zones of approach.hpp: the exact Euclidean distance from a point to
//! an ellipsoid's surface, the signed distance to a zone (negative inside), and lower bounds of
//! the distance from a segment to a zone (for the passive-safety certificate,
//! approach_drift.hpp). Eigen only, noexcept, allocation-free, bounded work.
//!
//! ### Point to ellipsoid
//! In the ellipsoid's frame, with semi-axes e0 >= e1 >= e2 and the point y reflected into the
//! first octant, the closest surface point x satisfies x_i = e_i² y_i / (t + e_i²) for the root t
//! of the secular equation F(t) = sum (e_i y_i / (t + e_i²))² - 1 = 0 on t > -e2² (F decreases
//! strictly there when every y_i > 0; t > 0 exactly when y is outside). The root is bracketed
//! in [-e2² + e2 y2, -e2² + |(e0 y0, e1 y1, e2 y2)|] and found by bisection to the last bit (at
//! most 160 halvings; the bracket end F values are monotone, so this cannot fail). A point on a
//! principal plane (some y_i = 0) is reduced to the 2-D problem in the other plane, or, inside
//! and near the centre, to the closed-form point with x_i != 0 for the zero coordinate (the
//! case analysis of D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a
//! hyperellipsoid", Geometric Tools, 2013). Tested against brute force over the surface
//! (tests/constraints/test_approach_geometry.cpp).
//!
//! ### Cheap lower bound
//! With k the "ellipsoidal radius" |diag(1/e) y|, a point outside (k > 1) lies on the surface of
//! the ellipsoid scaled by k, which contains E + (k - 1) e_min B (Minkowski sum: kE = E + (k-1)E
//! and E contains the ball of radius e_min); hence dist(y, E) >= (k - 1) e_min. For a segment,
//! min k over it is the distance from the origin to an affine image of the segment (closed form).

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/approach.hpp"

namespace sbmpo::spacecraft::approach_geometry {

namespace detail {

//! Root of sum_i (r_i z_i / (s + r_i))² = 1 for s > -1, with r_i >= 1 and the smallest-axis
//! term r = 1 (z_i > 0): the normalised secular equation. Bisection to the last bit.
template <int N>
double secular_root(const double* r, const double* z) noexcept {
  const auto g = [&](double s) noexcept {
    double sum = 0.0;
    for (int i = 0; i < N; ++i) {
      const double q = r[i] * z[i] / (s + r[i]);
      sum += q * q;
    }
    return sum - 1.0;
  };
  double lo = z[N - 1] - 1.0;  // the smallest axis alone already gives g >= 0 here
  double rz2 = 0.0;
  for (int i = 0; i < N; ++i) rz2 += (r[i] * z[i]) * (r[i] * z[i]);
  double hi = g(0.0) < 0.0 ? 0.0 : std::sqrt(rz2) - 1.0;
  if (hi < lo) std::swap(lo, hi);
  for (int it = 0; it < 160; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;  // converged to the last bit
    const double v = g(mid);
    if (v > 0.0) lo = mid;
    else if (v < 0.0) hi = mid;
    else return mid;
  }
  return 0.5 * (lo + hi);
}

//! Ellipse e0 >= e1 > 0, point y0, y1 >= 0: distance and closest point (x0, x1).
inline double ellipse_distance(double e0, double e1, double y0, double y1, double& x0, double& x1) noexcept {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z[2] = {y0 / e0, y1 / e1};
      const double r[2] = {(e0 / e1) * (e0 / e1), 1.0};
      const double s = secular_root<2>(r, z);
      x0 = r[0] * y0 / (s + r[0]);
      x1 = y1 / (s + 1.0);
      return std::hypot(x0 - y0, x1 - y1);
    }
    x0 = 0.0;
    x1 = e1;
    return std::fabs(y1 - e1);
  }
  const double den = e0 * e0 - e1 * e1;
  const double num = e0 * y0;
  if (num < den) {
    const double xde0 = num / den;
    x0 = e0 * xde0;
    x1 = e1 * std::sqrt(std::fmax(0.0, 1.0 - xde0 * xde0));
    return std::hypot(x0 - y0, x1);
  }
  x0 = e0;
  x1 = 0.0;
  return std::fabs(y0 - e0);
}

}  // namespace detail

//! Euclidean distance from `y` (ellipsoid frame, centred) to the surface of the ellipsoid with
//! semi-axes `e` (any order, > 0) along the frame's axes, and the closest surface point `x`
//! (same frame) (file comment).
inline double point_ellipsoid_closest(const Eigen::Vector3d& y, const Eigen::Vector3d& e, Eigen::Vector3d& x) noexcept {
  // Sort the axes descending and reflect into the first octant.
  int idx[3] = {0, 1, 2};
  std::sort(idx, idx + 3, [&](int a, int b) { return e[a] > e[b]; });
  const double e0 = e[idx[0]], e1 = e[idx[1]], e2 = e[idx[2]];
  const double y0 = std::fabs(y[idx[0]]), y1 = std::fabs(y[idx[1]]), y2 = std::fabs(y[idx[2]]);
  double x0 = 0.0, x1 = 0.0, x2 = 0.0;
  if (y2 > 0.0) {
    if (y1 > 0.0) {
      if (y0 > 0.0) {
        const double z[3] = {y0 / e0, y1 / e1, y2 / e2};
        const double r[3] = {(e0 / e2) * (e0 / e2), (e1 / e2) * (e1 / e2), 1.0};
        const double s = detail::secular_root<3>(r, z);
        x0 = r[0] * y0 / (s + r[0]);
        x1 = r[1] * y1 / (s + r[1]);
        x2 = y2 / (s + 1.0);
      } else {
        detail::ellipse_distance(e1, e2, y1, y2, x1, x2);  // y0 = 0: the plane x0 = 0
      }
    } else if (y0 > 0.0) {
      detail::ellipse_distance(e0, e2, y0, y2, x0, x2);  // y1 = 0: the plane x1 = 0
    } else {
      x2 = e2;  // on the smallest axis
    }
  } else {
    // y2 = 0: the closest point may leave the plane x2 = 0 (inside, near the centre).
    const double d0 = e0 * e0 - e2 * e2, d1 = e1 * e1 - e2 * e2;
    const double n0 = e0 * y0, n1 = e1 * y1;
    bool done = false;
    if (n0 < d0 && n1 < d1) {
      const double a0 = n0 / d0, a1 = n1 / d1;
      const double disc = 1.0 - a0 * a0 - a1 * a1;
      if (disc > 0.0) {
        x0 = e0 * a0;
        x1 = e1 * a1;
        x2 = e2 * std::sqrt(disc);
        done = true;
      }
    }
    if (!done) detail::ellipse_distance(e0, e1, y0, y1, x0, x1);
  }
  const double xs[3] = {x0, x1, x2};
  for (int k = 0; k < 3; ++k) x[idx[k]] = y[idx[k]] < 0.0 ? -xs[k] : xs[k];
  return (x - y).norm();
}

inline double point_ellipsoid_distance(const Eigen::Vector3d& y, const Eigen::Vector3d& e) noexcept {
  Eigen::Vector3d x;
  return point_ellipsoid_closest(y, e, x);
}

//! Whether `y` (ellipsoid frame) is strictly inside.
inline bool inside_ellipsoid(const Eigen::Vector3d& y, const Eigen::Vector3d& e) noexcept {
  return y.cwiseQuotient(e).squaredNorm() < 1.0;
}

//! A zone prepared for queries: its frame and semi-axes.
struct ZoneFrame {
  KeepOutZone::Kind kind = KeepOutZone::Kind::Sphere;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d to_local = Eigen::Matrix3d::Identity();  //!< axesᵀ
  Eigen::Vector3d e = Eigen::Vector3d::Ones();
  double e_min = 1.0;
  double e_max = 1.0;

  ZoneFrame() = default;
  explicit ZoneFrame(const KeepOutZone& z) noexcept
      : kind(z.kind), center(z.center_m), to_local(z.axes.transpose()), e(z.semi_axes_m),
        e_min(z.semi_axes_m.minCoeff()), e_max(z.semi_axes_m.maxCoeff()) {
    if (kind == KeepOutZone::Kind::Sphere) e = Eigen::Vector3d::Constant(e_max), e_min = e_max;
  }
  Eigen::Vector3d local(const Eigen::Vector3d& p_T) const noexcept { return to_local * (p_T - center); }

  //! Signed Euclidean distance from a target-frame point to the surface (negative inside).
  double signed_distance(const Eigen::Vector3d& p_T) const noexcept {
    if (kind == KeepOutZone::Kind::Sphere) return (p_T - center).norm() - e_max;
    const Eigen::Vector3d y = local(p_T);
    const double d = point_ellipsoid_distance(y, e);
    return inside_ellipsoid(y, e) ? -d : d;
  }

  //! A lower bound of the signed distance that costs a few flops (file comment); exact for a
  //! sphere. Never above signed_distance().
  double distance_lower_bound(const Eigen::Vector3d& p_T) const noexcept {
    if (kind == KeepOutZone::Kind::Sphere) return (p_T - center).norm() - e_max;
    const double k = local(p_T).cwiseQuotient(e).norm();
    return k >= 1.0 ? (k - 1.0) * e_min : (k - 1.0) * e_max;  // inside: |d| <= (1 - k) e_max
  }

  //! A lower bound of the least signed distance from the segment [a, b] (target frame): exact
  //! for a sphere (closest point of the segment to the centre), the scaled-space bound for an
  //! ellipsoid; when that bound is below `enough`, the convex distance along the segment is
  //! bracketed by bisection on its slope and bounded by its tangent lines (exact to 1e-6 m).
  double segment_lower_bound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double enough) const noexcept {
    if (kind == KeepOutZone::Kind::Sphere) {
      const Eigen::Vector3d d = b - a, w = center - a;
      const double dd = d.squaredNorm();
      const double s = dd > 0.0 ? std::clamp(w.dot(d) / dd, 0.0, 1.0) : 0.0;
      return (a + s * d - center).norm() - e_max;
    }
    const Eigen::Vector3d la = local(a).cwiseQuotient(e), lb = local(b).cwiseQuotient(e);
    const Eigen::Vector3d d = lb - la;
    const double dd = d.squaredNorm();
    const double s = dd > 0.0 ? std::clamp(-la.dot(d) / dd, 0.0, 1.0) : 0.0;
    const double k = (la + s * d).norm();
    if (k < 1.0) return (k - 1.0) * e_max;  // the segment enters the ellipsoid
    const double cheap = (k - 1.0) * e_min;
    if (cheap >= enough) return cheap;
    return std::fmax(cheap, convex_segment_min(a, b));
  }

 private:
  //! Lower bound of min over the segment of the distance to the ellipsoid, which is convex in
  //! the segment parameter s outside it; its slope is f'(s) = n·(b - a) with n the unit vector
  //! from the closest surface point (the gradient of the distance).
  double convex_segment_min(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept {
    const Eigen::Vector3d d = b - a;
    const auto eval = [&](double s, double& f, double& fp) noexcept {
      const Eigen::Vector3d y = local(a + s * d);
      Eigen::Vector3d x;
      f = point_ellipsoid_closest(y, e, x);
      const Eigen::Vector3d g = y - x;
      const double gn = g.norm();
      fp = gn > 0.0 ? (to_local * d).dot(g) / gn : 0.0;
      if (inside_ellipsoid(y, e)) f = -f;
    };
    double f0 = 0.0, g0 = 0.0, f1 = 0.0, g1 = 0.0;
    eval(0.0, f0, g0);
    eval(1.0, f1, g1);
    if (f0 <= 0.0 || f1 <= 0.0) return std::fmin(f0, f1);
    if (g0 >= 0.0) return f0;
    if (g1 <= 0.0) return f1;
    double lo = 0.0, hi = 1.0, best = std::fmin(f0, f1);
    double lb = -std::numeric_limits<double>::infinity();
    for (int it = 0; it < 48; ++it) {
      // The tangent lines at the bracket ends meet below the convex minimum.
      const double den = g1 - g0;  // > 0: the slope increases (convexity)
      if (den > 0.0) lb = f0 + g0 * ((f0 - f1 - g0 * lo + g1 * hi) / den - lo);
      if (best - lb < 1e-7) break;
      const double mid = 0.5 * (lo + hi);
      double fm = 0.0, gm = 0.0;
      eval(mid, fm, gm);
      if (fm <= 0.0) return fm;
      best = std::fmin(best, fm);
      if (gm > 0.0) hi = mid, f1 = fm, g1 = gm;
      else lo = mid, f0 = fm, g0 = gm;
    }
    return std::fmin(lb, best) - 1e-9;  // rounding of the closest points
  }
};

}  // namespace sbmpo::spacecraft::approach_geometry
