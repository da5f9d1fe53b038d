#pragma once
//! @file bang_bang.hpp
//! Minimum time of the 1-D double integrator x'' = a, -a_lo <= a <= a_hi (a_lo, a_hi > 0), from
//! (x0, v0) to (xf, vf). This is the time-optimal bang-bang solution (Pontryagin; Bryson & Ho)
//! that eq. (6) of Francis et al. states for vf = 0, generalised here to any goal velocity.
//!
//! The optimal control has at most one switch, so the optimum is the fastest feasible profile of
//! the two families "+a_hi then -a_lo" and "-a_lo then +a_hi". For vf = 0 it reduces to eq. (6)
//! with the switching curve x - xf = -v|v| / (2a).

#include <cmath>
#include <initializer_list>
#include <limits>

namespace sbmpo {

//! The time-optimal bang-bang profile: acceleration a1 for t1 seconds, then a2 for t2 seconds
//! (a1, a2 in {-a_lo, +a_hi}; either duration may be zero). `feasible` is false only when a
//! bound is not positive.
struct BangBangProfile {
  bool feasible = false;
  double a1 = 0.0, t1 = 0.0;  //!< first arc: acceleration (m/s^2) and duration (s)
  double a2 = 0.0, t2 = 0.0;  //!< second arc
  double total() const noexcept { return t1 + t2; }
};

//! The fastest profile from (x0, v0) to (xf, vf) under -a_lo <= a <= a_hi.
inline BangBangProfile bang_bang_profile(double x0, double v0, double xf, double vf, double a_lo,
                                         double a_hi) noexcept {
  BangBangProfile best;
  if (!(a_lo > 0.0) || !(a_hi > 0.0)) return best;
  const double d = xf - x0;
  const double ka = 0.5 / a_hi, kb = 0.5 / a_lo;
  double best_t = std::numeric_limits<double>::infinity();
  // Tolerance for the feasibility of the switching velocity, relative to the speeds involved.
  const double tol = 1e-12 * (1.0 + std::fabs(v0) + std::fabs(vf));

  // Family A: +a_hi for t1, then -a_lo for t2, peak velocity vm >= max(v0, vf).
  //   d = (vm^2 - v0^2)/(2 a_hi) + (vm^2 - vf^2)/(2 a_lo)
  {
    const double vm2 = (d + v0 * v0 * ka + vf * vf * kb) / (ka + kb);
    if (vm2 >= 0.0) {
      const double s = std::sqrt(vm2);
      for (double vm : {s, -s}) {
        if (vm + tol >= v0 && vm + tol >= vf) {
          const double t1 = std::fmax(0.0, vm - v0) / a_hi, t2 = std::fmax(0.0, vm - vf) / a_lo;
          if (t1 + t2 < best_t) {
            best_t = t1 + t2;
            best = BangBangProfile{true, a_hi, t1, -a_lo, t2};
          }
        }
      }
    }
  }
  // Family B: -a_lo for t1, then +a_hi for t2, trough velocity vm <= min(v0, vf).
  //   d = (v0^2 - vm^2)/(2 a_lo) + (vf^2 - vm^2)/(2 a_hi)
  {
    const double vm2 = (v0 * v0 * kb + vf * vf * ka - d) / (ka + kb);
    if (vm2 >= 0.0) {
      const double s = std::sqrt(vm2);
      for (double vm : {s, -s}) {
        if (vm - tol <= v0 && vm - tol <= vf) {
          const double t1 = std::fmax(0.0, v0 - vm) / a_lo, t2 = std::fmax(0.0, vf - vm) / a_hi;
          if (t1 + t2 < best_t) {
            best_t = t1 + t2;
            best = BangBangProfile{true, -a_lo, t1, a_hi, t2};
          }
        }
      }
    }
  }
  return best;
}

//! Minimum time (s) to go from (x0, v0) to (xf, vf) under -a_lo <= a <= a_hi. Returns +inf only
//! if a bound is not positive.
inline double bang_bang_min_time(double x0, double v0, double xf, double vf, double a_lo,
                                 double a_hi) noexcept {
  const BangBangProfile p = bang_bang_profile(x0, v0, xf, vf, a_lo, a_hi);
  return p.feasible ? p.total() : std::numeric_limits<double>::infinity();
}

}  // namespace sbmpo
