#pragma once
//! @file trajectory_csv.hpp
//! The trajectory CSV: header `t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz`,
//! SI units, positions and velocities in the target frame, the quaternion scalar first and body
//! to target, omega, thrust (N) and torque (N m) in the body frame. Row i is the state at t_i
//! and the control held over [t_i, t_(i+1)); the last row's control is zero. Every number has
//! 17 significant digits, so replaying the controls from row 0 reproduces every row.

#include <cstdio>
#include <ostream>
#include <string>

namespace sbmpo::io {

inline constexpr const char* kTrajectoryHeader =
    "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz";

//! Round-trip text of a double (%.17g).
inline std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

//! Write the CSV of a trajectory: anything with `times_s`, `states` (13-vectors, state.hpp) and
//! `controls` (6-vectors, controls.size() == states.size() - 1), such as sbmpo::Result.
template <class Trajectory>
void write_trajectory_csv(std::ostream& os, const Trajectory& t) {
  os << kTrajectoryHeader << '\n';
  std::string line;
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    line = g17(i < t.times_s.size() ? t.times_s[i] : 0.0);
    for (int k = 0; k < 13; ++k) {
      line += ',';
      line += g17(t.states[i][k]);
    }
    for (int k = 0; k < 6; ++k) {
      line += ',';
      line += g17(i < t.controls.size() ? t.controls[i][k] : 0.0);
    }
    os << line << '\n';
  }
}

}  // namespace sbmpo::io
