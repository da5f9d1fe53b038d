#pragma once
//! @file axis_profiles.hpp
//! One-dimensional acceleration profiles for the double integrator x'' = a, from which the
//! analytic connector (guidance/connector.hpp) builds its translations. Each profile is up to
//! three arcs of constant acceleration; pure functions, no allocation, no exceptions.
//!
//!   - fixed_time_bang_bang(): from (x0, v0) to (xf, vf) in exactly T seconds with the least
//!     peak |a|: a for t1, then -a for T - t1 (derivation at the function);
//!   - min_time_then_rest(): the time-optimal bang-bang of eq. (6) (bang_bang.hpp) at the bound
//!     b, then at rest until T (only for a goal at rest on this axis);
//!   - line_profile(): along a line from s = 0 to s = L, accelerate / cruise / brake with an
//!     optional cap on the speed.

#include <cmath>

#include "sbmpo/models/bang_bang.hpp"

namespace sbmpo::spacecraft::detail {

//! Up to three arcs of constant acceleration (m/s^2, s). After the last arc: a = 0.
struct AxisProfile {
  static constexpr int kMaxArcs = 3;
  double accel_mps2[kMaxArcs] = {0.0, 0.0, 0.0};
  double duration_s[kMaxArcs] = {0.0, 0.0, 0.0};
  int arcs = 0;
  bool ok = false;

