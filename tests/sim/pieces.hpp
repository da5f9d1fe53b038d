#pragma once
// Test support: one control period through an Actuator (flight/actuator.hpp's interface) as a
// value, with its impulse and its total duration.
#include "sbmpo/spacecraft/sim/thrusters.hpp"

namespace sim_test {

namespace sc = sbmpo::spacecraft;

struct Flown {
  sc::ActuatorPiece piece[sc::kMaxActuatorPieces];
  int count = 0;
  //! Sum of applied * duration: N s (thrust), N m s (torque).
  sc::Control impulse() const {
    sc::Control s = sc::Control::Zero();
    for (int i = 0; i < count; ++i) s += piece[i].duration_s * piece[i].applied_body;
    return s;
  }
  double duration_s() const {
    double s = 0.0;
    for (int i = 0; i < count; ++i) s += piece[i].duration_s;
    return s;
  }
};

//! What `act` delivers for `u` held over `period_s`.
template <class Actuator>
Flown fire(Actuator& act, const sc::Control& u, double period_s) {
  Flown f;
  f.count = act.apply(u, period_s, f.piece);
  return f;
}

//! One period flown on `plant` through `act`.
template <class Plant, class Actuator>
Flown fly(Plant& plant, Actuator& act, const sc::Control& u, double period_s) {
  Flown f;
  f.count = sc::sim::fly_period(plant, act, u, period_s, f.piece);
  return f;
}

}  // namespace sim_test
