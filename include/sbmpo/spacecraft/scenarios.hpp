#pragma once
//! @file scenarios.hpp
//! The paper's section IV scenario, and the seeded clutter of its cluttered case (b).
//!
//! The paper places "seven randomly-sized and randomly-positioned spherical objects ... impeding
//! the path toward the target" and does not give them. paper_clutter(seed) is our own rule,
//! documented here so every figure can be reproduced: sphere k's centre lies on the straight
//! start-goal line at fraction t ~ U(0.15, 0.85), pushed off the line by a perpendicular offset of
//! length ~ U(0, 10) m in a uniformly random direction; its radius is ~ U(4, 12) m. A sphere that
//! would come within 5 m of the start or goal position is drawn again. With offsets mostly below
//! the radii, most spheres block the straight line.

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/rng.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The start of section IV: (-101.0, -87.5, -111.2) m in the target frame, at rest, Euler
//! (yaw, pitch, roll) = (-45, -25, 0) deg, intrinsic Z-Y-X.
inline State paper_start_state() {
  State s = State::Zero();
  s.segment<3>(kPos) << -101.0, -87.5, -111.2;
  const double d = 3.14159265358979323846 / 180.0;
  s.segment<4>(kQuat) = quat_from_euler_zyx_rad(-45.0 * d, -25.0 * d, 0.0);
  return s;
}

//! The rendezvous tolerances used by the CLI's defaults, the benchmarks and the examples:
//! 1 m, 0.05 m/s, 5 deg, 0.5 deg/s.
constexpr GoalRegion::Tolerance standard_tolerance() noexcept {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  return GoalRegion::Tolerance{1.0, 0.05, 5.0 * deg, 0.5 * deg};
}

//! Docking grade (the tolerances of SCPToolbox's rendezvous example): 0.1 m, 0.01 m/s, 1 deg,
//! 0.01 deg/s.
constexpr GoalRegion::Tolerance docking_tolerance() noexcept {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  return GoalRegion::Tolerance{0.1, 0.01, 1.0 * deg, 0.01 * deg};
}

//! The paper's goal (the target origin, at rest and aligned) with the given tolerances.
inline GoalRegion paper_goal(const GoalRegion::Tolerance& tolerance = standard_tolerance()) {
  GoalRegion g;
  g.tolerance = tolerance;
  return g;
}

struct SphereObstacle {
  Eigen::Vector3d center_m;  //!< target frame
  double radius_m;
};

//! `count` spheres between `start_m` and `goal_m` by the rule above, from `seed`.
inline std::vector<SphereObstacle> paper_clutter(std::uint64_t seed, int count = 7,
                                                 const Eigen::Vector3d& start_m = Eigen::Vector3d(-101.0, -87.5, -111.2),
                                                 const Eigen::Vector3d& goal_m = Eigen::Vector3d::Zero()) {
  Rng rng(seed);
  const Eigen::Vector3d line = goal_m - start_m;
  const Eigen::Vector3d e = line.normalized();
  // an orthonormal pair across the line
  Eigen::Vector3d a = e.unitOrthogonal();
  Eigen::Vector3d b = e.cross(a);
  std::vector<SphereObstacle> out;
  while (static_cast<int>(out.size()) < count) {
    const double t = 0.15 + 0.70 * rng.uniform01();
    const double off = 10.0 * rng.uniform01();
    const double phi = 2.0 * 3.14159265358979323846 * rng.uniform01();
    const double r = 4.0 + 8.0 * rng.uniform01();
    const Eigen::Vector3d c = start_m + t * line + off * (std::cos(phi) * a + std::sin(phi) * b);
    if ((c - start_m).norm() < r + 5.0 || (c - goal_m).norm() < r + 5.0) continue;
    out.push_back({c, r});
  }
  return out;
}

}  // namespace sbmpo::spacecraft
