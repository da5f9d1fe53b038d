#pragma once
//! @file thrusters.hpp
//! Reaction-control thrusters as they fire: an Actuator (interfaces.hpp) for the six body-axis
//! thrusters of the vehicle (one per axis and sign), on-off, pulse-width modulated over each
//! control period.
//!
//! For body axis k, a command u_k (N) held over a control period of T seconds asks for the
//! impulse D_k = u_k T + c_k (N s), c_k the impulse carried from earlier periods (below). The
//! thruster of the sign of D_k fires at its full thrust F_k for the on-time
//!   tau_k = min(|D_k|, F_k T) / F_k,
//! so the period's mean force is exactly u_k whenever |u_k| <= F_k and the impulse is at least
//! the minimum impulse bit I_min (min_impulse_Ns; equivalently a minimum on-time I_min / F_k).
//! A command beyond F_k saturates (tau_k = T) and the excess is not carried (no wind-up).
//!
//! Below the minimum impulse (|D_k| < I_min), three rules:
//!   - Round (the default): the demand is rounded to the nearer of 0 and I_min: from
//!     |D_k| >= I_min / 2 one minimum impulse fires, and the difference is carried,
//!     c_k = D_k − I_min sign(D_k) (an overshoot the next periods give back); below I_min / 2
//!     nothing fires and c_k = D_k. A sigma-delta modulator: |c_k| <= I_min / 2 at all times,
//!     and for a steady small command the carry averages to zero, so the delivered impulse
//!     neither lags nor leads the commanded one on average;
//!   - Accumulate: nothing fires until the demand reaches I_min, c_k = D_k meanwhile. The
//!     cumulative impulse never differs from the commanded one by more than I_min (it lags by
//!     I_min / 2 on average for a steady small command);
//!   - Drop: nothing fires and c_k = 0: the impulse is lost, as a thruster that ignores pulses
//!     shorter than its minimum on-time.
//! Round and Accumulate keep the mean force (the carry is lost only to saturation or reset()).
//! A demand of I_min or more fires exactly (c_k = 0 after it).
//!
//! Pulse placement within the period (PulseAlignment):
//!   - Centred (the default): on over [(T − tau)/2, (T + tau)/2]. The force's first moment
//!     about the period's middle is zero, as that of the constant command, so the response of
//!     any linear dynamics differs from the throttled one only at second order in T;
//!   - Leading: on over [0, tau] (fire at once, as a simple flight controller does).
//! The pieces are the intervals between the axes' switching times: at most 7 (centred) or 4
//! (leading); kMaxPieces = 7.
//!
//! Noise: each period, each axis that fires delivers F_k (1 + noise · w_k), w_k a standard
//! normal (Box-Muller from closed_loop.hpp, three draws per period whatever fires, from its own
//! std::mt19937_64, so a run is reproduced from the seed). The carry counts the commanded
//! impulse (the controller does not know the noise).
//!
//! min_impulse_Ns = 0 is the throttle (today's actuator): one piece, the command itself, with
//! the noise applied per period and axis as (1 + noise · w_k) u_k.
//!
//! Torque is delivered by reaction wheels, not thrusters: it passes through as commanded in
//! every piece. The dispersions of closed_loop.hpp (thrust scale and misalignment, torque scale)
//! are per-run properties of the same hardware: apply applied_control() to each piece's control.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

#include <Eigen/Core>

#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/sim/interfaces.hpp"

namespace sbmpo::spacecraft::sim {

enum class PulseAlignment { Centred, Leading };
enum class BelowMinimum { Round, Accumulate, Drop };

//! closed_loop.thrusters in the YAML.
struct ThrusterOptions {
  //! Thrust of the thruster pair on each body axis, N (>= 0; 0: the spacecraft's max_thrust_N).
  Eigen::Vector3d thrust_N = Eigen::Vector3d::Zero();
  double min_impulse_Ns = 0.0;   //!< minimum impulse bit, N s (>= 0; 0: throttle)
  double noise = 0.0;            //!< relative 1-sigma of each pulse's thrust, [0, 0.5]
  PulseAlignment alignment = PulseAlignment::Centred;
  BelowMinimum below_minimum = BelowMinimum::Round;

  //! nullptr, or the YAML key of the first bad setting.
  const char* validate() const noexcept {
    for (int k = 0; k < 3; ++k)
      if (!(thrust_N[k] >= 0.0) || !std::isfinite(thrust_N[k])) return "closed_loop.thrusters.thrust_N";
    if (!(min_impulse_Ns >= 0.0) || !std::isfinite(min_impulse_Ns)) return "closed_loop.thrusters.min_impulse_Ns";
    if (!(noise >= 0.0 && noise <= 0.5)) return "closed_loop.thrusters.noise";
    return nullptr;
  }
  //! The same, and the minimum impulse fits in one control period at full thrust on every axis
  //! (I_min <= F_k T): a longer minimum on-time than the period could never be commanded.
  const char* validate_for(const SpacecraftParams& craft, double control_period_s) const noexcept {
    if (const char* e = validate()) return e;
    if (!(control_period_s > 0.0) || !std::isfinite(control_period_s)) return "closed_loop.control_period_s";
    for (int k = 0; k < 3; ++k) {
      const double f = thrust_N[k] > 0.0 ? thrust_N[k] : craft.max_thrust_N[k];
      if (min_impulse_Ns > f * control_period_s) return "closed_loop.thrusters.min_impulse_Ns";
    }
    return nullptr;
  }
};

//! The six on-off thrusters (file comment). Meets check_actuator.
class ThrusterActuator {
 public:
  static constexpr int kMaxPieces = 7;
  using Pieces = ActuatorPieces<kMaxPieces>;

