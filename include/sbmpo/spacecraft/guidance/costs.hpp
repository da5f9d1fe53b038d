#pragma once
//! @file costs.hpp
//! Edge costs for the spacecraft planner (the Cost interface of concepts.hpp). Pair each with the
//! heuristic in the same units (heuristics.hpp):
//!
//! | cost             | units | heuristic            |
//! |------------------|-------|----------------------|
//! | ElapsedTimeCost  | s     | MinTimeHeuristic     |
//! | PathLengthCost   | m     | MinDistanceHeuristic |
//! | DeltaVL2Cost     | m/s   | MinFuelL2Heuristic   |
//! | DeltaVL1Cost     | m/s   | MinFuelL1Heuristic   |
//!
//! The delta-v costs are the minimum-fuel objective the paper names as future work.

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/costs.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Cost = dt (s): minimum-time planning. The core type, re-exported here for discoverability.
using ElapsedTimeCost = sbmpo::ElapsedTimeCost;

//! Arc length (m) of the curve r(t) = r0 + v0 t + ½ a t², t in [0, h]: ∫₀ʰ |v0 + a t| dt, in
//! closed form. With A = |a|, t* = −(v0·a)/A² the time of least speed and p = |v0 × a|/A that
//! speed, |v(t)| = sqrt(A² s² + p²) with s = t − t*, whose integral is
//!   F(s) = ½ [ s sqrt(A² s² + p²) + (p²/A) asinh(A s / p) ].
//! F(s1) − F(s0) is evaluated without cancellation: the first term as (s1 − s0) w1 + s0 (w1 − w0)
//! with w1 − w0 = A² (s1 − s0)(s1 + s0)/(w1 + w0) when s0, s1 have the same sign, and the asinh
//! difference through log1p; the asinh term is dropped when p < 1e-9 A max|s| (relative effect
//! below 1e-16). Relative accuracy ~1e-14 or better in every regime tested, including a velocity
//! that passes through (or next to) zero inside the step and a vanishing acceleration.
inline double constant_acceleration_arc_length_m(const Eigen::Vector3d& v0_mps,
                                                 const Eigen::Vector3d& a_mps2, double h_s) noexcept {
  if (!(h_s > 0.0)) return 0.0;
  const double speed0 = v0_mps.norm();
  const double A = a_mps2.norm();
  if (!(A * h_s > 1e-8 * speed0)) {
    // (Nearly) constant velocity: first-order correction; the next term is below
    // (A h / |v0|)² / 6 < 2e-17 relative.
    if (speed0 == 0.0) return 0.0;
    return speed0 * h_s + 0.5 * v0_mps.dot(a_mps2) / speed0 * h_s * h_s;
  }
  const double s0 = v0_mps.dot(a_mps2) / (A * A);  // = −t*
  const double s1 = s0 + h_s;
  const double p = v0_mps.cross(a_mps2).norm() / A;
  auto w = [A, p](double s) noexcept { return std::sqrt(A * A * s * s + p * p); };
  // s w(s) between 0 <= u0 < u1 = u0 + h (the mirror s -> −s makes both >= 0). h is passed
  // as such: u1 − u0 rounds badly when |s0| >> h (small A).
  auto sw_diff_same_sign = [&](double u0, double u1) noexcept {
    const double w0 = w(u0), w1 = w(u1);
    const double dw = A * A * h_s * (u1 + u0) / (w1 + w0);
    return h_s * w1 + u0 * dw;
  };
  double first;
  if (s0 >= 0.0)
    first = sw_diff_same_sign(s0, s1);
  else if (s1 <= 0.0)
    first = sw_diff_same_sign(-s1, -s0);
  else
    first = s1 * w(s1) - s0 * w(s0);
  double second = 0.0;
  const double smax = std::fmax(std::fabs(s0), std::fabs(s1));
  if (p >= 1e-9 * A * smax) {
    const double x0 = A * s0 / p, x1 = A * s1 / p, dx = A * h_s / p;
    // asinh(x1) − asinh(x0) for 0 <= u0 < u1 = log((u1 + sqrt(1 + u1²)) / (u0 + sqrt(1 + u0²))).
    auto asinh_diff_same_sign = [dx](double u0, double u1) noexcept {
      const double q0 = std::sqrt(1.0 + u0 * u0), q1 = std::sqrt(1.0 + u1 * u1);
      const double num = dx + dx * (u1 + u0) / (q1 + q0);
      return std::log1p(num / (u0 + q0));
    };
    double da;
    if (x0 >= 0.0)
      da = asinh_diff_same_sign(x0, x1);
    else if (x1 <= 0.0)
      da = asinh_diff_same_sign(-x1, -x0);
    else
      da = std::asinh(x1) - std::asinh(x0);
    second = p * p / A * da;
  }
  return 0.5 * (first + second);
}

