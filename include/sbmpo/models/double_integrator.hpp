#pragma once
//! @file double_integrator.hpp
//! The N-axis double integrator x'' = a with per-axis asymmetric acceleration bounds
//! -a_lo[i] <= a[i] <= a_hi[i]. A reference model for tests and for the 1-D cases of the
//! rendezvous heuristics.
//!
//! State (2N): position [m] (0..N-1), velocity [m/s] (N..2N-1). Control (N): acceleration [m/s^2].

#include <Eigen/Core>
#include <cmath>

#include "sbmpo/models/bang_bang.hpp"

namespace sbmpo::models {

template <int N>
struct DoubleIntegrator {
  static_assert(N >= 1 && N <= 8, "DoubleIntegrator supports 1 to 8 axes");
  using State = Eigen::Matrix<double, 2 * N, 1>;
  using Control = Eigen::Matrix<double, N, 1>;

  Control a_lo = Control::Ones();  //!< deceleration bound magnitude per axis, m/s^2 (> 0)
  Control a_hi = Control::Ones();  //!< acceleration bound per axis, m/s^2 (> 0)
  Control pos_min = Control::Constant(-1e9);  //!< position box, m
  Control pos_max = Control::Constant(1e9);

  //! Exact propagation under a constant acceleration (RK4 is exact here too).
  static State step(const State& x, const Control& u, double dt) noexcept {
    State n;
    for (int i = 0; i < N; ++i) {
      n[i] = x[i] + x[N + i] * dt + 0.5 * u[i] * dt * dt;
      n[N + i] = x[N + i] + u[i] * dt;
    }
    return n;
  }
  //! dx/dt, for the generic integrators.
  static State derivative(const State& x, const Control& u) noexcept {
    State d;
    d.template head<N>() = x.template tail<N>();
    d.template tail<N>() = u;
    return d;
  }

  bool is_valid(const State& x) const noexcept {
    for (int i = 0; i < 2 * N; ++i)
      if (!std::isfinite(x[i])) return false;
    for (int i = 0; i < N; ++i)
      if (x[i] < pos_min[i] || x[i] > pos_max[i]) return false;
    return true;
  }
  //! The position along one axis is a parabola over the step, so its extremes over the step are
  //! at the ends or at the vertex: checking those three points checks the whole edge.
  bool propagate(const State& x, const Control& u, double dt, State& next) const noexcept {
    next = step(x, u, dt);
    if (!is_valid(next)) return false;
    for (int i = 0; i < N; ++i) {
      if (u[i] != 0.0) {
        const double tv = -x[N + i] / u[i];
        if (tv > 0.0 && tv < dt) {
          const double pv = x[i] + x[N + i] * tv + 0.5 * u[i] * tv * tv;
          if (pv < pos_min[i] || pv > pos_max[i]) return false;
        }
      }
    }
    return true;
  }
};

//! Minimum-time heuristic, eq. (6) of Francis et al. with asymmetric bounds: the largest per-axis
//! bang-bang time to reach the goal position and velocity. Admissible for this model because the
//! axes are independent and each must reach its goal: the total time is at least the slowest
//! axis's own optimum.
template <int N>
struct DoubleIntegratorMinTime {
  using State = typename DoubleIntegrator<N>::State;
  using Control = typename DoubleIntegrator<N>::Control;
  State goal = State::Zero();
  Control a_lo = Control::Ones();
  Control a_hi = Control::Ones();

  double operator()(const State& x) const noexcept {
    double t = 0.0;
    for (int i = 0; i < N; ++i) {
      const double ti =
          bang_bang_min_time(x[i], x[N + i], goal[i], goal[N + i], a_lo[i], a_hi[i]);
      if (ti > t) t = ti;
    }
    return t;
  }
};

//! h = 0: turns A* into Dijkstra's search (uniform-cost search).
struct ZeroHeuristic {
  template <class State>
  double operator()(const State&) const noexcept {
    return 0.0;
  }
};

}  // namespace sbmpo::models
