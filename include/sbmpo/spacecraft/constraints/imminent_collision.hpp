#pragma once
//! @file imminent_collision.hpp
//! The momentum-aware imminent-collision rule of the rendezvous paper, eq. (10), and what sbmpo
//! makes of it. Eigen only, allocation-free, noexcept.
//!
//! ### What the paper says
//! "imminent collision detection is based on the vehicle's ability to decelerate prior to
//! collision": a vertex is rejected when its speed toward its nearest obstacle exceeds
//! v_max = sqrt(2 a d) (eq. 10; the stopping distance v^2 / (2 a), eq. 8), d the distance to the
//! nearest obstacle. Taken literally that is neither of the two things a rule about doomed states
//! can be: it prunes states that a swerve saves (a 0.6 m/s approach to a 0.3 m sphere 9.2 m away
//! can go round it with 0.86 m to spare), and, looking only at the nearest obstacle, it keeps
//! states that are doomed by another one.
//!
//! ### What sbmpo implements: a pruning rule that is complete
//! Eq. (10) is a *pruning heuristic*: its purpose is to spare the search the subtrees of
//! vertices that cannot avoid a collision (the paper: "the number of nodes explored is
//! reduced"). It is not a safety rule: a collision-free trajectory is the contact check's job,
//! and the planner never needs the rule to be safe. What it must not do is prune a vertex that has
//! a collision-free future, since that can only lose solutions. So sbmpo defines it as:
//!
//!   A state x = (r0, v) is *doomed* by an obstacle O when there is a time t >= 0 at which every
//!   position the vehicle can reach lies within delta of O, where the reachable positions at t
//!   are the ball of radius a t^2 / 2 around the coasting point r0 + v t (a: the largest
//!   acceleration any control gives, |u_max| / m), and delta = margin + the box's inscribed
//!   radius (the box, at any attitude, contains that ball around its centre). Then every
//!   trajectory from x comes within the margin of O at time t. With sd the signed distance to O:
//!
//!     doomed  <=>  min over t >= 0 of  f(t) = sd(r0 + v t) + a t^2 / 2 - delta  <  0.
//!
//!   The field rejects the end state of a sampled edge when it is doomed by *any* obstacle.
//!
//! Properties (tested in tests/constraints/test_imminent_collision.cpp):
//!  - complete: a rejected state has no collision-free continuation (in free space, with |u|
//!    bounded as above); the rule never changes whether a problem is solvable;
//!  - not conservative: a state can be doomed without being doomed by a single obstacle (two
//!    obstacles closing every gap), and such states are kept, for the contact check to settle;
//!  - eq. (10) is its necessary condition: f can be negative only if |v| > sqrt(2 a (sd0 - delta)),
//!    and for a wide obstacle straight ahead (a wall) the two coincide, with a = a_max.
//! f is convex for a convex obstacle (sd is convex, the rest is a convex quadratic); it is
//! minimised by golden-section search on the only interval where it can be negative (stopped as
//! soon as f's Lipschitz bound leaves no room for a negative value), and a state is rejected only
//! at a time where f < 0 was evaluated, so no rounding or iteration cap can make the rule prune a
//! savable state. For a mesh (not convex) the search is local: it may miss a
//! doom, never invent one. A mesh is also a surface (obstacles/mesh.hpp), so "within delta of
//! it" is a shell 2 delta thick: doom is seen only when contact comes before the reachable ball
//! outgrows delta (fast approaches); otherwise the state is kept.
//!
//! Free space only: the reachable-set radius a t^2 / 2 ignores a rotating frame's natural
//! acceleration (HCW); under such dynamics `a` must be raised by a bound on it.
//!
//! The paper's literal form is kept below (`max_approach_speed_mps`,
//! `violates_imminent_collision`) for callers that report it, e.g. a start state's approach speed.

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