//! Cost = path length (m) of the edge. Three modes:
//!
//!   - Arc (the default, `PathLengthCost{}` or `PathLengthCost::arc()`): the arc length of the
//!     constant-acceleration curve with the edge's end velocities, v(t) = v0 + t (v1 − v0)/dt,
//!     by constant_acceleration_arc_length_m, plus a first-order correction towards the cubic
//!     Hermite curve through both end states (operator() comment). It is the exact arc of every
//!     edge whose target-frame acceleration is constant: constant thrust with the attitude held
//!     under FreeSpace, which includes the analytic connector's translation segments; summed
//!     over such a path it is the flown length, so MinDistanceHeuristic (which bounds the arc
//!     still to fly) is admissible against it. On an edge where the body turns (or under Hcw,
//!     where the natural acceleration varies along the edge) it approximates the true arc; the
//!     consistency test (test_heuristic_consistency.cpp) measures what is left.
//!   - Chord (`PathLengthCost(1)` or `PathLengthCost::chord()`): |r_to − r_from|, the cost of
//!     earlier versions. It never exceeds the arc, and a sum of chords can be shorter than the
//!     arc still to fly (most where the velocity reverses inside a step), so against it
//!     MinDistanceHeuristic overestimates: h / (sum of chords) up to 1.95 one step from the goal.
//!   - Polyline (`PathLengthCost(n)`, n > 1): an n-segment polyline of the cubic Hermite curve
//!     through (r, v) at both ends. It converges to the arc from below as n grows, at n norms.
class PathLengthCost {
 public:
  enum class Mode { Arc, Chord, Polyline };

  PathLengthCost() noexcept = default;
  //! 1 (or less): Chord; n > 1: Polyline with n segments.
  explicit PathLengthCost(int segments) noexcept
      : mode_(segments > 1 ? Mode::Polyline : Mode::Chord), segments_(segments > 1 ? segments : 1) {}
  static PathLengthCost arc() noexcept { return PathLengthCost(); }
  static PathLengthCost chord() noexcept { return PathLengthCost(1); }
  static PathLengthCost polyline(int segments) noexcept { return PathLengthCost(segments); }