  double total_s() const noexcept {
    double t = 0.0;
    for (int i = 0; i < arcs; ++i) t += duration_s[i];
    return t;
  }
  //! Acceleration of the arc that contains t (0 before 0 and after the end).
  double accel_at(double t_s) const noexcept {
    if (!(t_s >= 0.0)) return 0.0;
    double t0 = 0.0;
    for (int i = 0; i < arcs; ++i) {
      if (t_s < t0 + duration_s[i]) return accel_mps2[i];
      t0 += duration_s[i];
    }
    return 0.0;
  }
  //! Position and velocity at time t from (x0, v0) (exact: piecewise quadratic).
  void state_at(double x0, double v0, double t_s, double& x, double& v) const noexcept {
    x = x0;
    v = v0;
    double left = t_s > 0.0 ? t_s : 0.0;
    for (int i = 0; i < arcs && left > 0.0; ++i) {
      const double h = left < duration_s[i] ? left : duration_s[i];
      x += v * h + 0.5 * accel_mps2[i] * h * h;
      v += accel_mps2[i] * h;
      left -= h;
    }
    x += v * left;  // coasting after the last arc
  }
  //! Largest |a| of the arcs.
  double peak_accel_mps2() const noexcept {
    double m = 0.0;
    for (int i = 0; i < arcs; ++i) m = std::fmax(m, std::fabs(accel_mps2[i]));
    return m;
  }
  void push(double a_mps2, double t_s) noexcept {
    if (arcs < kMaxArcs && t_s > 0.0) {
      accel_mps2[arcs] = a_mps2;
      duration_s[arcs] = t_s;
      ++arcs;
    }
  }
};

//! From (x0, v0) to (xf, vf) in exactly T seconds, a for t1 = T/2 + s, then -a for
//! t2 = T/2 - s, with the least |a| among such profiles.
//!
//! With D = xf - x0 - v0 T (the displacement beyond coasting) and dv = vf - v0:
//!   dv = a (t1 - t2) = 2 a s,
//!   D  = a (t1²/2 + t1 t2 - t2²/2) = a (T²/4 + s T - s²),
//! and eliminating s = dv / (2a):  T² a² + (2 dv T - 4 D) a - dv² = 0.
//! The two roots have opposite signs (product -dv²/T²); a root is usable when |s| <= T/2, i.e.
//! |dv| <= |a| T. The usable root of least |a| is returned. For rest-to-rest this is
//! a = 4 D / T², the symmetric bang-bang; at T = the minimum time for the bound b, |a| = b.
inline AxisProfile fixed_time_bang_bang(double x0, double v0, double xf, double vf,
                                        double T_s) noexcept {
  AxisProfile p;
  if (!(T_s > 0.0) || !std::isfinite(T_s)) return p;
  const double D = (xf - x0) - v0 * T_s, dv = vf - v0;
  if (!std::isfinite(D) || !std::isfinite(dv)) return p;
  const double A = T_s * T_s, B = 2.0 * dv * T_s - 4.0 * D, C = -dv * dv;
  if (B == 0.0 && C == 0.0) {  // D = 0 and dv = 0: coasting lands exactly
    p.ok = true;
    p.push(0.0, T_s);
    return p;
  }
  // Stable roots: q = -(B + sign(B) sqrt(B² - 4AC)) / 2, a = q / A and a = C / q.
  const double disc = B * B - 4.0 * A * C;  // >= 0: -4AC = 4 T² dv² >= 0
  const double sq = std::sqrt(disc > 0.0 ? disc : 0.0);
  const double q = -0.5 * (B + (B >= 0.0 ? sq : -sq));
  double roots[2] = {q / A, q != 0.0 ? C / q : 0.0};
  double best = -1.0;
  double best_a = 0.0, best_s = 0.0;
  for (double a : roots) {
    if (!(a != 0.0) || !std::isfinite(a)) continue;
    const double s = dv / (2.0 * a);
    if (std::fabs(s) > 0.5 * T_s * (1.0 + 1e-12)) continue;
    if (best < 0.0 || std::fabs(a) < best) {
      best = std::fabs(a);
      best_a = a;
      best_s = s;
    }
  }
  if (best < 0.0) return p;
  double t1 = 0.5 * T_s + best_s;
  t1 = t1 < 0.0 ? 0.0 : (t1 > T_s ? T_s : t1);
  p.ok = true;
  p.push(best_a, t1);
  p.push(-best_a, T_s - t1);
  return p;
}

//! The time-optimal profile of eq. (6) at the symmetric bound b_mps2, then a = 0 until T (the
//! axis is at rest at its goal: only meaningful for vf = 0). Not ok when it needs more than T.
inline AxisProfile min_time_then_rest(double x0, double v0, double xf, double vf, double b_mps2,
                                      double T_s) noexcept {
  AxisProfile p;
  const BangBangProfile bb = bang_bang_profile(x0, v0, xf, vf, b_mps2, b_mps2);
  if (!bb.feasible || !(bb.total() <= T_s)) return p;
  p.ok = true;
  p.push(bb.a1, bb.t1);
  p.push(bb.a2, bb.t2);
  p.push(0.0, T_s - bb.total());
  return p;
}

//! Along a line, from s = 0 at speed v0 to s = L at speed vf (m, m/s; speeds along the line),
//! |s''| <= a_mps2: the time-optimal bang-bang, or, when its peak speed exceeds
//! cruise_mps > 0 (raised to max(v0, vf) if lower), accelerate to the cruise speed, cruise,
//! and brake. The cap applies to a forward (accelerate-then-brake) profile only.
inline AxisProfile line_profile(double L_m, double v0_mps, double vf_mps, double a_mps2,
                                double cruise_mps) noexcept {
  AxisProfile p;
  const BangBangProfile bb = bang_bang_profile(0.0, v0_mps, L_m, vf_mps, a_mps2, a_mps2);
  if (!bb.feasible) return p;
  p.ok = true;
  const double peak = v0_mps + bb.a1 * bb.t1;
  if (cruise_mps > 0.0 && bb.a1 > 0.0) {
    const double c = std::fmax(cruise_mps, std::fmax(v0_mps, vf_mps));
    if (peak > c && c > 0.0) {
      const double t1 = (c - v0_mps) / a_mps2, t3 = (c - vf_mps) / a_mps2;
      const double d1 = (c * c - v0_mps * v0_mps) / (2.0 * a_mps2);
      const double d3 = (c * c - vf_mps * vf_mps) / (2.0 * a_mps2);
      const double t2 = (L_m - d1 - d3) / c;
      if (t1 >= 0.0 && t3 >= 0.0 && t2 >= 0.0) {
        p.push(a_mps2, t1);
        p.push(0.0, t2);
        p.push(-a_mps2, t3);
        return p;
      }
    }
  }
  p.push(bb.a1, bb.t1);
  p.push(bb.a2, bb.t2);
  return p;
}

}  // namespace sbmpo::spacecraft::detail