//! The paper's eq. (10) literally: true when a vehicle with velocity `velocity_mps`, whose
//! nearest obstacle lies `distance_m` away in the unit direction `direction`, approaches faster
//! than sqrt(2 a d). `decel_mps2 <= 0` turns it off. Not what the obstacle field applies (see
//! the file comment); kept for reports.
inline bool violates_imminent_collision(const Eigen::Vector3d& velocity_mps,
                                        const Eigen::Vector3d& direction, double distance_m,
                                        double decel_mps2) noexcept {
  if (!(decel_mps2 > 0.0)) return false;
  const double v_toward = velocity_mps.dot(direction);
  if (!(v_toward > 0.0)) return false;
  return v_toward * v_toward > 2.0 * decel_mps2 * std::max(distance_m, 0.0);
}

//! A deceleration the vehicle can produce along any target-frame direction whatever its
//! attitude, for independent per-axis thrusters of `max_thrust_body_N`: min_i F_i / m.
//! Returns 0 for bad input.
inline double conservative_decel_mps2(const Eigen::Vector3d& max_thrust_body_N,
                                      double mass_kg) noexcept {
  if (!(mass_kg > 0.0) || !max_thrust_body_N.allFinite()) return 0.0;
  return max_thrust_body_N.cwiseAbs().minCoeff() / mass_kg;
}

//! The largest acceleration any control in the thrust box gives, |F| / m (m/s^2): the radius
//! rate of the reachable set in the doomed-state test. Returns 0 for bad input.
inline double max_acceleration_mps2(const Eigen::Vector3d& max_thrust_body_N,
                                    double mass_kg) noexcept {
  if (!(mass_kg > 0.0) || !max_thrust_body_N.allFinite()) return 0.0;
  return max_thrust_body_N.norm() / mass_kg;
}

//! Whether (r0, v) is doomed by one obstacle (file comment). `sd(p)` is the obstacle's signed
//! distance at a target-frame point (an upper bound of it is also sound), `accel_mps2` = a,
//! `delta_m` = margin + the box's inscribed radius, `radius_m` a bound on the radius of the
//! largest ball inside the obstacle (any bounding-sphere radius will do: a larger value only
//! widens the search). At most `iterations` + 3 evaluations of sd.
template <class SignedDistance>
bool doomed_by_obstacle(SignedDistance&& sd, const Eigen::Vector3d& r0_m,
                        const Eigen::Vector3d& v_mps, double accel_mps2, double delta_m,
                        double radius_m, int iterations = 40) noexcept {
  const double a = accel_mps2;
  const double v = v_mps.norm();
  if (!(a > 0.0) || !(v > 0.0) || !std::isfinite(v)) return false;  // at rest: nothing to brake
  const auto f = [&](double t) noexcept { return sd(r0_m + t * v_mps) + 0.5 * a * t * t - delta_m; };
  const double f0 = f(0.0);
  if (f0 < 0.0) return true;  // already within the margin: the contact check says so too
  // sd(r0 + v t) >= sd0 - v t, so f < 0 only where a t^2/2 - v t + f0 < 0 (eq. 10's condition),
  const double disc = v * v - 2.0 * a * f0;
  if (!(disc > 0.0)) return false;
  const double root = std::sqrt(disc);
  double lo = std::max(0.0, (v - root) / a);
  // ... and only while the reachable ball fits inside the grown obstacle.
  double hi = std::min((v + root) / a, std::sqrt(2.0 * (delta_m + std::max(radius_m, 0.0)) / a));
  if (!(lo < hi)) return false;
  const double flo = f(lo), fhi = f(hi);
  if (flo < 0.0 || fhi < 0.0) return true;
  // f is L-Lipschitz on [lo, hi] (sd is 1-Lipschitz in position, which moves at |v|; the
  // quadratic's slope is at most a hi): once f's samples leave no room for a negative value
  // within L times the distance to them, the search can stop (keeping the state is always sound).
  const double L = v + a * hi;
  if (std::min(flo, fhi) - 0.5 * L * (hi - lo) > 0.0) return false;
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iterations; ++i) {
    if (f1 < 0.0 || f2 < 0.0) return true;
    // For a convex f the minimiser stays in [lo, hi]; every point there is within (hi - lo) of
    // x1 or x2.
    if (std::min(f1, f2) - L * (hi - lo) > 0.0) return false;
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  return f1 < 0.0 || f2 < 0.0;
}

}  // namespace sbmpo::spacecraft
