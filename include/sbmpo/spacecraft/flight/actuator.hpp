#pragma once
//! @file actuator.hpp
//! The actuators of a closed-loop simulation as a pluggable model, and the default one.
//!
//! An Actuator turns the command guidance holds over one control period into what the thrusters
//! and wheels really deliver: at most kMaxActuatorPieces constant pieces {duration_s, applied}
//! whose durations add up to the period (a pulse-width-modulated thruster model returns up to 7:
//! on and off stretches per axis). The interface, checked by `check_actuator`:
//! @code
//! struct MyActuator {
//!   // New run: draw this run's dispersions from the actuator's own stream
//!   // (random.hpp: stream_seed(run_seed, RandomStream::Actuator)).
//!   void reset(std::uint64_t stream_seed);
//!   // `command_body` (thrust N 0..2, torque N m 3..5, body frame) held for period_s > 0: fill
//!   // pieces[0..n) and return n in [1, kMaxActuatorPieces]; the durations sum to period_s.
//!   int apply(const Control& command_body, double period_s, ActuatorPiece* pieces);
//! };
//! @endcode
//! apply() should be noexcept and allocation-free.
//!
//! `DispersedActuator` is the default: one piece, with dispersions fixed for the whole run (1-sigma
//! values per axis): thrust (1 + e_k) u_k per body axis k, then turned by a fixed small
//! misalignment rotation (rotation vector with per-axis sigma); torque (1 + f_k) tau_k.

#include <cstdint>
#include <random>
#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/flight/random.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Most pieces an actuator may return for one control period.
inline constexpr int kMaxActuatorPieces = 8;

//! One constant stretch of applied control.
struct ActuatorPiece {
  double duration_s = 0.0;
  Control applied_body = Control::Zero();  //!< thrust N, torque N m, body frame
};

namespace detail::flight {
template <class A, class = void>
struct actuator_shape : std::false_type {};
template <class A>
struct actuator_shape<A, std::void_t<decltype(std::declval<A&>().reset(std::uint64_t{0})),
                                     decltype(static_cast<int>(std::declval<A&>().apply(
                                         std::declval<const Control&>(), 0.0, std::declval<ActuatorPiece*>())))>>
    : std::true_type {};
}  // namespace detail::flight

//! True when A has the Actuator interface (file comment).
template <class A>
struct check_actuator : detail::flight::actuator_shape<A> {};

//! What the default actuator drew for one run (reported in the campaign's runs.csv).
struct ActuatorDraws {
  Eigen::Vector3d thrust_scale = Eigen::Vector3d::Ones();  //!< 1 + e_k
  Quat thrust_misalignment = quat_identity();              //!< body to body
  Eigen::Vector3d torque_scale = Eigen::Vector3d::Ones();  //!< 1 + f_k
};

//! The default actuator (file comment).
class DispersedActuator {
 public:
  DispersedActuator() = default;
  //! 1-sigma values: relative thrust scale, misalignment (rad, rotation vector per axis),
  //! relative torque scale.
  DispersedActuator(double thrust_scale_sigma, double misalignment_sigma_rad, double torque_scale_sigma) noexcept
      : thrust_sigma_(thrust_scale_sigma), misalignment_sigma_rad_(misalignment_sigma_rad),
        torque_sigma_(torque_scale_sigma) {}

  void reset(std::uint64_t stream_seed) noexcept {
    std::mt19937_64 g(stream_seed);
    draw(g);
  }
  //! Draw this run's dispersions from `g` (9 Gaussians: thrust scale, misalignment, torque).
  void draw(std::mt19937_64& g) noexcept {
    draws_.thrust_scale = Eigen::Vector3d::Ones() + gaussian3(g, thrust_sigma_);
    draws_.thrust_misalignment = quat_from_rotation_vector_rad(gaussian3(g, misalignment_sigma_rad_));
    draws_.torque_scale = Eigen::Vector3d::Ones() + gaussian3(g, torque_sigma_);
  }
  int apply(const Control& command_body, double period_s, ActuatorPiece* pieces) const noexcept {
    pieces[0].duration_s = period_s;
    pieces[0].applied_body = applied(command_body);
    return 1;
  }
  //! What the dispersed actuators deliver for the command `u` (body frame).
  Control applied(const Control& u) const noexcept {
    Control a;
    const Eigen::Vector3d f = draws_.thrust_scale.cwiseProduct(u.segment<3>(kThrust));
    a.segment<3>(kThrust) = rotate(draws_.thrust_misalignment, f);
    a.segment<3>(kTorque) = draws_.torque_scale.cwiseProduct(u.segment<3>(kTorque));
    return a;
  }
  const ActuatorDraws& draws() const noexcept { return draws_; }
  void set_draws(const ActuatorDraws& d) noexcept { draws_ = d; }

 private:
  double thrust_sigma_ = 0.0, misalignment_sigma_rad_ = 0.0, torque_sigma_ = 0.0;
  ActuatorDraws draws_{};
};

}  // namespace sbmpo::spacecraft
