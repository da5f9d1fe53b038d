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
#include <limits>

namespace sbmpo {

//! Minimum time (s) to go from (x0, v0) to (xf, vf) under -a_lo <= a <= a_hi. Returns +inf only
//! if a bound is not positive.
inline double bang_bang_min_time(double x0, double v0, double xf, double vf, double a_lo,
                                 double a_hi) noexcept {
  if (!(a_lo > 0.0) || !(a_hi > 0.0)) return std::numeric_limits<double>::infinity();
  const double d = xf - x0;
  const double ka = 0.5 / a_hi, kb = 0.5 / a_lo;
  double best = std::numeric_limits<double>::infinity();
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
          const double t = std::fmax(0.0, vm - v0) / a_hi + std::fmax(0.0, vm - vf) / a_lo;
          if (t < best) best = t;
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
          const double t = std::fmax(0.0, v0 - vm) / a_lo + std::fmax(0.0, vf - vm) / a_hi;
          if (t < best) best = t;
        }
      }
    }
  }
  return best;
}

}  // namespace sbmpo
