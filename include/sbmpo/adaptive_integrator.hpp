#pragma once
//! @file adaptive_integrator.hpp
//! An adaptive-step embedded Runge-Kutta integrator: Dormand-Prince 5(4) (Dormand & Prince,
//! J. Comput. Appl. Math. 6(1), 1980), generic over a fixed-size Eigen column vector state.
//! It is the truth's integrator (spacecraft/sim/), deliberately not the planner's fixed-step
//! RK4 (integrators.hpp), so that a plan is not flown through the numerics it was made with.
//!
//! One step of h from (t, x) takes the seven stages k1..k7 of the Dormand-Prince tableau; the
//! fifth-order solution x5 (whose weights are the seventh stage's row, so k7 = f(t + h, x5) is
//! the next step's k1: "first same as last") is kept, and the difference to the embedded
//! fourth-order solution estimates the local error e. The step is accepted when
//!
//!   err = max_i |e_i| / (abs_tol_i + rel_tol * max(|x_i|, |x5_i|)) <= 1,
//!
//! and the next step is h * clamp(safety * err^(-1/5), min_factor, max_factor) (after a
//! rejection the factor is at most 1). A step that would pass t1 is shortened to land on t1
//! exactly; the step the controller proposed is returned as the hint for the next call, so a
//! short interval does not shrink the steps of the next one.
//!
//! `f(t, x)` returns dx/dt (a State or an expression convertible to one). Everything is
//! fixed-size and on the stack: no allocation, no exceptions (a failure is a status). The
//! result depends on the inputs alone (no clock, no global state), so it is deterministic.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

namespace sbmpo {

//! Settings of dormand_prince_integrate(). Defaults suit smooth problems in double precision.
struct AdaptiveOptions {
  double rel_tol = 1e-10;       //!< relative local error tolerance per step (> 0)
  int max_steps = 100000;       //!< accepted + rejected steps per call, at most (>= 1)
  //! Smallest step, in the units of t (> 0): a step that must shrink below it fails with
  //! StepTooSmall. 0: 1e-13 times max(1, |t1|).
  double min_step = 0.0;
  double max_step = std::numeric_limits<double>::infinity();  //!< largest step (> 0)
  double safety = 0.9;          //!< step-size safety factor, in (0, 1)
  double min_factor = 0.2;      //!< the step shrinks by at most this factor per step, (0, 1)
  double max_factor = 5.0;      //!< and grows by at most this one, > 1
};

enum class AdaptiveStatus {
  Ok,            //!< x holds the state at t1
  MaxSteps,      //!< max_steps taken before t1: x holds the state where it stopped
  StepTooSmall,  //!< the error control asked for a step below min_step (stiff or singular)
  NonFinite,     //!< the state or the derivative became NaN or infinite
  BadInput,      //!< t1 < t0, a non-finite time or state, or an unusable option
};

inline const char* adaptive_status_name(AdaptiveStatus s) noexcept {
  switch (s) {
    case AdaptiveStatus::Ok: return "ok";
    case AdaptiveStatus::MaxSteps: return "max_steps";
    case AdaptiveStatus::StepTooSmall: return "step_too_small";
    case AdaptiveStatus::NonFinite: return "non_finite";
    case AdaptiveStatus::BadInput: return "bad_input";
  }
  return "unknown";
}

struct AdaptiveReport {
  AdaptiveStatus status = AdaptiveStatus::Ok;
  int accepted = 0;        //!< accepted steps
  int rejected = 0;        //!< rejected steps
  int evaluations = 0;     //!< calls of f
  double t_reached = 0.0;  //!< where x is (t1 when Ok)
  double next_step = 0.0;  //!< the step the controller proposes next (pass it back as the hint)
  bool ok() const noexcept { return status == AdaptiveStatus::Ok; }
};

namespace detail::dopri5 {
//! Keeps a parameter out of template deduction (the state type comes from x alone).
template <class T>
struct Same {
  using type = T;
};
// The Dormand-Prince 5(4) tableau. b5 equals the a7j row; e = b5 - b4 (the error weights).
inline constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
inline constexpr double a21 = 1.0 / 5.0;
inline constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
inline constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
inline constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                        a54 = -212.0 / 729.0;
inline constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                        a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
inline constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                        a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
inline constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                        e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;

//! The weighted max-norm of the error estimate (file comment); NaN propagates as +inf.
template <class State>
double error_norm(const State& err, const State& x0, const State& x1, const State& abs_tol,
                  double rel_tol) noexcept {
  double m = 0.0;
  for (Eigen::Index i = 0; i < err.size(); ++i) {
    const double scale = abs_tol[i] + rel_tol * std::max(std::fabs(x0[i]), std::fabs(x1[i]));
    const double r = std::fabs(err[i]) / scale;
    if (!(r <= m)) m = std::isnan(r) ? std::numeric_limits<double>::infinity() : r;
  }
  return m;
}
}  // namespace detail::dopri5

//! A first step for dormand_prince_integrate() when no hint is known: the step over which an
//! explicit Euler step would change x by about 1 % in the weighted norm (bounded to the span),
//! which the error control then corrects within a few steps.
template <class State>
double dormand_prince_initial_step(const State& x, const State& dxdt, const State& abs_tol,
                                   double rel_tol, double span) noexcept {
  double d0 = 0.0, d1 = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double s = abs_tol[i] + rel_tol * std::fabs(x[i]);
    d0 = std::max(d0, std::fabs(x[i]) / s);
    d1 = std::max(d1, std::fabs(dxdt[i]) / s);
  }
  double h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 * span : 0.01 * d0 / d1;
  if (!(h > 0.0) || !std::isfinite(h)) h = 1e-6 * span;
  return std::min(h, span);
}

