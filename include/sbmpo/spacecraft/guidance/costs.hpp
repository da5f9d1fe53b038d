#pragma once
//! @file costs.hpp
//! Edge costs for the spacecraft planner (the Cost interface of concepts.hpp). Pair each with the
//! heuristic in the same units: ElapsedTimeCost with MinTimeHeuristic (s), PathLengthCost with
//! MinDistanceHeuristic (m). DeltaVCost (m/s) is the minimum-fuel objective the paper names as
//! future work; no heuristic is supplied for it yet (use a zero heuristic, i.e. uniform cost).

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/costs.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Cost = dt (s): minimum-time planning. The core type, re-exported here for discoverability.
using ElapsedTimeCost = sbmpo::ElapsedTimeCost;

//! Cost = path length (m) of the edge.
//!
//! With `segments == 1` (default) it is the chord |r_to - r_from|, which is shorter than the
//! arc whenever the edge curves or the velocity reverses inside the step. With `segments = n > 1`
//! it is the length of an n-segment polyline of the cubic Hermite curve through (r, v) at both
//! ends; that curve is the exact trajectory when the target-frame acceleration is constant over
//! the step (attitude held), so the value approaches the true arc from below as n grows. The
//! chord never exceeds the arc of any edge, and the polyline never exceeds the arc of a
//! constant-acceleration edge. Note the consequence for A*: MinDistanceHeuristic bounds the arc
//! length still to fly, and a sum of chords can be shorter than that arc (most where the velocity
//! reverses inside a step), so against the chord cost the heuristic is near-optimistic rather
//! than strictly admissible; more segments close the gap at the price of n norms per edge.
class PathLengthCost {
 public:
  explicit PathLengthCost(int segments = 1) noexcept : segments_(segments > 0 ? segments : 1) {}

  double operator()(const State& from, const Control&, const State& to, double dt_s) const noexcept {
    const Eigen::Vector3d p0 = from.segment<3>(kPos), p1 = to.segment<3>(kPos);
    if (segments_ == 1) return (p1 - p0).norm();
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
  int segments() const noexcept { return segments_; }

 private:
  int segments_;
};

//! Cost = delta-v (m/s) spent by the thrusters over the edge: |u|·dt / m.
//!
//! The default L1 norm (|u_x| + |u_y| + |u_z|) is the propellant of the paper's layout: six
//! fixed thrusters, one pair per body axis, each burning in proportion to its own thrust. Choose
//! L2 for a single gimballed engine, whose propellant follows the thrust magnitude. Reaction
//! wheel torque costs no propellant and is ignored. Mass is held constant, like in the model.
class DeltaVCost {
 public:
  enum class Norm { L1, L2 };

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

}  // namespace sbmpo::spacecraft
