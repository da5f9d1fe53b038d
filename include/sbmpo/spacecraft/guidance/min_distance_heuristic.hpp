#pragma once
//! @file min_distance_heuristic.hpp
//! The minimum path-length estimate of section III.B (heuristics.hpp lists every heuristic):
//! Algorithm 1 of Francis et al. (min_distance_1d) lifted to 3-D, widened under a rotating
//! frame by what the natural motion can do.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/natural_reach.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Minimum path length (m) of the 1-D double integrator x'' = a, -a_lo <= a <= a_hi, from
//! (x, v) to rest at xg. This is Algorithm 1 of Francis et al. with the stopping distance
//! s = v² / (2 a_brake) of eq. (8) (the extracted text drops the 2), where the braking bound is
//! a_lo when v > 0 and a_hi when v < 0. With d = |xg - x|:
//!   - v = 0: d;
//!   - approaching and s <= d: d (brake in time, the path is the straight segment);
//!   - approaching and s > d: 2s - d (overshoot to the stopping point, come back s - d);
//!   - moving away, or at the goal with v != 0 (d = 0): 2s + d (stop, then come back).
//! These are exact minima: the vehicle cannot stop in less than s, and once stopped the remaining
//! distance can be covered with no further excess. Returns +inf if a needed bound is not positive.
//! Non-increasing in the bounds (s falls as a_brake grows).
inline double min_distance_1d(double x, double v, double xg, double a_lo, double a_hi) noexcept {
  const double dx = xg - x;
  const double d = std::fabs(dx);
  if (v == 0.0) return d;
  const double a_brake = v > 0.0 ? a_lo : a_hi;
  if (!(a_brake > 0.0)) return std::numeric_limits<double>::infinity();
  const double s = v * v / (2.0 * a_brake);
  const bool approaching = (dx > 0.0 && v > 0.0) || (dx < 0.0 && v < 0.0);
  if (approaching) return s <= d ? d : 2.0 * s - d;
  return 2.0 * s + d;
}

struct MinDistanceOptions {
  //! false (default): acceleration bound |u_max|₂/m in every direction, valid for any attitude
  //! (admissible). true: the bound along unit direction e is sum_i |e_i| u_max_i / m, the reach of
  //! the thrust box while the body is aligned with the target frame (near-optimistic otherwise).
  bool assume_aligned = false;
};

//! Minimum path-length estimate (m), after section III.B: Algorithm 1 (min_distance_1d) lifted
//! to 3-D, for a goal at rest.
//!
//! With d = r_goal - r, e = v/|v|, d_par = e·d and d_perp = |d - d_par e|, the estimate is
//!   sqrt(L_par² + d_perp²),  L_par = min_distance_1d(0, |v|, d_par, a_e, a_e),
//! where a_e bounds the acceleration along e (see MinDistanceOptions). Admissible: the motion
//! along the fixed direction e is a 1-D double integrator with |accel| <= a_e that must end at
//! rest at d_par, so ∫|e·v| dt >= L_par; the motion across e must cover d_perp, so
//! ∫|v_perp| dt >= d_perp; and ∫|v| dt = ∫ sqrt(|e·v|² + |v_perp|²) dt >= sqrt(L_par² + d_perp²)
//! (Minkowski's inequality). It is never below the straight-line distance |d| and equals
//! Algorithm 1 when v is parallel to d. At rest it is |d|.
//!
//! The cost it bounds is the flown arc length. Pair it with PathLengthCost in its default
//! (arc) mode, exact for edges of constant target-frame acceleration: against the chord mode
//! the sum of edge costs can be shorter than the arc (the issue measured h at 1.95x the chord
//! cost near the goal).
//!
//! Consistency is not proven in general (e turns with v from one state to the next); the
//! consistency test (tests/spacecraft/test_heuristic_consistency.cpp) found no violation on
//! 20 000 random edges against the arc cost (3 against the chord, and on edges that end inside
//! the goal tolerance the chord pairing drops by up to 3.5x the edge's chord).
//!
//! Rotating frame (e.g. Hcw): a_e becomes a_e + A, A = natural_acceleration_bound_mps2(R, V),
//! with R, V the range and speed reachable along a path of length L (detail::NaturalReach
//! ::over_length). With g(L) the estimate widened for length L, the true minimum length L*
//! satisfies L* >= min(L, g(L)) for every L (as for the minimum time), and L = the free-space
//! estimate gives an admissible g(L). A policy that fails NaturalReach's checks gets |d|.
//!
//! A goal with a non-zero velocity is not covered by Algorithm 1: the estimate then falls back to
//! the straight-line distance |d|, which stays admissible.
template <class Dynamics = FreeSpace>
class BasicMinDistanceHeuristic {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using DynamicsType = Dynamics;

