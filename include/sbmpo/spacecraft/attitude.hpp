#pragma once
//! @file attitude.hpp
//! Quaternion helpers for the spacecraft model, on plain Eigen vectors.
//!
//! Convention (the same as state.hpp): a quaternion is an `Eigen::Vector4d` stored scalar first,
//! q = (w, x, y, z), Hamilton product, and it rotates body vectors into the target frame:
//! v_T = R(q) v_B. `Eigen::Quaterniond` is not used because it stores (x, y, z, w), which does not
//! match the state layout, and the state slices would need a copy and a reorder on every call.
//!
//! Euler angles are yaw-pitch-roll, intrinsic Z-Y-X, in radians: R = Rz(yaw) Ry(pitch) Rx(roll),
//! the reading of the paper's start attitude (-45 deg, -25 deg, 0 deg) given in NOTES.md.
//!
//! Functions that take a quaternion accept any 4-vector expression, e.g. `x.segment<4>(kQuat)`.
//! Unless stated, inputs are assumed unit; nothing here allocates or throws.

#include <cmath>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

using Quat = Eigen::Vector4d;  //!< (w, x, y, z), body to target

//! The identity attitude (body axes aligned with the target axes).
inline Quat quat_identity() noexcept { return Quat(1.0, 0.0, 0.0, 0.0); }

//! Hamilton product a ⊗ b: apply b first, then a (R(a ⊗ b) = R(a) R(b)).
inline Quat quat_multiply(const Quat& a, const Quat& b) noexcept {
  return Quat(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

//! Conjugate (the inverse of a unit quaternion).
inline Quat quat_conjugate(const Quat& q) noexcept { return Quat(q[0], -q[1], -q[2], -q[3]); }

//! q / |q|; returns the identity for a zero or non-finite input.
inline Quat quat_normalized(const Quat& q) noexcept {
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return quat_identity();
  return q / n;
}

//! Rotation matrix R(q), body to target (v_T = R v_B). This is Θᵀ(q) of eq. (2).
inline Eigen::Matrix3d rotation_matrix(const Quat& q) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y);
  return r;
}

//! R(q) v without building the matrix: v + 2w (qv × v) + 2 qv × (qv × v).
inline Eigen::Vector3d rotate(const Quat& q, const Eigen::Vector3d& v) noexcept {
  const Eigen::Vector3d qv = q.tail<3>();
  const Eigen::Vector3d t = 2.0 * qv.cross(v);
  return v + q[0] * t + qv.cross(t);
}

//! Quaternion from yaw, pitch, roll (rad), intrinsic Z-Y-X: q = qz(yaw) ⊗ qy(pitch) ⊗ qx(roll).
inline Quat quat_from_euler_zyx_rad(double yaw_rad, double pitch_rad, double roll_rad) noexcept {
  const double cy = std::cos(0.5 * yaw_rad), sy = std::sin(0.5 * yaw_rad);
  const double cp = std::cos(0.5 * pitch_rad), sp = std::sin(0.5 * pitch_rad);
  const double cr = std::cos(0.5 * roll_rad), sr = std::sin(0.5 * roll_rad);
  return Quat(cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
              cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr);
}

//! (yaw, pitch, roll) in rad from a unit quaternion, the inverse of quat_from_euler_zyx_rad.
//! pitch is in [-pi/2, pi/2]; yaw and roll in (-pi, pi]. At pitch = ±pi/2 (gimbal lock) only
//! yaw - roll (pitch +pi/2) or yaw + roll (pitch -pi/2) is defined: roll is set to 0 there and
//! yaw = 2 atan2(z, w) carries the whole rotation about the vertical (both signs, from
//! q = qz(yaw) ⊗ qy(±pi/2) ⊗ qx(0)). The branch is taken when cos(pitch) < 1e-7, where the
//! regular formulas' atan2 of two rounding-level numbers would be meaningless; on either side
//! quat_from_euler_zyx_rad of the result reproduces the rotation to about 1e-7 rad.
//! cos(pitch) comes from the first column of R (hypot of R00, R10), which keeps its digits
//! near the singularity where 1 - sin(pitch) does not.
inline Eigen::Vector3d euler_zyx_rad_from_quat(const Quat& q) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1.0 - 2.0 * (y * y + z * z);  // cos(pitch) cos(yaw)
  const double r10 = 2.0 * (w * z + x * y);        // cos(pitch) sin(yaw)
  const double s = std::fmax(-1.0, std::fmin(1.0, 2.0 * (w * y - z * x)));  // sin(pitch)
  const double cp = std::hypot(r00, r10);
  if (cp < 1e-7) {
    double yaw = 2.0 * std::atan2(z, w);
    if (yaw > kPi) yaw -= 2.0 * kPi;
    if (yaw <= -kPi) yaw += 2.0 * kPi;
    return Eigen::Vector3d(yaw, s > 0.0 ? 0.5 * kPi : -0.5 * kPi, 0.0);
  }
  const double yaw = std::atan2(r10, r00);
  const double pitch = std::atan2(s, cp);
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  return Eigen::Vector3d(yaw, pitch, roll);
}

//! Exponential map: the unit quaternion of the rotation vector phi (axis * angle, rad).
inline Quat quat_from_rotation_vector_rad(const Eigen::Vector3d& phi_rad) noexcept {
  const double th = phi_rad.norm();
  const double half = 0.5 * th;
  // sin(th/2)/th, with its series below 1e-4 rad where the quotient loses digits.
  const double k = th < 1e-4 ? 0.5 - th * th / 48.0 : std::sin(half) / th;
  Quat q;
  q[0] = std::cos(half);
  q.tail<3>() = k * phi_rad;
  return q;
}

//! Logarithm map: the rotation vector (rad) of a unit quaternion, angle in [0, pi]. q and -q give
//! the same result (the shorter of the two rotations is taken).
inline Eigen::Vector3d rotation_vector_rad(const Quat& q) noexcept {
  const double sgn = q[0] < 0.0 ? -1.0 : 1.0;
  const double w = sgn * q[0];
  const Eigen::Vector3d v = sgn * q.tail<3>();
  const double n = v.norm();
  // angle / sin(angle/2) = 2 atan2(n, w) / n; its limit for n -> 0 is 2 / w.
  const double k = n < 1e-9 ? 2.0 / w : 2.0 * std::atan2(n, w) / n;
  return k * v;
}

//! Attitude error as a rotation vector (rad): phi = log(q_goal* ⊗ q), so q = q_goal ⊗ exp(phi).
//! phi is expressed in the goal body frame (equal to the current body frame to first order), and
//! for small errors phi' ≈ omega_B - omega_goal_B. |phi| is the rotation angle between the two.
inline Eigen::Vector3d attitude_error_rad(const Quat& q, const Quat& q_goal) noexcept {
  return rotation_vector_rad(quat_multiply(quat_conjugate(q_goal), q));
}

//! Rotation angle (rad, in [0, pi]) between two attitudes: the geodesic distance on SO(3).
inline double attitude_angle_rad(const Quat& a, const Quat& b) noexcept {
  const Quat d = quat_multiply(quat_conjugate(a), b);
  return 2.0 * std::atan2(d.tail<3>().norm(), std::fabs(d[0]));
}

}  // namespace sbmpo::spacecraft
