#pragma once
//! @file directional_time.hpp
//! A minimum-time bound for the translation that knows the thrust is in the body frame.
//!
//! Whatever the attitude, the acceleration the thrusters give in the target frame is
//! a = R(q) u / m with u in the thrust box, so |a| <= |u_max|₂ / m = A (the box's corner is the
//! farthest point; R preserves length). Along any fixed unit direction e the motion is then a 1-D
//! double integrator with |e·a| <= A, from (e·r, e·v) to (e·r_g, e·v_g), and its bang-bang
//! minimum time (eq. (6), sbmpo::bang_bang_min_time) is a lower bound on the time of the whole
//! manoeuvre. So is the maximum over any set of directions. The set used here: the three target
//! axes, the direction to the goal, the direction of the velocity error, and their bisector and
//! difference. The per-axis bound of MinTimeHeuristic with the same A is the first three alone;
//! the direction to the goal is what makes the difference: at rest 170 m away it gives
//! 2 sqrt(170 / A) against the per-axis 2 sqrt(max_i |d_i| / A), since one direction carries
//! the whole distance at the whole (ball) acceleration while the per-axis bound lets every axis
//! use A at once.
//!
//! Natural accelerations (dynamics.hpp) widen A by their bound over the region of interest, so
//! the bound stays admissible under a rotating frame too.
//!
//! `DirectionalMinTimeHeuristic` is the max of this and the attitude bound of MinTimeHeuristic
//! (AttitudeBound::Geodesic is admissible): the default minimum-time heuristic of the facade.

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Max over directions of the 1-D bang-bang time with |e·a| <= accel (file comment), s.
inline double directional_min_time_s(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                                     const Eigen::Vector3d& r_goal, const Eigen::Vector3d& v_goal,
                                     double accel_mps2) noexcept {
  const auto along = [&](const Eigen::Vector3d& e) noexcept {
    return bang_bang_min_time(e.dot(r), e.dot(v), e.dot(r_goal), e.dot(v_goal), accel_mps2,
                              accel_mps2);
  };
  double t = 0.0;
  for (int i = 0; i < 3; ++i) t = std::fmax(t, along(Eigen::Vector3d::Unit(i)));
  const Eigen::Vector3d d = r_goal - r;
  const Eigen::Vector3d dv = v - v_goal;
  const double dn = d.norm(), vn = dv.norm();
  if (dn > 0.0) t = std::fmax(t, along(d / dn));
  if (vn > 0.0) t = std::fmax(t, along(dv / vn));
  if (dn > 0.0 && vn > 0.0) {
    const Eigen::Vector3d s = d / dn + dv / vn, m = d / dn - dv / vn;
    const double sn = s.norm(), mn = m.norm();
    if (sn > 1e-9) t = std::fmax(t, along(s / sn));
    if (mn > 1e-9) t = std::fmax(t, along(m / mn));
  }
  return t;
}

//! Minimum-time heuristic (s): max of the directional translation bound and the attitude
//! bound of MinTimeHeuristic (AttitudeBound::Geodesic by default: admissible).
class DirectionalMinTimeHeuristic {
 public:
  DirectionalMinTimeHeuristic() : DirectionalMinTimeHeuristic(SpacecraftParams{}, GoalRegion{}) {}
  //! `extra_accel_mps2`: a bound on the natural acceleration to add to the thrusters' (0 in
  //! free space).
  DirectionalMinTimeHeuristic(const SpacecraftParams& p, const GoalRegion& goal,
                              AttitudeBound attitude = AttitudeBound::Geodesic,
                              double extra_accel_mps2 = 0.0) noexcept
      : goal_r_(goal.position_m), goal_v_(goal.velocity_mps) {
    accel_ = p.max_thrust_N.norm() / p.mass_kg + extra_accel_mps2;
    MinTimeOptions o;
    o.attitude = attitude;
    attitude_ = MinTimeHeuristic(p, goal, o);
    none_ = attitude == AttitudeBound::None;
  }
  double translation_time_s(const State& x) const noexcept {
    return directional_min_time_s(x.segment<3>(kPos), x.segment<3>(kVel), goal_r_, goal_v_, accel_);
  }
  double operator()(const State& x) const noexcept {
    const double t = translation_time_s(x);
    if (none_ || t >= attitude_.attitude_upper_bound_s(x)) return t;
    return std::fmax(t, attitude_.attitude_time_s(x));
  }
  double accel_bound_mps2() const noexcept { return accel_; }

 private:
  Eigen::Vector3d goal_r_, goal_v_;
  double accel_ = 0.0;
  MinTimeHeuristic attitude_;
  bool none_ = false;
};

}  // namespace sbmpo::spacecraft