  BasicMinDistanceHeuristic()
      : BasicMinDistanceHeuristic(SpacecraftParams{}, GoalRegion{}.state()) {}

  BasicMinDistanceHeuristic(const SpacecraftParams& params, const State& goal,
                            const MinDistanceOptions& options = MinDistanceOptions{},
                            const Dynamics& dynamics = Dynamics{}) noexcept
      : goal_pos_(goal.segment<3>(kPos)),
        goal_at_rest_(goal.segment<3>(kVel).squaredNorm() == 0.0),
        options_(options),
        dynamics_(dynamics),
        reach_(dynamics) {
    const double inv_m = 1.0 / params.mass_kg;
    accel_box_mps2_ = params.max_thrust_N * inv_m;
    accel_iso_mps2_ = params.max_thrust_N.norm() * inv_m;
  }
  BasicMinDistanceHeuristic(const SpacecraftParams& params, const GoalRegion& goal,
                            const MinDistanceOptions& options = MinDistanceOptions{},
                            const Dynamics& dynamics = Dynamics{}) noexcept
      : BasicMinDistanceHeuristic(params, goal.state(), options, dynamics) {}

  //! Heuristic interface, m.
  double operator()(const State& x) const noexcept {
    const Eigen::Vector3d d = goal_pos_ - x.segment<3>(kPos);
    const Eigen::Vector3d v = x.segment<3>(kVel);
    const double speed2 = v.squaredNorm();
    if (!goal_at_rest_ || speed2 == 0.0) return d.norm();
    const double speed = std::sqrt(speed2);
    const Eigen::Vector3d e = v / speed;
    const double a = options_.assume_aligned ? e.cwiseAbs().dot(accel_box_mps2_) : accel_iso_mps2_;
    const double d_par = e.dot(d);
    const double d_perp2 = std::fmax(0.0, d.squaredNorm() - d_par * d_par);
    const double l_par = min_distance_1d(0.0, speed, d_par, a, a);
    if constexpr (!Dynamics::kRotatingFrame) {
      return std::sqrt(l_par * l_par + d_perp2);
    } else {
      if (!reach_.valid) return d.norm();
      const double l0 = std::sqrt(l_par * l_par + d_perp2);
      double range, top_speed;
      reach_.over_length(x.segment<3>(kPos).norm(), speed, accel_iso_mps2_, l0, range, top_speed);
      const double aw = a + dynamics_.natural_acceleration_bound_mps2(range, top_speed);
      const double lw = min_distance_1d(0.0, speed, d_par, aw, aw);
      return std::sqrt(lw * lw + d_perp2);
    }
  }

  const Eigen::Vector3d& goal_position_m() const noexcept { return goal_pos_; }
  const MinDistanceOptions& options() const noexcept { return options_; }
  const Dynamics& dynamics() const noexcept { return dynamics_; }

 private:
  Eigen::Vector3d goal_pos_;
  bool goal_at_rest_;
  MinDistanceOptions options_;
  Dynamics dynamics_;
  detail::NaturalReach reach_;
  Eigen::Vector3d accel_box_mps2_;
  double accel_iso_mps2_ = 0.0;
};

//! The paper's case: FreeSpace dynamics.
using MinDistanceHeuristic = BasicMinDistanceHeuristic<FreeSpace>;

}  // namespace sbmpo::spacecraft
