#pragma once
//! @file approach_drift.hpp
//! Free drift (no thrust, no torque) and the passive-safety decision of approach.hpp against one
//! keep-out zone, for a state known up to a ball of position errors (radius pos_err_m) and of
//! velocity errors (radius vel_err_mps). Eigen only, noexcept, allocation-free, bounded work.
//!
//! ### Drift
//! Free space (n = 0): r(t) = r + v t. HCW (n > 0): the closed-form Clohessy-Wiltshire solution
//! r(t) = Φrr(t) r + Φrv(t) v (x radial, y along-track, z normal).
//!
//! ### The dispersed drift
//! The drift is linear in its initial state, so a start within (dr, dv), |dr| <= ρr, |dv| <= ρv,
//! of (r, v) drifts to within ρr ||Φrr(t)|| + ρv ||Φrv(t)|| of the nominal drift. The signed
//! distance D to a zone is 1-Lipschitz in position, hence every dispersed drift keeps
//!   f(t) = D(r(t)) - ρr a(t) - ρv b(t) >= need  =>  clear,
//! with a(t), b(t) the Frobenius norms (>= the spectral norms) of Φrr(t), Φrv(t) (free space:
//! a = 1, b = t). This bound is the certificate; it is exact for a sphere in free space when
//! ρr = ρv = 0 and conservative otherwise.
//!
//! ### Deciding f >= need on [0, H]
//! f is Lipschitz in t with L = (drift speed) + ρr a'max + ρv b'max, the drift speed over an
//! interval bounded by its larger end speed widened by h (4 n² |r| + 2 n |v|) (the CW
//! acceleration), a'max = 12.5 n and b'max = 7.7 (bounds of ||dΦrr/dt||_F and ||Φvv||_F) under
//! HCW, 0 and 1 in free space. [0, H] is cut into `samples` intervals; an interval whose
//! Lipschitz lower bound (f_0 + f_1 - L h)/2 is below `need` is bisected (an explicit stack, at
//! most `max_depth` levels and limits::kMaxDriftEvaluations evaluations) until it is proven clear
//! or a sampled f is below `need`; an interval still undecided counts as unsafe. D is first the
//! zone's cheap lower bound (approach_geometry.hpp, 1-Lipschitz), then, when that does not
//! prove it, the exact distance. A sphere in free space with no error: the exact closest point.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/approach_geometry.hpp"
#include "sbmpo/spacecraft/limits.hpp"

namespace sbmpo::spacecraft {

//! The free drift of approach.hpp for a mean motion n (rad/s; 0: free space).
struct FreeDrift {
  double n = 0.0;

  Eigen::Vector3d position(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    if (n == 0.0) return r + v * t_s;
    const double th = n * t_s, s = std::sin(th), c = std::cos(th);
    return Eigen::Vector3d((4.0 - 3.0 * c) * r[0] + s / n * v[0] + 2.0 * (1.0 - c) / n * v[1],
                           6.0 * (s - th) * r[0] + r[1] - 2.0 * (1.0 - c) / n * v[0] + (4.0 * s - 3.0 * th) / n * v[1],
                           c * r[2] + s / n * v[2]);
  }
  Eigen::Vector3d velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double t_s) const noexcept {
    if (n == 0.0) return v;
    const double th = n * t_s, s = std::sin(th), c = std::cos(th);
    return Eigen::Vector3d(3.0 * n * s * r[0] + c * v[0] + 2.0 * s * v[1],
                           -6.0 * n * (1.0 - c) * r[0] - 2.0 * s * v[0] + (4.0 * c - 3.0) * v[1],
                           -n * s * r[2] + c * v[2]);
  }
  //! ||Φrr(t)||_F (free space: 1, the spectral norm of I).
  double position_gain(double t_s) const noexcept {
    if (n == 0.0) return 1.0;
    const double th = n * t_s, s = std::sin(th), c = std::cos(th);
    return std::sqrt((4.0 - 3.0 * c) * (4.0 - 3.0 * c) + 36.0 * (s - th) * (s - th) + 1.0 + c * c);
  }
  //! ||Φrv(t)||_F (free space: t).
  double velocity_gain(double t_s) const noexcept {
    if (n == 0.0) return t_s;
    const double th = n * t_s, s = std::sin(th), c = std::cos(th);
    const double a = s / n, b = 2.0 * (1.0 - c) / n, d = (4.0 * s - 3.0 * th) / n;
    return std::sqrt(2.0 * a * a + 2.0 * b * b + d * d);
  }
  double position_gain_rate() const noexcept { return n == 0.0 ? 0.0 : 12.5 * n; }
  double velocity_gain_rate() const noexcept { return n == 0.0 ? 1.0 : 7.7; }
};

//! Work settings of the decision (ApproachCheckOptions carries them).
struct DriftSearch {
  int samples = 64;    //!< initial intervals over the horizon
  int max_depth = 16;  //!< bisection depth of an undecided interval
};

