#pragma once
//! @file navigation.hpp
//! The navigation of a closed-loop simulation as a pluggable model, and the default one.
//!
//! A Navigation model produces guidance's estimate of the relative state from the truth, once
//! per control step (and at the replans, which fall on control steps). The interface, checked by
//! `check_navigation`:
//! @code
//! struct MyNavigation {
//!   // New run: draw from the navigation's own stream
//!   // (random.hpp: stream_seed(run_seed, RandomStream::Navigation)).
//!   void reset(std::uint64_t stream_seed);
//!   // The estimate at t_s of the true state x_T (target frame T, state.hpp layout); called
//!   // with non-decreasing t_s. A time-correlated model (Gauss-Markov) keeps its error state.
//!   State estimate(const State& x_T, double t_s);
//! };
//! @endcode
//! estimate() should be noexcept and allocation-free. Its quaternion must be unit.
//!
//! `WhiteNoiseNavigation` is the default: independent zero-mean Gaussian errors at every call
//! (position m and velocity m/s in T, attitude as a small rotation about the body axes rad, body
//! rate rad/s), 12 draws per call.

#include <cstdint>
#include <random>
#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/flight/random.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

namespace detail::flight {
template <class N, class = void>
struct navigation_shape : std::false_type {};
template <class N>
struct navigation_shape<N, std::void_t<decltype(std::declval<N&>().reset(std::uint64_t{0})),
                                       decltype(State(std::declval<N&>().estimate(std::declval<const State&>(), 0.0)))>>
    : std::true_type {};
}  // namespace detail::flight

//! True when N has the Navigation interface (file comment).
template <class N>
struct check_navigation : detail::flight::navigation_shape<N> {};

//! x with errors: r and v in T, the attitude turned by a body-axes rotation vector, omega in B
//! (the quaternion kept on the hemisphere q_w >= 0).
inline State perturb_state(const State& x, const Eigen::Vector3d& dr_m, const Eigen::Vector3d& dv_mps,
                           const Eigen::Vector3d& dphi_rad, const Eigen::Vector3d& dw_radps) noexcept {
  State y = x;
  y.segment<3>(kPos) += dr_m;
  y.segment<3>(kVel) += dv_mps;
  Quat q = quat_normalized(quat_multiply(x.segment<4>(kQuat), quat_from_rotation_vector_rad(dphi_rad)));
  if (q[0] < 0.0) q = -q;
  y.segment<4>(kQuat) = q;
  y.segment<3>(kOmega) += dw_radps;
  return y;
}

//! 1-sigma values of a state error, per axis (rad, not deg).
struct StateSigmas {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double attitude_rad = 0.0;
  double angular_velocity_radps = 0.0;
};

//! x perturbed by Gaussian errors of sigmas `s` drawn from `g` (12 Gaussians, position first).
inline State perturb_gaussian(const State& x, const StateSigmas& s, std::mt19937_64& g) noexcept {
  const Eigen::Vector3d dr = gaussian3(g, s.position_m);
  const Eigen::Vector3d dv = gaussian3(g, s.velocity_mps);
  const Eigen::Vector3d dphi = gaussian3(g, s.attitude_rad);
  const Eigen::Vector3d dw = gaussian3(g, s.angular_velocity_radps);
  return perturb_state(x, dr, dv, dphi, dw);
}

//! The default navigation (file comment).
class WhiteNoiseNavigation {
 public:
  WhiteNoiseNavigation() = default;
  explicit WhiteNoiseNavigation(const StateSigmas& sigmas) noexcept : sigmas_(sigmas) {}

  void reset(std::uint64_t stream_seed) noexcept { g_.seed(stream_seed); }
  State estimate(const State& x_T, double /*t_s*/) noexcept { return perturb_gaussian(x_T, sigmas_, g_); }
  const StateSigmas& sigmas() const noexcept { return sigmas_; }

 private:
  StateSigmas sigmas_{};
  std::mt19937_64 g_{};
};

}  // namespace sbmpo::spacecraft
