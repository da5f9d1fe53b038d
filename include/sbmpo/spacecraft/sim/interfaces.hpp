#pragma once
//! @file interfaces.hpp
//! The three seams through which a closed-loop simulation meets the world it flies in: the
//! Plant (the true dynamics), the Actuator (what the thrusters and wheels do with a command) and
//! the Navigation (what the guidance sees of the truth). The simulator owns the loop; these
//! types own the physics. Units SI; frames as in state.hpp (T the target's LVLH frame: x radial
//! out, y along-track, z orbit normal; B the body; q body to T, scalar first; omega the body's
//! angular velocity RELATIVE TO T, in body axes, as dynamics.hpp defines it).
//!
//! @code
//! struct MyPlant {
//!   // Start over at the true relative state x_T (frame T) at time t_s (s).
//!   void reset(const State& x_T, double t_s);
//!   // Fly `applied_body` (thrust N then torque N m, body axes) held constant for dt_s > 0 s.
//!   void advance(const Control& applied_body, double dt_s);
//!   State state() const;     // the true relative state now, frame T (unit q, q_w >= 0)
//!   double time_s() const;   // the time of state(), s
//! };
//! struct MyActuator {
//!   static constexpr int kMaxPieces = 7;  // at most this many pieces per control period
//!   // What the actuators deliver for `commanded_body` held over one control period of
//!   // period_s seconds: consecutive pieces whose durations add up to period_s.
//!   ActuatorPieces<kMaxPieces> apply(const Control& commanded_body, double period_s);
//! };
//! struct MyNavigation {
//!   // The estimate the guidance sees at time t_s (s, non-decreasing between calls) of the
//!   // true state `truth` (frame T).
//!   State estimate(const State& truth, double t_s);
//! };
//! @endcode
//! All members should be noexcept and must not allocate: they run once per control period
//! (or per piece) of a flight. A plant reports a failed integration through an optional
//! `bool ok() const` (the two-body plant has one). check_plant, check_actuator and
//! check_navigation assert each member with a message naming it.

#include <array>
#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft::sim {

//! One piece of an actuator's output: `applied` (body axes, N and N m) held for duration_s.
struct ActuatorPiece {
  double duration_s = 0.0;
  Control applied = Control::Zero();
};

//! A fixed-capacity list of pieces (no allocation): piece[0 .. count) are in use, in time order.
template <int N>
struct ActuatorPieces {
  static_assert(N >= 1, "ActuatorPieces needs room for one piece");
  static constexpr int kCapacity = N;
  std::array<ActuatorPiece, N> piece{};
  int count = 0;

  //! Append a piece; a zero-length one is dropped, one with the same control as the last is
  //! merged into it. Returns false (and drops the piece) when full.
  bool push(double duration_s, const Control& applied) noexcept {
    if (!(duration_s > 0.0)) return true;
    if (count > 0 && piece[static_cast<std::size_t>(count - 1)].applied == applied) {
      piece[static_cast<std::size_t>(count - 1)].duration_s += duration_s;
      return true;
    }
    if (count >= N) return false;
    piece[static_cast<std::size_t>(count)] = {duration_s, applied};
    ++count;
    return true;
  }
  //! The impulse of the pieces, N s (thrust) and N m s (torque): sum of applied * duration.
  Control impulse() const noexcept {
    Control s = Control::Zero();
    for (int i = 0; i < count; ++i) s += piece[static_cast<std::size_t>(i)].duration_s * piece[static_cast<std::size_t>(i)].applied;
    return s;
  }
  double duration_s() const noexcept {
    double s = 0.0;
    for (int i = 0; i < count; ++i) s += piece[static_cast<std::size_t>(i)].duration_s;
    return s;
  }
};