  double operator()(const State& from, const Control&, const State& to, double dt_s) const noexcept {
    const Eigen::Vector3d p0 = from.segment<3>(kPos), p1 = to.segment<3>(kPos);
    switch (mode_) {
      case Mode::Chord:
        return (p1 - p0).norm();
      case Mode::Arc: {
        if (!(dt_s > 0.0)) return (p1 - p0).norm();
        const Eigen::Vector3d v0 = from.segment<3>(kVel), v1 = to.segment<3>(kVel);
        const Eigen::Vector3d a = (v1 - v0) / dt_s;
        const double base = constant_acceleration_arc_length_m(v0, a, dt_s);
        // First-order correction towards the cubic Hermite curve through both end states (equal
        // to the constant-acceleration curve when the acceleration is constant): its velocity is
        // v0 + a t + δ(t), δ = 6 D t (h − t) / h³ with D = (r1 − r0) − (v0 + v1) h / 2 the
        // displacement the linear-velocity profile misses, and |v + δ| ≈ |v| + v̂·δ. Summed by
        // the 3-point Gauss-Legendre rule (v̂ is bounded, so a velocity reversal costs at most
        // O(|D|) here, not a blow-up).
        const Eigen::Vector3d D = (p1 - p0) - 0.5 * dt_s * (v0 + v1);
        const double dn = D.norm();
        if (!(dn > 1e-12 * base)) return base;
        const double h = dt_s, k = 6.0 / (h * h * h);
        const double g = std::sqrt(0.6);
        const double nodes[3] = {0.5 * h * (1.0 - g), 0.5 * h, 0.5 * h * (1.0 + g)};
        const double weights[3] = {5.0 / 18.0 * h, 8.0 / 18.0 * h, 5.0 / 18.0 * h};
        double corr = 0.0;
        for (int i = 0; i < 3; ++i) {
          const double t = nodes[i];
          const Eigen::Vector3d v = v0 + a * t;
          const double vn = v.norm();
          if (vn > 0.0) corr += weights[i] * k * t * (h - t) * v.dot(D) / vn;
        }
        return std::fmax(base + corr, (p1 - p0).norm());
      }
      case Mode::Polyline:
        break;
    }
    // Hermite basis in s in [0, 1], tangents scaled by dt.
    const Eigen::Vector3d m0 = dt_s * from.segment<3>(kVel), m1 = dt_s * to.segment<3>(kVel);
    double len = 0.0;
    Eigen::Vector3d prev = p0;
    for (int k = 1; k <= segments_; ++k) {
      const double s = static_cast<double>(k) / segments_;
      const double s2 = s * s, s3 = s2 * s;
      const Eigen::Vector3d p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                                (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
      len += (p - prev).norm();
      prev = p;
    }
    return len;
  }
  Mode mode() const noexcept { return mode_; }
  //! Polyline segments (1 for Chord and Arc).
  int segments() const noexcept { return segments_; }

 private:
  Mode mode_ = Mode::Arc;
  int segments_ = 1;
};

//! Which norm of the body thrust a delta-v cost integrates.
enum class DeltaVNorm {
  //! |u_x| + |u_y| + |u_z| (body axes): six fixed thrusters, one opposed pair on each body axis
  //! through the centre of mass (the paper's Table 2 layout, ±1 N per axis), same exhaust
  //! velocity, each burning propellant in proportion to its own thrust. The propellant mass is
  //! then (Σ ∫|u_i| dt) / v_exhaust, i.e. m Δv_L1 / v_exhaust.
  L1,
  //! |u| (Euclidean): a single throttled, gimballed engine (or any layout whose propellant
  //! follows the thrust magnitude).
  L2,
};

//! Cost = delta-v (m/s) spent by the thrusters over the edge: |u|·dt / m in the chosen norm.
//! Reaction wheel torque costs no propellant and is ignored. Mass is held constant, like in the
//! model. See DeltaVL1Cost / DeltaVL2Cost for the compile-time choices.
class DeltaVCost {
 public:
  using Norm = DeltaVNorm;

  explicit DeltaVCost(double mass_kg = 100.0, Norm norm = Norm::L1) noexcept
      : inv_mass_(mass_kg > 0.0 ? 1.0 / mass_kg : 0.0), norm_(norm) {}

  double operator()(const State&, const Control& u, const State&, double dt_s) const noexcept {
    const double ux = u[kThrust], uy = u[kThrust + 1], uz = u[kThrust + 2];
    const double mag = norm_ == Norm::L1 ? std::fabs(ux) + std::fabs(uy) + std::fabs(uz)
                                         : std::sqrt(ux * ux + uy * uy + uz * uz);
    return mag * dt_s * inv_mass_;
  }
  Norm norm() const noexcept { return norm_; }

 private:
  double inv_mass_;
  Norm norm_;
};

//! Delta-v of the six-thruster layout (DeltaVNorm::L1), m/s: (|u_x| + |u_y| + |u_z|) dt / m.
class DeltaVL1Cost {
 public:
  explicit DeltaVL1Cost(double mass_kg = 100.0) noexcept
      : inv_mass_(mass_kg > 0.0 ? 1.0 / mass_kg : 0.0) {}
  double operator()(const State&, const Control& u, const State&, double dt_s) const noexcept {
    return (std::fabs(u[kThrust]) + std::fabs(u[kThrust + 1]) + std::fabs(u[kThrust + 2])) * dt_s *
           inv_mass_;
  }

 private:
  double inv_mass_;
};

//! Delta-v of a single gimballed engine (DeltaVNorm::L2), m/s: |u| dt / m.
class DeltaVL2Cost {
 public:
  explicit DeltaVL2Cost(double mass_kg = 100.0) noexcept
      : inv_mass_(mass_kg > 0.0 ? 1.0 / mass_kg : 0.0) {}
  double operator()(const State&, const Control& u, const State&, double dt_s) const noexcept {
    return u.segment<3>(kThrust).norm() * dt_s * inv_mass_;
  }

 private:
  double inv_mass_;
};

}  // namespace sbmpo::spacecraft
