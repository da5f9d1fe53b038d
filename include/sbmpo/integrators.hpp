#pragma once
//! @file integrators.hpp
//! Fixed-step integrators, generic over the state type.
//!
//! `State` must support `State + State`, `double * State` (or `State * double`), and copy.
//! Eigen fixed-size vectors qualify. `f(x, u)` returns dx/dt as a `State` (or an Eigen
//! expression convertible to it). The control `u` is held constant over the whole step
//! (zero-order hold), which is how the planner applies sampled controls.

namespace sbmpo {

//! One classical fourth-order Runge-Kutta step of length h.
template <class State, class Control, class F>
inline State rk4_step(const F& f, const State& x, const Control& u, double h) {
  const State k1 = f(x, u);
  const State k2 = f(State(x + (0.5 * h) * k1), u);
  const State k3 = f(State(x + (0.5 * h) * k2), u);
  const State k4 = f(State(x + h * k3), u);
  return State(x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

//! One explicit (forward) Euler step of length h; first order, for tests and comparison.
template <class State, class Control, class F>
inline State euler_step(const F& f, const State& x, const Control& u, double h) {
  return State(x + h * f(x, u));
}

//! Integrate over dt with `substeps` equal RK4 sub-steps. `post(x)` runs after each sub-step,
//! e.g. to renormalise a quaternion; pass `[](State&) {}` for none.
template <class State, class Control, class F, class Post>
inline State rk4(const F& f, State x, const Control& u, double dt, int substeps, const Post& post) {
  const int n = substeps > 0 ? substeps : 1;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    x = rk4_step(f, x, u, h);
    post(x);
  }
  return x;
}

template <class State, class Control, class F>
inline State rk4(const F& f, const State& x, const Control& u, double dt, int substeps = 1) {
  return rk4(f, x, u, dt, substeps, [](State&) {});
}

//! Integrate over dt with `substeps` explicit Euler sub-steps.
template <class State, class Control, class F>
inline State euler(const F& f, State x, const Control& u, double dt, int substeps = 1) {
  const int n = substeps > 0 ? substeps : 1;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) x = euler_step(f, x, u, h);
  return x;
}

}  // namespace sbmpo
