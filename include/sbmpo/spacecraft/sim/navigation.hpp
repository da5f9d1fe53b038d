#pragma once
//! @file navigation.hpp
//! Navigation errors that persist: a Navigation (flight/navigation.hpp, the interface
//! simulate_run flies) whose error on each of its 12
//! channels (position m and velocity m/s per axis of T, attitude rad as a rotation vector about
//! the body axes, body rate rad/s per body axis) is a first-order Gauss-Markov process plus,
//! optionally, a constant bias drawn once per run.
//!
//! Gauss-Markov with standard deviation sigma and correlation time tau (the stationary solution
//! of de/dt = −e / tau + white noise): its autocorrelation is sigma² exp(−|dt| / tau), and its
//! exact discretisation between two samples dt apart is
//!   e_{k+1} = phi e_k + sigma sqrt(1 − phi²) w_k,   phi = exp(−dt / tau),  w_k ~ N(0, 1),
//! so any sampling (the control rate, or irregular) has the stationary variance sigma² and the
//! right correlation. The first sample is drawn from the stationary law N(0, sigma²). tau = 0
//! is white noise (a fresh N(0, sigma²) at every call, today's model); tau = +inf a constant.
//! Two calls at the same time see the same error (phi = 1, no new noise) except with tau = 0.
//! The bias: b ~ N(0, sigma²) per channel, the same sigmas, drawn at reset(); the total error
//! is e + b, of variance 2 sigma² over runs when the bias is on.
//!
//! Range-scaled errors (optional, range_reference_m > 0): a relative navigation sensor (lidar,
//! camera) measures the target better the closer it is, its error roughly proportional to the
//! range. The position and velocity errors (process and bias alike) are then multiplied by
//!   k(rho) = min(1, max(range_floor, rho / range_reference_m)),   rho = |r_T| (true range to
//! the target's centre, the frame's origin),
//! so the sigmas above are those at and beyond the reference range, and the errors shrink
//! towards the port down to the floor fraction. The attitude and rate errors (the chaser's own
//! star tracker and gyros) are not scaled. The draws are the same with and without it.
//!
//! The estimate is the truth with these errors (flight/navigation.hpp's perturb_state: r, v in
//! T plus the errors, q turned by the body-axes rotation vector, omega plus the rate error).
//!
//! Reproducible from the seed: std::mt19937_64 and the Box-Muller Gaussians of
//! flight/random.hpp. reset(stream_seed) (simulate_run passes stream_seed(run,
//! RandomStream::Navigation)) seeds the process noise with stream_seed itself and draws the 12
//! biases (whether the bias is on or not) from a second generator seeded
//! splitmix64(stream_seed ^ kBiasStream); every estimate() then draws 12 process numbers, in the
//! channel order above (the first one the stationary sample). So with tau = 0 and no bias this
//! model IS WhiteNoiseNavigation (flight/navigation.hpp) bit for bit: the same draws in the same
//! order, sigma w each.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Core>

#include "sbmpo/spacecraft/flight/navigation.hpp"
#include "sbmpo/spacecraft/flight/random.hpp"

namespace sbmpo::spacecraft::sim {

//! One scalar first-order Gauss-Markov process sampled at arbitrary times (file comment).
struct GaussMarkov {
  double sigma = 0.0;          //!< stationary standard deviation (>= 0)
  double correlation_s = 0.0;  //!< tau, s (0: white; +inf: constant)

  //! phi and sqrt(1 − phi²) for a step of dt_s >= 0, with expm1 so that short steps keep
  //! their digits.
  void coefficients(double dt_s, double& phi, double& gain) const noexcept {
    if (correlation_s == 0.0) {
      phi = 0.0;
      gain = 1.0;
      return;
    }
    if (!(dt_s > 0.0) || std::isinf(correlation_s)) {
      phi = 1.0;
      gain = 0.0;
      return;
    }
    const double x = dt_s / correlation_s;
    phi = std::exp(-x);
    gain = std::sqrt(-std::expm1(-2.0 * x));
  }
  //! The next sample dt_s after `e`, given a standard normal w.
  double step(double e, double dt_s, double w) const noexcept {
    double phi = 0.0, gain = 0.0;
    coefficients(dt_s, phi, gain);
    return phi * e + sigma * gain * w;
  }
};

//! The navigation error settings (closed_loop.dispersions in the YAML: navigation_position_m
//! and the three others are the sigmas; navigation_correlation_s sets all four correlation
//! times; navigation_bias the bias). SI: m, m/s, rad, rad/s, s.
struct NavigationOptions {
  double position_m = 0.0, velocity_mps = 0.0, attitude_rad = 0.0, angular_velocity_radps = 0.0;
  double position_correlation_s = 0.0, velocity_correlation_s = 0.0, attitude_correlation_s = 0.0,
         angular_velocity_correlation_s = 0.0;
  bool bias = false;
  //! Range scaling (file comment): the range, m, at and beyond which the position and velocity
  //! sigmas apply in full; 0: no scaling (the default).
  double range_reference_m = 0.0;
  double range_floor = 0.1;  //!< the least scale of the range-scaled errors, in [0, 1]