namespace detail {
template <class P, class = void>
struct has_plant_reset : std::false_type {};
template <class P>
struct has_plant_reset<P, std::void_t<decltype(std::declval<P&>().reset(std::declval<const State&>(), 0.0))>>
    : std::true_type {};
template <class P, class = void>
struct has_plant_advance : std::false_type {};
template <class P>
struct has_plant_advance<P, std::void_t<decltype(std::declval<P&>().advance(std::declval<const Control&>(), 0.0))>>
    : std::true_type {};
template <class P, class = void>
struct has_plant_state : std::false_type {};
template <class P>
struct has_plant_state<P, std::void_t<decltype(State(std::declval<const P&>().state()))>> : std::true_type {};
template <class P, class = void>
struct has_plant_time : std::false_type {};
template <class P>
struct has_plant_time<P, std::void_t<decltype(static_cast<double>(std::declval<const P&>().time_s()))>>
    : std::true_type {};

template <class A, class = void>
struct has_max_pieces : std::false_type {};
template <class A>
struct has_max_pieces<A, std::void_t<decltype(static_cast<int>(A::kMaxPieces))>> : std::true_type {};
template <class A, class = void>
struct has_apply : std::false_type {};
template <class A>
struct has_apply<A, std::void_t<decltype(std::declval<A&>().apply(std::declval<const Control&>(), 0.0))>>
    : std::true_type {};
template <class A, bool = has_max_pieces<A>::value && has_apply<A>::value>
struct apply_returns_pieces : std::false_type {};
template <class A>
struct apply_returns_pieces<A, true>
    : std::is_same<std::decay_t<decltype(std::declval<A&>().apply(std::declval<const Control&>(), 0.0))>,
                   ActuatorPieces<A::kMaxPieces>> {};

template <class N, class = void>
struct has_estimate : std::false_type {};
template <class N>
struct has_estimate<N, std::void_t<decltype(State(std::declval<N&>().estimate(std::declval<const State&>(), 0.0)))>>
    : std::true_type {};
}  // namespace detail

//! Compile-time check of the Plant interface (file comment).
template <class P>
struct check_plant {
  static_assert(detail::has_plant_reset<P>::value, "Plant must provide: void reset(const State& x_T, double t_s)");
  static_assert(detail::has_plant_advance<P>::value,
                "Plant must provide: void advance(const Control& applied_body, double dt_s)");
  static_assert(detail::has_plant_state<P>::value, "Plant must provide: State state() const");
  static_assert(detail::has_plant_time<P>::value, "Plant must provide: double time_s() const");
  static constexpr bool value = true;
};

//! Compile-time check of the Actuator interface (file comment).
template <class A>
struct check_actuator {
  static_assert(detail::has_max_pieces<A>::value, "Actuator must provide: static constexpr int kMaxPieces");
  static_assert(detail::has_apply<A>::value,
                "Actuator must provide: apply(const Control& commanded_body, double period_s)");
  static_assert(detail::apply_returns_pieces<A>::value,
                "Actuator::apply must return ActuatorPieces<kMaxPieces>");
  static constexpr bool value = true;
};

//! Compile-time check of the Navigation interface (file comment).
template <class N>
struct check_navigation {
  static_assert(detail::has_estimate<N>::value,
                "Navigation must provide: State estimate(const State& truth, double t_s)");
  static constexpr bool value = true;
};

//! Fly one control period: the actuator's pieces for `commanded_body`, each advanced in turn.
template <class Plant, class Actuator>
ActuatorPieces<Actuator::kMaxPieces> fly_period(Plant& plant, Actuator& actuator, const Control& commanded_body,
                                                double period_s) noexcept {
  static_assert(check_plant<Plant>::value && check_actuator<Actuator>::value, "interface checks");
  const ActuatorPieces<Actuator::kMaxPieces> p = actuator.apply(commanded_body, period_s);
  for (int i = 0; i < p.count; ++i)
    plant.advance(p.piece[static_cast<std::size_t>(i)].applied, p.piece[static_cast<std::size_t>(i)].duration_s);
  return p;
}

}  // namespace sbmpo::spacecraft::sim
