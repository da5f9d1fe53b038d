#pragma once
//! @file approach_hermite.hpp
//! The curve the approach rules are checked on between two planner states (approach_constraints.hpp):
//! the cubic Hermite curve of their positions and velocities, the slerp of their attitudes, and
//! bounds of its length, reach and speed from its Bezier control polygon. Eigen only, noexcept.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Cubic Hermite curve of an edge (positions and velocities at its ends, s in [0, 1]) and the
//! slerp of its attitudes.
struct EdgeHermite {
  Eigen::Vector3d p0, p1, m0, m1;  // m = v dt
  double dt;
  Eigen::Quaterniond q0, q1;
  EdgeHermite(const State& a, const State& b, double dt_s) noexcept
      : p0(a.segment<3>(kPos)), p1(b.segment<3>(kPos)), m0(a.segment<3>(kVel) * dt_s),
        m1(b.segment<3>(kVel) * dt_s), dt(dt_s),
        q0(a[kQuat], a[kQuat + 1], a[kQuat + 2], a[kQuat + 3]),
        q1(b[kQuat], b[kQuat + 1], b[kQuat + 2], b[kQuat + 3]) {
    q0.normalize();
    q1.normalize();
  }
  Eigen::Vector3d position(double s) const noexcept {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  }
  Eigen::Vector3d velocity(double s) const noexcept {
    const double s2 = s * s;
    return ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / dt;
  }
  Eigen::Vector4d attitude(double s) const noexcept {
    const Eigen::Quaterniond q = q0.slerp(s, q1);
    return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  }
  //! An upper bound of the curve's length: its speed is bounded by the control points' hull.
  double length_bound() const noexcept {
    // Bezier control points b0 = p0, b1 = p0 + m0/3, b2 = p1 - m1/3, b3 = p1: length <= polygon.
    const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
    return (b1 - p0).norm() + (b2 - b1).norm() + (p1 - b2).norm();
  }
  //! Largest distance of the curve from p0 (hull bound) and largest speed bound (m/s).
  double reach_from_start() const noexcept {
    const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
    return std::fmax(std::fmax((b1 - p0).norm(), (b2 - p0).norm()), (p1 - p0).norm());
  }
  double speed_bound() const noexcept {
    // The derivative is a quadratic Bezier with control points 3(b1-b0), 3(b2-b1), 3(b3-b2).
    const Eigen::Vector3d b1 = p0 + m0 / 3.0, b2 = p1 - m1 / 3.0;
    return 3.0 * std::fmax(std::fmax((b1 - p0).norm(), (b2 - b1).norm()), (p1 - b2).norm()) / dt;
  }
};


}  // namespace sbmpo::spacecraft
