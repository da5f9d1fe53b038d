#pragma once
//! @file imminent_collision.hpp
//! Momentum-aware imminent-collision rule of the rendezvous paper, eq. (10). Eigen only.
//!
//! A vertex can be free of contact and still be doomed: if it moves toward an obstacle faster than
//! it can brake, every child it generates ends up in collision. Eq. (10) rejects such a vertex
//! up front. With `a` the deceleration the vehicle can always command (m/s^2), `d` the distance
//! from the vehicle to the nearest obstacle surface (m) and `n` the unit vector toward that
//! obstacle, the state is admissible while
//!
//!     v . n <= v_max = sqrt(2 a d)          (eq. 10; stopping distance v^2 / (2 a), eq. 8)
//!
//! Motion away from the obstacle or across it (v . n <= 0) is always admissible. The rule is a
//! pruning rule: it never replaces the contact check, which is done separately.
//!
//! `sbmpo::spacecraft::FclEnvironment` applies it to the end state of each edge when its option
//! `imminent_collision_decel_mps2` is positive. Any other environment can use the helpers below.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

//! Largest admissible speed toward an obstacle `distance_m` away (eq. 10), in m/s.
//! A non-positive distance gives 0 (already touching: no approach speed is admissible).
//! A non-positive deceleration means the rule is off and gives +infinity.
inline double max_approach_speed_mps(double distance_m, double decel_mps2) noexcept {
  if (!(decel_mps2 > 0.0)) return std::numeric_limits<double>::infinity();
  if (!(distance_m > 0.0)) return 0.0;
  return std::sqrt(2.0 * decel_mps2 * distance_m);
}

//! True when a vehicle with velocity `velocity_mps`, whose nearest obstacle lies `distance_m`
//! away in the unit direction `direction`, violates eq. (10), i.e. approaches faster than
//! sqrt(2 a d). Both vectors are in the same frame. `decel_mps2 <= 0` turns the rule off (false).
//! A zero direction (no obstacle) never violates. The comparison is done on squares, so the
//! speed exactly at the threshold is admissible.
inline bool violates_imminent_collision(const Eigen::Vector3d& velocity_mps,
                                        const Eigen::Vector3d& direction, double distance_m,
                                        double decel_mps2) noexcept {
  if (!(decel_mps2 > 0.0)) return false;
  const double v_toward = velocity_mps.dot(direction);
  if (!(v_toward > 0.0)) return false;
  return v_toward * v_toward > 2.0 * decel_mps2 * std::max(distance_m, 0.0);
}

//! A deceleration the vehicle can produce along any target-frame direction whatever its
//! attitude, for independent per-axis thrusters of `max_thrust_body_N` (each axis +/-F_i).
//! The best thrust along a unit direction n_B is sum_i F_i |n_i| >= min_i F_i, so
//! min_i F_i / m is a safe (attitude-free) value of `a` for eq. (10). Returns 0 for bad input.
inline double conservative_decel_mps2(const Eigen::Vector3d& max_thrust_body_N,
                                      double mass_kg) noexcept {
  if (!(mass_kg > 0.0) || !max_thrust_body_N.allFinite()) return 0.0;
  const double f = max_thrust_body_N.cwiseAbs().minCoeff();
  return f / mass_kg;
}

}  // namespace sbmpo::spacecraft