//! Integrate dx/dt = f(t, x) from t0 to t1 >= t0, in place on x. `abs_tol` holds one absolute
//! tolerance per component (> 0), `step_hint` the first step to try (<= 0: chosen here).
//! Returns the status, the step counts and the next step to try.
template <class State, class F>
AdaptiveReport dormand_prince_integrate(const F& f, double t0, State& x, double t1,
                                        const typename detail::dopri5::Same<State>::type& abs_tol,
                                        const AdaptiveOptions& o, double step_hint = 0.0) noexcept {
  static_assert(std::is_base_of<Eigen::MatrixBase<State>, State>::value && State::ColsAtCompileTime == 1 &&
                    State::RowsAtCompileTime != Eigen::Dynamic,
                "dormand_prince_integrate: State must be a fixed-size Eigen column vector");
  using namespace detail::dopri5;
  AdaptiveReport rep;
  rep.t_reached = t0;
  rep.next_step = step_hint;
  const bool options_ok = o.rel_tol > 0.0 && o.max_steps >= 1 && o.min_step >= 0.0 && o.max_step > 0.0 &&
                          o.safety > 0.0 && o.safety < 1.0 && o.min_factor > 0.0 && o.min_factor < 1.0 &&
                          o.max_factor > 1.0 && (abs_tol.array() > 0.0).all();
  if (!options_ok || !std::isfinite(t0) || !std::isfinite(t1) || !(t1 >= t0) || !x.allFinite()) {
    rep.status = AdaptiveStatus::BadInput;
    return rep;
  }
  if (t1 == t0) return rep;
  const double span = t1 - t0;
  const double h_min = o.min_step > 0.0 ? o.min_step : 1e-13 * std::max(1.0, std::fabs(t1));

  State k1 = f(t0, x);
  ++rep.evaluations;
  if (!k1.allFinite()) {
    rep.status = AdaptiveStatus::NonFinite;
    return rep;
  }
  double h = step_hint > 0.0 && std::isfinite(step_hint)
                 ? step_hint
                 : dormand_prince_initial_step(x, k1, abs_tol, o.rel_tol, span);
  h = std::min(h, o.max_step);
  double t = t0;
  bool last_rejected = false;
  while (rep.accepted + rep.rejected < o.max_steps) {
    const double remaining = t1 - t;
    // Land on t1 exactly: take the rest when it is within 1e-9 of a step of it.
    const bool final_step = h >= remaining * (1.0 - 1e-9);
    const double hs = final_step ? remaining : h;
    const State k2 = f(t + c2 * hs, State(x + hs * (a21 * k1)));
    const State k3 = f(t + c3 * hs, State(x + hs * (a31 * k1 + a32 * k2)));
    const State k4 = f(t + c4 * hs, State(x + hs * (a41 * k1 + a42 * k2 + a43 * k3)));
    const State k5 = f(t + c5 * hs, State(x + hs * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const State k6 = f(t + hs, State(x + hs * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const State x5 = x + hs * (a71 * k1 + a73 * k3 + a74 * k4 + a75 * k5 + a76 * k6);
    const State k7 = f(t + hs, x5);
    rep.evaluations += 6;
    const State err = hs * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    const double en = error_norm(err, x, x5, abs_tol, o.rel_tol);
    if (en <= 1.0 && x5.allFinite() && k7.allFinite()) {
      ++rep.accepted;
      x = x5;
      k1 = k7;
      t = final_step ? t1 : t + hs;
      double fac = en > 0.0 ? o.safety * std::pow(en, -0.2) : o.max_factor;
      fac = std::min(o.max_factor, std::max(o.min_factor, fac));
      if (last_rejected) fac = std::min(fac, 1.0);
      // The proposal from a shortened final step would understate the step the problem allows.
      const double proposed = std::min(o.max_step, std::max(hs * fac, final_step ? std::min(h, hs * o.max_factor) : 0.0));
      last_rejected = false;
      rep.t_reached = t;
      rep.next_step = proposed;
      if (final_step) return rep;
      h = proposed;
    } else {
      ++rep.rejected;
      last_rejected = true;
      double fac = std::isfinite(en) ? o.safety * std::pow(en, -0.2) : o.min_factor;
      fac = std::min(1.0, std::max(o.min_factor, fac));
      h = hs * fac;
      if (h < h_min) {
        rep.status = std::isfinite(en) ? AdaptiveStatus::StepTooSmall : AdaptiveStatus::NonFinite;
        rep.next_step = h;
        return rep;
      }
    }
  }
  rep.status = AdaptiveStatus::MaxSteps;
  rep.next_step = h;
  return rep;
}

}  // namespace sbmpo
