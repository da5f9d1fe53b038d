#pragma once
//! @file unicycle.hpp
//! The 2-D kinematic robot of eq. (1) of Francis et al., with circular obstacles:
//!   x_{k+1} = x_k + v_t cos(theta_{k+1}) dT,  y_{k+1} = y_k + v_t sin(theta_{k+1}) dT,
//!   theta_{k+1} = theta_k + v_theta dT.
//! State (3): x [m], y [m], theta [rad] (world frame). Control (2): v_t [m/s], v_theta [rad/s].
//!
//! Under eq. (1) the robot moves along the straight segment between consecutive positions, so
//! the exact segment-to-circle distance checks the whole edge.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

#include "sbmpo/params.hpp"

namespace sbmpo::models {

struct Circle {
  double x_m = 0.0, y_m = 0.0, radius_m = 0.0;
};

struct Unicycle {
  using State = Eigen::Vector3d;
  using Control = Eigen::Vector2d;
  static constexpr int kMaxObstacles = 64;

  std::array<Circle, kMaxObstacles> obstacles{};  //!< fixed capacity: no allocation
  int obstacle_count = 0;
  double robot_radius_m = 0.0;
  double x_min_m = -1e9, x_max_m = 1e9, y_min_m = -1e9, y_max_m = 1e9;

  bool add_obstacle(const Circle& c) noexcept {
    if (obstacle_count >= kMaxObstacles || !(c.radius_m >= 0.0)) return false;
    obstacles[static_cast<std::size_t>(obstacle_count++)] = c;
    return true;
  }

  //! Eq. (1): one step of length dT.
  static State step(const State& x, const Control& u, double dt) noexcept {
    const double th = x[2] + u[1] * dt;
    return State(x[0] + u[0] * std::cos(th) * dt, x[1] + u[0] * std::sin(th) * dt, th);
  }

  bool point_free(double px, double py) const noexcept {
    if (!(px >= x_min_m && px <= x_max_m && py >= y_min_m && py <= y_max_m)) return false;
    for (int i = 0; i < obstacle_count; ++i) {
      const Circle& c = obstacles[static_cast<std::size_t>(i)];
      const double r = c.radius_m + robot_radius_m;
      const double dx = px - c.x_m, dy = py - c.y_m;
      if (dx * dx + dy * dy <= r * r) return false;
    }
    return true;
  }
  //! True when the segment (ax,ay)-(bx,by) keeps the robot clear of every obstacle.
  bool segment_free(double ax, double ay, double bx, double by) const noexcept {
    if (!point_free(ax, ay) || !point_free(bx, by)) return false;
    const double ex = bx - ax, ey = by - ay;
    const double len2 = ex * ex + ey * ey;
    for (int i = 0; i < obstacle_count; ++i) {
      const Circle& c = obstacles[static_cast<std::size_t>(i)];
      double s = len2 > 0.0 ? ((c.x_m - ax) * ex + (c.y_m - ay) * ey) / len2 : 0.0;
      s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
      const double dx = ax + s * ex - c.x_m, dy = ay + s * ey - c.y_m;
      const double r = c.radius_m + robot_radius_m;
      if (dx * dx + dy * dy <= r * r) return false;
    }
    return true;
  }

  bool is_valid(const State& x) const noexcept {
    return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) &&
           point_free(x[0], x[1]);
  }
  bool propagate(const State& x, const Control& u, double dt, State& next) const noexcept {
    next = step(x, u, dt);
    return segment_free(x[0], x[1], next[0], next[1]);
  }
};

//! Cost = distance travelled in the plane, m (exact for eq. (1): straight segments).
struct PlanarPathLength {
  template <class State, class Control>
  double operator()(const State& a, const Control&, const State& b, double) const noexcept {
    return std::hypot(b[0] - a[0], b[1] - a[1]);
  }
};

//! h = straight-line distance to the goal disc's edge, m. Admissible for PlanarPathLength.
struct PlanarDistanceHeuristic {
  double goal_x_m = 0.0, goal_y_m = 0.0, goal_radius_m = 0.0;
  template <class State>
  double operator()(const State& x) const noexcept {
    const double d = std::hypot(x[0] - goal_x_m, x[1] - goal_y_m) - goal_radius_m;
    return d > 0.0 ? d : 0.0;
  }
};

//! Goal = within goal_radius_m of the goal position, any heading.
struct PlanarDiscGoal {
  double goal_x_m = 0.0, goal_y_m = 0.0, goal_radius_m = 0.1;
  template <class State>
  bool contains(const State& x) const noexcept {
    return std::hypot(x[0] - goal_x_m, x[1] - goal_y_m) <= goal_radius_m;
  }
};

//! The scenario used for the comparison of the paper's Figure 2 and Table 1. The paper gives no
//! start, goal or obstacles, so these are our own choice: a 10 m x 10 m field, start at
//! (1, 1) heading +x, goal disc of radius 0.2 m at (6.5, 6.0), and three circular obstacles
//! across the straight line. The straight-line distance is 7.43 m.
struct Table1Scenario {
  Unicycle model;
  Eigen::Vector3d start{1.0, 1.0, 0.0};
  PlanarDiscGoal goal{6.5, 6.0, 0.2};
  double v_max_mps = 1.0;       //!< forward speed bound, 0 <= v_t <= v_max
  double w_max_radps = 1.2;     //!< turn-rate bound, |v_theta| <= w_max
  double step_s = 0.5;

  //! The planner settings used for this scenario everywhere (example, tests, benchmarks):
  //! 12 samples, a weight of 1.1 on the straight-line heuristic (weighted A*: the path is within
  //! 10 % of the sampled graph's optimum), grid cells of 0.1 m and 0.2 rad.
  sbmpo::Params params(std::uint64_t seed = 7) const {
    sbmpo::Params p;
    p.step_s = step_s;
    p.samples_per_expansion = 12;
    p.heuristic_weight = 1.1;
    p.max_iterations = 50000;
    p.max_nodes = 200000;
    p.seed = seed;
    p.grid(0, 0, 0.1).grid(1, 1, 0.1).grid(2, 2, 0.2);
    return p;
  }

  Table1Scenario() {
    model.x_min_m = 0.0;
    model.x_max_m = 10.0;
    model.y_min_m = 0.0;
    model.y_max_m = 10.0;
    model.robot_radius_m = 0.1;
    model.add_obstacle({3.0, 3.2, 0.8});
    model.add_obstacle({5.0, 4.0, 0.5});
    model.add_obstacle({4.5, 6.5, 0.6});
  }
};

}  // namespace sbmpo::models