  ThrusterActuator(const ThrusterOptions& options = ThrusterOptions{},
                   const SpacecraftParams& craft = SpacecraftParams{}, std::uint64_t seed = 1) noexcept
      : opt_(options), rng_(seed) {
    for (int k = 0; k < 3; ++k) thrust_N_[k] = opt_.thrust_N[k] > 0.0 ? opt_.thrust_N[k] : craft.max_thrust_N[k];
  }

  //! A new run: reseed the noise and forget the carried impulse.
  void reset(std::uint64_t seed) noexcept {
    rng_.seed(seed);
    carry_Ns_.setZero();
  }

  Pieces apply(const Control& commanded_body, double period_s) noexcept {
    Pieces out;
    Eigen::Vector3d w;
    for (int k = 0; k < 3; ++k) w[k] = opt_.noise * spacecraft::gaussian(rng_);
    if (!(period_s > 0.0) || !std::isfinite(period_s)) return out;
    if (opt_.min_impulse_Ns <= 0.0) {  // throttle
      Control a = commanded_body;
      for (int k = 0; k < 3; ++k) a[kThrust + k] *= 1.0 + w[k];
      out.push(period_s, a);
      return out;
    }
    // On-off: each axis's signed thrust while on, and its on-interval [on, off] in the period.
    std::array<double, 3> force{}, on{}, off{};
    for (int k = 0; k < 3; ++k) {
      const double u = commanded_body[kThrust + k];
      const double d = (std::isfinite(u) ? u * period_s : 0.0) + carry_Ns_[k];
      const double f = thrust_N_[k];
      double fire = std::fabs(d);  // the impulse to fire, N s (>= I_min when it fires at all)
      if (fire < opt_.min_impulse_Ns) {
        const bool round_up = opt_.below_minimum == BelowMinimum::Round && fire >= 0.5 * opt_.min_impulse_Ns;
        if (!round_up) {
          carry_Ns_[k] = opt_.below_minimum == BelowMinimum::Drop ? 0.0 : d;
          continue;
        }
        fire = opt_.min_impulse_Ns;
        carry_Ns_[k] = d - (d > 0.0 ? fire : -fire);
      } else {
        carry_Ns_[k] = 0.0;
      }
      double tau = std::min(fire, f * period_s) / f;
      if (tau > period_s * (1.0 - 1e-12)) tau = period_s;  // no sliver piece beside a full pulse
      force[static_cast<std::size_t>(k)] = (d > 0.0 ? f : -f) * (1.0 + w[k]);
      const double start = opt_.alignment == PulseAlignment::Centred ? 0.5 * (period_s - tau) : 0.0;
      on[static_cast<std::size_t>(k)] = start;
      off[static_cast<std::size_t>(k)] = tau == period_s ? period_s : start + tau;
    }
    // The switching times, sorted; between two of them every thruster is on or off throughout.
    std::array<double, 8> cut{};
    int n = 0;
    cut[static_cast<std::size_t>(n++)] = 0.0;
    cut[static_cast<std::size_t>(n++)] = period_s;
    for (std::size_t k = 0; k < 3; ++k) {
      if (force[k] == 0.0) continue;
      cut[static_cast<std::size_t>(n++)] = on[k];
      cut[static_cast<std::size_t>(n++)] = off[k];
    }
    for (int i = 1; i < n; ++i)  // insertion sort of at most 8 values
      for (int j = i; j > 0 && cut[static_cast<std::size_t>(j)] < cut[static_cast<std::size_t>(j - 1)]; --j)
        std::swap(cut[static_cast<std::size_t>(j)], cut[static_cast<std::size_t>(j - 1)]);
    for (int i = 0; i + 1 < n; ++i) {
      const double a = cut[static_cast<std::size_t>(i)], b = cut[static_cast<std::size_t>(i + 1)];
      if (!(b > a)) continue;
      const double mid = 0.5 * (a + b);
      Control c = Control::Zero();
      for (std::size_t k = 0; k < 3; ++k)
        if (force[k] != 0.0 && on[k] < mid && mid < off[k]) c[kThrust + static_cast<int>(k)] = force[k];
      c.segment<3>(kTorque) = commanded_body.segment<3>(kTorque);
      out.push(b - a, c);
    }
    return out;
  }

  //! The impulse commanded but not yet fired (negative: fired ahead), per body axis, N s:
  //! |c_k| < min_impulse_Ns (Accumulate), <= min_impulse_Ns / 2 (Round), 0 (Drop).
  const Eigen::Vector3d& carried_impulse_Ns() const noexcept { return carry_Ns_; }
  //! Full thrust of each axis's thrusters, N.
  const Eigen::Vector3d& thrust_N() const noexcept { return thrust_N_; }
  const ThrusterOptions& options() const noexcept { return opt_; }

 private:
  ThrusterOptions opt_;
  Eigen::Vector3d thrust_N_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d carry_Ns_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
};

static_assert(check_actuator<ThrusterActuator>::value, "ThrusterActuator meets the Actuator interface");

}  // namespace sbmpo::spacecraft::sim
