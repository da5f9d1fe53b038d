#pragma once
//! @file goal.hpp
//! The rendezvous goal region: a target state (position, velocity, attitude, angular rate) and a
//! tolerance on each of the four errors. Meets the Goal interface of concepts.hpp.

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The four errors of a state against a goal, each a non-negative distance.
struct GoalErrors {
  double position_m = 0.0;              //!< |r - r_goal|, target frame
  double velocity_mps = 0.0;            //!< |v - v_goal|, target frame
  double attitude_rad = 0.0;            //!< rotation angle between q and q_goal, in [0, pi]
  double angular_velocity_radps = 0.0;  //!< |omega - omega_goal|, body frame
};

struct GoalRegion {
  // The goal state. The default is the paper's: at the target origin, at rest and aligned.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();              //!< target frame
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();            //!< target frame
  Quat attitude = quat_identity();                                   //!< (w,x,y,z), body to target
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  //!< body frame

  //! Tolerances: a state is in the goal when every error is <= its tolerance (Euclidean norms).
  struct Tolerance {
    double position_m = 0.1;
    double velocity_mps = 0.01;
    double attitude_rad = 0.05;
    double angular_velocity_radps = 0.01;
  } tolerance;

  //! nullptr when the goal is usable, else the first bad field: a finite state with a unit
  //! attitude quaternion (1e-9) and finite, positive tolerances.
  const char* validate() const noexcept {
    if (!position_m.allFinite()) return "goal.position_m";
    if (!velocity_mps.allFinite()) return "goal.velocity_mps";
    if (!attitude.allFinite() || std::fabs(attitude.norm() - 1.0) > 1e-9) return "goal.attitude";
    if (!angular_velocity_radps.allFinite()) return "goal.angular_velocity_radps";
    const auto ok = [](double t) noexcept { return t > 0.0 && std::isfinite(t); };
    if (!ok(tolerance.position_m)) return "goal.tolerance.position_m";
    if (!ok(tolerance.velocity_mps)) return "goal.tolerance.velocity_mps";
    if (!ok(tolerance.attitude_rad)) return "goal.tolerance.attitude_rad";
    if (!ok(tolerance.angular_velocity_radps)) return "goal.tolerance.angular_velocity_radps";
    return nullptr;
  }

  //! The goal as a 13-state (layout of state.hpp).
  State state() const noexcept {
    State s;
    s.segment<3>(kPos) = position_m;
    s.segment<3>(kVel) = velocity_mps;
    s.segment<4>(kQuat) = attitude;
    s.segment<3>(kOmega) = angular_velocity_radps;
    return s;
  }

  //! A region centred on `s` with the default tolerances.
  static GoalRegion from_state(const State& s) noexcept {
    GoalRegion g;
    g.position_m = s.segment<3>(kPos);
    g.velocity_mps = s.segment<3>(kVel);
    g.attitude = s.segment<4>(kQuat);
    g.angular_velocity_radps = s.segment<3>(kOmega);
    return g;
  }

  GoalErrors errors(const State& x) const noexcept {
    GoalErrors e;
    e.position_m = (x.segment<3>(kPos) - position_m).norm();
    e.velocity_mps = (x.segment<3>(kVel) - velocity_mps).norm();
    e.attitude_rad = attitude_angle_rad(attitude, x.segment<4>(kQuat));
    e.angular_velocity_radps = (x.segment<3>(kOmega) - angular_velocity_radps).norm();
    return e;
  }

  //! Goal interface. Checks the cheap errors first; a non-finite state is never contained.
  bool contains(const State& x) const noexcept {
    if (!((x.segment<3>(kPos) - position_m).squaredNorm() <=
          tolerance.position_m * tolerance.position_m))
      return false;
    if (!((x.segment<3>(kVel) - velocity_mps).squaredNorm() <=
          tolerance.velocity_mps * tolerance.velocity_mps))
      return false;
    if (!((x.segment<3>(kOmega) - angular_velocity_radps).squaredNorm() <=
          tolerance.angular_velocity_radps * tolerance.angular_velocity_radps))
      return false;
    return attitude_angle_rad(attitude, x.segment<4>(kQuat)) <= tolerance.attitude_rad;
  }
};

//! Free-function form of GoalRegion::errors.
inline GoalErrors errors(const GoalRegion& goal, const State& x) noexcept { return goal.errors(x); }

}  // namespace sbmpo::spacecraft