  //! The scale of the position and velocity errors at true range rho_m (file comment).
  double range_scale(double rho_m) const noexcept {
    if (!(range_reference_m > 0.0)) return 1.0;
    return std::fmin(1.0, std::fmax(range_floor, rho_m / range_reference_m));
  }

  void set_correlation_s(double tau_s) noexcept {
    position_correlation_s = velocity_correlation_s = attitude_correlation_s = angular_velocity_correlation_s = tau_s;
  }
  //! nullptr, or the YAML key of the first bad setting (sigmas finite >= 0, correlation >= 0).
  const char* validate() const noexcept {
    const double s[4] = {position_m, velocity_mps, attitude_rad, angular_velocity_radps};
    const char* sk[4] = {"closed_loop.dispersions.navigation_position_m", "closed_loop.dispersions.navigation_velocity_mps",
                         "closed_loop.dispersions.navigation_attitude_deg",
                         "closed_loop.dispersions.navigation_angular_velocity_deg_s"};
    for (int i = 0; i < 4; ++i)
      if (!(s[i] >= 0.0) || !std::isfinite(s[i])) return sk[i];
    const double c[4] = {position_correlation_s, velocity_correlation_s, attitude_correlation_s,
                         angular_velocity_correlation_s};
    for (double v : c)
      if (!(v >= 0.0)) return "closed_loop.dispersions.navigation_correlation_s";
    if (!(range_reference_m >= 0.0) || !std::isfinite(range_reference_m))
      return "closed_loop.dispersions.navigation_range_reference_m";
    if (!(range_floor >= 0.0 && range_floor <= 1.0)) return "closed_loop.dispersions.navigation_range_floor";
    return nullptr;
  }
};

//! The 12 channels' errors: position (0..2), velocity (3..5), attitude (6..8), rate (9..11).
using NavigationError = Eigen::Matrix<double, 12, 1>;

//! Gauss-Markov navigation with a per-run bias (file comment). Meets check_navigation.
class GaussMarkovNavigation {
 public:
  explicit GaussMarkovNavigation(const NavigationOptions& options = NavigationOptions{}, std::uint64_t seed = 1) noexcept
      : opt_(options) {
    const double s[4] = {opt_.position_m, opt_.velocity_mps, opt_.attitude_rad, opt_.angular_velocity_radps};
    const double c[4] = {opt_.position_correlation_s, opt_.velocity_correlation_s, opt_.attitude_correlation_s,
                         opt_.angular_velocity_correlation_s};
    for (int i = 0; i < 12; ++i) channel_[i] = GaussMarkov{s[i / 3], c[i / 3]};
    reset(seed);
  }

  //! The bias generator's offset from the navigation's stream seed (file comment).
  static constexpr std::uint64_t kBiasStream = 0x62696173ULL;

  //! A new run: reseed the process noise, draw the bias (file comment).
  void reset(std::uint64_t stream_seed) noexcept {
    rng_.seed(stream_seed);
    std::mt19937_64 b(splitmix64(stream_seed ^ kBiasStream));
    for (int i = 0; i < 12; ++i) bias_[i] = channel_[i].sigma * gaussian(b);
    if (!opt_.bias) bias_.setZero();
    markov_.setZero();
    started_ = false;
    last_t_ = 0.0;
  }

  //! The error at t_s (advancing the processes from the last call's time), without the state.
  const NavigationError& sample(double t_s) noexcept {
    if (started_) {
      const double dt = t_s > last_t_ ? t_s - last_t_ : 0.0;
      for (int i = 0; i < 12; ++i) markov_[i] = channel_[i].step(markov_[i], dt, gaussian(rng_));
      if (t_s > last_t_) last_t_ = t_s;
    } else {  // the first sample: the stationary law
      for (int i = 0; i < 12; ++i) markov_[i] = channel_[i].sigma * gaussian(rng_);
      started_ = true;
      last_t_ = t_s;
    }
    error_ = markov_ + bias_;
    return error_;
  }

  //! The truth with the errors at t_s, those of position and velocity scaled by the true range
  //! (NavigationOptions::range_scale; 1 without range scaling).
  State estimate(const State& truth, double t_s) noexcept {
    sample(t_s);
    const double k = opt_.range_scale(truth.segment<3>(kPos).norm());
    if (k != 1.0) error_.head<6>() *= k;
    const NavigationError& e = error_;
    return perturb_state(truth, e.segment<3>(0), e.segment<3>(3), e.segment<3>(6), e.segment<3>(9));
  }

  const NavigationError& error() const noexcept { return error_; }  //!< the last sample's (as applied)
  const NavigationError& bias() const noexcept { return bias_; }
  const NavigationOptions& options() const noexcept { return opt_; }

 private:
  NavigationOptions opt_;
  GaussMarkov channel_[12];
  NavigationError bias_ = NavigationError::Zero(), markov_ = NavigationError::Zero(), error_ = NavigationError::Zero();
  std::mt19937_64 rng_;
  bool started_ = false;
  double last_t_ = 0.0;
};

static_assert(check_navigation<GaussMarkovNavigation>::value, "GaussMarkovNavigation meets the Navigation interface");

}  // namespace sbmpo::spacecraft::sim