//! Whether every drift from within (pos_err_m, vel_err_mps) of (r, v) keeps a signed distance >=
//! need_m from `zone` over [0, horizon_s] (file comment). Conservative: false may be a false alarm
//! of the bound, true is a proof (up to floating point).
inline bool drift_clear(const FreeDrift& drift, const approach_geometry::ZoneFrame& zone, const Eigen::Vector3d& r,
                        const Eigen::Vector3d& v, double horizon_s, double need_m, double pos_err_m = 0.0,
                        double vel_err_mps = 0.0, const DriftSearch& search = DriftSearch{}) noexcept {
  const double H = horizon_s;
  if (drift.n == 0.0 && pos_err_m == 0.0 && vel_err_mps == 0.0)
    return zone.segment_lower_bound(r, r + v * H, need_m) >= need_m;  // exact (sphere) or bounded
  const double n = drift.n;
  const int K = std::max(1, std::min(search.samples, limits::kMaxDriftEvaluations / 2));
  const int max_depth = std::max(0, search.max_depth);
  const double lg = pos_err_m * drift.position_gain_rate() + vel_err_mps * drift.velocity_gain_rate();
  for (int pass = 0; pass < 2; ++pass) {  // 0: the cheap distance bound, 1: the exact distance
    const bool exact = pass == 1;
    long evaluations = 0;
    struct Sample {
      double t, f, speed, reach;
    };
    const auto sample = [&](double t) noexcept {
      ++evaluations;
      const Eigen::Vector3d p = drift.position(r, v, t);
      const double D = exact ? zone.signed_distance(p) : zone.distance_lower_bound(p);
      const double f = D - pos_err_m * drift.position_gain(t) - vel_err_mps * drift.velocity_gain(t);
      return Sample{t, f, drift.velocity(r, v, t).norm(), p.norm()};
    };
    struct Interval {
      Sample a, b;
      int depth;
    };
    constexpr int kStack = 64;
    Interval stack[kStack];
    bool proven = true, hit = false;
    Sample prev = sample(0.0);
    if (prev.f < need_m) hit = true;
    for (int i = 1; i <= K && proven && !hit; ++i) {
      const Sample cur = sample(H * i / K);
      if (cur.f < need_m) {
        hit = true;
        break;
      }
      int top = 0;
      stack[top++] = {prev, cur, 0};
      while (top > 0) {
        const Interval iv = stack[--top];
        const double h = iv.b.t - iv.a.t;
        const double smax = std::fmax(iv.a.speed, iv.b.speed);
        const double rr = std::fmax(iv.a.reach, iv.b.reach) + h * smax;
        const double lip = smax + h * (4.0 * n * n * rr + 2.0 * n * smax) + lg;
        if (0.5 * (iv.a.f + iv.b.f - lip * h) >= need_m) continue;  // proven clear
        if (iv.depth >= max_depth || top + 2 > kStack || evaluations >= limits::kMaxDriftEvaluations) {
          proven = false;  // undecided
          break;
        }
        const Sample m = sample(0.5 * (iv.a.t + iv.b.t));
        if (m.f < need_m) {
          hit = true;
          break;
        }
        stack[top++] = {iv.a, m, iv.depth + 1};
        stack[top++] = {m, iv.b, iv.depth + 1};
      }
      prev = cur;
    }
    if (proven && !hit) return true;
    if (exact || zone.kind == KeepOutZone::Kind::Sphere) return false;  // the cheap bound is exact for a sphere
  }
  return false;
}

//! The smallest f(t) (file comment) over [0, horizon_s], found by dense sampling (one point a
//! second, at least 2048, at most limits::kMaxDriftReportSamples) and golden-section refinement
//! around the lowest sample: for reports. A sphere in free space with no error: exact.
inline double drift_min_margin(const FreeDrift& drift, const approach_geometry::ZoneFrame& zone,
                               const Eigen::Vector3d& r, const Eigen::Vector3d& v, double horizon_s,
                               double pos_err_m = 0.0, double vel_err_mps = 0.0) noexcept {
  const double H = horizon_s;
  const auto f = [&](double t) noexcept {
    return zone.signed_distance(drift.position(r, v, t)) - pos_err_m * drift.position_gain(t) -
           vel_err_mps * drift.velocity_gain(t);
  };
  if (drift.n == 0.0 && pos_err_m == 0.0 && vel_err_mps == 0.0 && zone.kind == KeepOutZone::Kind::Sphere)
    return zone.segment_lower_bound(r, r + v * H, std::numeric_limits<double>::infinity());
  const int k = static_cast<int>(std::fmin(limits::kMaxDriftReportSamples, std::fmax(2048.0, std::ceil(H))));
  double best = std::numeric_limits<double>::infinity(), tbest = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double t = H * i / k, d = f(t);
    if (d < best) best = d, tbest = t;
  }
  double lo = std::fmax(0.0, tbest - H / k), hi = std::fmin(H, tbest + H / k);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 80; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (f(a) < f(b)) hi = b;
    else lo = a;
  }
  return std::fmin(best, f(0.5 * (lo + hi)));
}

}  // namespace sbmpo::spacecraft
