#pragma once
//! @file closed_loop_truth.hpp
//! From a campaign's settings (closed_loop.truth, closed_loop.thrusters, the navigation keys of
//! closed_loop.dispersions; io/closed_loop.hpp) to the truth models simulate_run flies
//! (spacecraft/sim/): the plant (TruthPlant: planner or two_body), the actuator
//! (ThrusterActuator: the run's hardware dispersions and, with a minimum impulse, the on-off
//! pulse-width modulation) and the navigation (GaussMarkovNavigation: white without a
//! correlation time and a bias, the default). With the defaults these are today's models bit
//! for bit (thrusters.hpp, navigation.hpp say why). Also the JSON record of the truth flown.

#include <cmath>
#include <string>

#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/sim/navigation.hpp"
#include "sbmpo/spacecraft/sim/thrusters.hpp"
#include "sbmpo/spacecraft/sim/truth.hpp"

namespace sbmpo::io {

//! The truth models' settings of one campaign.
struct TruthModels {
  spacecraft::sim::TruthOptions truth;
  spacecraft::sim::ThrusterOptions thrusters;
  spacecraft::sim::NavigationOptions navigation;
};

//! The models of `cl` for `problem`, flying `dispersions` (SI; the campaign's). `error_key` is
//! set to the first key that cannot be flown (empty when all can) and `error` to why: two_body
//! without orbital dynamics, an orbit below the Earth, a minimum impulse the control period
//! cannot fire.
inline TruthModels truth_models(const ClosedLoopSettings& cl, const spacecraft::Problem& problem,
                                const spacecraft::Dispersions& dispersions, std::string& error_key,
                                std::string& error) {
  namespace sim = spacecraft::sim;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  TruthModels m;
  error_key.clear();
  error.clear();
  m.truth.model = cl.truth.model == "two_body" ? sim::TruthModel::TwoBody : sim::TruthModel::Planner;
  m.truth.two_body.j2 = cl.truth.j2;
  m.truth.two_body.target.eccentricity = cl.truth.eccentricity;
  m.truth.two_body.target.inclination_rad = cl.truth.inclination_deg * kDeg;
  m.truth.two_body.tolerance = cl.truth.tolerance;
  m.thrusters.min_impulse_Ns = cl.thrusters.min_impulse_Ns;
  m.thrusters.noise = cl.thrusters.noise;
  m.thrusters.below_minimum = cl.thrusters.policy == "drop"         ? sim::BelowMinimum::Drop
                              : cl.thrusters.policy == "accumulate" ? sim::BelowMinimum::Accumulate
                                                                    : sim::BelowMinimum::Round;
  const spacecraft::StateSigmas s = dispersions.navigation();
  m.navigation.position_m = s.position_m;
  m.navigation.velocity_mps = s.velocity_mps;
  m.navigation.attitude_rad = s.attitude_rad;
  m.navigation.angular_velocity_radps = s.angular_velocity_radps;
  m.navigation.set_correlation_s(cl.dispersions.navigation_correlation_s);
  m.navigation.bias = cl.dispersions.navigation_bias;
  m.navigation.range_reference_m = cl.dispersions.navigation_range_reference_m;
  m.navigation.range_floor = cl.dispersions.navigation_range_floor;

  const bool orbital = problem.dynamics.model == spacecraft::DynamicsChoice::Model::Hcw;
  if (const char* k = m.truth.validate(orbital, problem.dynamics.mean_motion_radps)) {
    error_key = k;
    if (!orbital) error = "two_body needs orbital dynamics (dynamics: {model: hcw}); free space has no orbit";
    else if (error_key == "closed_loop.truth.semi_major_axis_m") {
      error_key = "closed_loop.truth.eccentricity";
      error = "the target's perigee would be below the Earth's surface";
    } else {
      error = "cannot be flown";
    }
    return m;
  }
  if (m.thrusters.min_impulse_Ns > 0.0) {
    // The modulation's period: the tracking control's, else the planner's step.
    const double period = cl.control_rate_hz > 0.0 ? 1.0 / cl.control_rate_hz : problem.planner.step_s;
    if (const char* k = m.thrusters.validate_for(problem.spacecraft, period)) {
      error_key = k;
      error = "a minimum impulse of " + std::to_string(m.thrusters.min_impulse_Ns) +
              " N s does not fit in one control period at full thrust";
    }
  }
  return m;
}

//! The JSON record of the truth flown (the campaign JSON's "truth", "thrusters" and the
//! navigation keys): the verifier replays the runs in what it names. `mean_motion_radps` is the
//! scenario's (the two-body target's circular rate), `gravity_gradient` its dynamics' flag.
inline Json truth_json(const TruthModels& m, const spacecraft::Problem& problem) {
  namespace sim = spacecraft::sim;
  constexpr double kToDeg = 180.0 / 3.14159265358979323846;
  Json t;
  t["model"] = sim::truth_model_name(m.truth.model);
  if (m.truth.model == sim::TruthModel::TwoBody) {
    t["j2"] = m.truth.two_body.j2;
    t["gravity_gradient"] = m.truth.two_body.gravity_gradient || problem.dynamics.gravity_gradient;
    t["mean_motion_rad_s"] = problem.dynamics.mean_motion_radps;
    t["tolerance"] = m.truth.two_body.tolerance;
    t["elements"] = {{"eccentricity", m.truth.two_body.target.eccentricity},
                     {"inclination_deg", m.truth.two_body.target.inclination_rad * kToDeg}};
  }
  return t;
}

//! closed_loop.thrusters as flown.
inline Json thrusters_json(const TruthModels& m) {
  namespace sim = spacecraft::sim;
  const sim::BelowMinimum b = m.thrusters.below_minimum;
  return Json{{"min_impulse_Ns", m.thrusters.min_impulse_Ns},
              {"model", m.thrusters.min_impulse_Ns > 0.0 ? "on_off_pwm" : "throttle"},
              {"policy", b == sim::BelowMinimum::Drop ? "drop" : b == sim::BelowMinimum::Accumulate ? "accumulate" : "round"},
              {"noise", m.thrusters.noise}};
}

}  // namespace sbmpo::io
