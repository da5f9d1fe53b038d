#pragma once
//! @file state.hpp
//! State and control layout of the 6-DOF relative-motion spacecraft model (eq. 2).
//!
//! Frames: the target frame T is centred on the target (the goal is its origin); the body frame
//! B is the chaser's. The quaternion q is scalar first (w, x, y, z) and rotates body vectors into
//! the target frame: v_T = R(q) v_B.
//!
//! State (13): r_T [m] (0..2), v_T [m/s] (3..5), q_BT (w,x,y,z) (6..9), omega_B [rad/s] (10..12)
//! Control (6): thrust u_B [N] (0..2), torque tau_B [N m] (3..5)

#include <Eigen/Core>

namespace sbmpo::spacecraft {

using State = Eigen::Matrix<double, 13, 1>;
using Control = Eigen::Matrix<double, 6, 1>;

inline constexpr int kPos = 0;    //!< r, target frame, m
inline constexpr int kVel = 3;    //!< v, target frame, m/s
inline constexpr int kQuat = 6;   //!< q = (w, x, y, z), body to target
inline constexpr int kOmega = 10; //!< omega, body frame, rad/s
inline constexpr int kThrust = 0; //!< u, body frame, N
inline constexpr int kTorque = 3; //!< tau, body frame, N m

}  // namespace sbmpo::spacecraft
