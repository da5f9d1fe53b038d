#pragma once
//! @file closed_loop.hpp
//! The `closed_loop:` block of a scenario: the Monte Carlo closed-loop campaign that replans along
//! the way under dispersed initial conditions, navigation errors and actuator errors. Parsed and
//! validated here; the simulator that flies it is the library's spacecraft/closed_loop.hpp
//! (`sbmpo-plan SCENARIO.yaml --closed-loop --out DIR`). Every dispersion is a 1-sigma value
//! of a zero-mean Gaussian, per axis, in the unit its name gives; 0 turns it off.

#include <cmath>
#include <cstdint>
#include <string>

namespace sbmpo::io {

struct ClosedLoopSettings {
  int runs = 100;                 //!< Monte Carlo runs
  std::uint64_t seed = 1;         //!< seed of the dispersions
  double replan_every_s = 60.0;   //!< replanning period along the flown trajectory, s
  double replan_budget_s = 0.05;  //!< wall-clock budget of one replan, s (when replan_budget_expansions is 0)
  //! Work budget of one in-flight replan: at most this many expansions, no clock (the plan is
  //! then a function of the seed, and a campaign bit-identical for any --jobs, load or shard).
  //! 0: the wall-clock replan_budget_s instead (the flight setting; results then depend on the
  //! machine's speed and load).
  int replan_budget_expansions = 80;
  //! The replans aim at the goal tolerances times this (0, 1]: a guidance margin, so that the
  //! open-loop stretch after the last replan ends inside the full tolerance. Success is judged
  //! on the full tolerance.
  double replan_goal_scale = 0.5;
  //! Improving expansions of each in-flight replan after its first incumbent (the warm start),
  //! in place of planner.improve_iterations: a replan has a latency budget, the first plan not.
  int replan_improve_iterations = 400;
  //! Tracking control between replans (spacecraft/flight/tracking.hpp), Hz; 0: the plan's
  //! controls as they are over each segment.
  double control_rate_hz = 1.0;
  //! Fraction of the thrust box the in-flight replans leave to the tracking feedback: they plan
  //! with (1 - thrust_reserve) times the chaser's max_thrust_N (the nominal plan with all of it).
  double thrust_reserve = 0.1;
  //! A fallback (coast, avoidance burn) is verified clear of the obstacles and keep-out zones
  //! for this long, s (spacecraft/flight/supervisor.hpp).
  double abort_horizon_s = 600.0;
  //! The supervisor certifies plans and verifies fallbacks keeping this fraction of
  //! planner.clearance_m from the obstacles, in [0, 1]: the rest of the planning margin absorbs
  //! the tracking errors (1: the planner's own margin; success asks for no contact at all).
  double certify_clearance_fraction = 0.5;
  //! The approach rules the flown plans aim inside, as a fraction in [0, 0.5] (approach.hpp,
  //! tightened): the nominal plan and the replans plan with rules tightened by it, the supervisor
  //! certifies with half of it, success is judged on the real rules. 0: every rule as written.
  double approach_margin = 0.0;
  struct Dispersions {
    double start_position_m = 0.0;               //!< target frame
    double start_velocity_mps = 0.0;             //!< target frame
    double start_attitude_deg = 0.0;             //!< small rotation, body axes
    double start_angular_velocity_deg_s = 0.0;   //!< body axes
    double navigation_position_m = 0.0;          //!< estimate error, target frame
    double navigation_velocity_mps = 0.0;
    double navigation_attitude_deg = 0.0;
    double navigation_angular_velocity_deg_s = 0.0;
    double thrust_scale = 0.0;                   //!< relative thrust magnitude error (0.01 = 1 %)
    double thrust_misalignment_deg = 0.0;        //!< thrust direction error
    double torque_scale = 0.0;                   //!< relative torque magnitude error
    //! Correlation time of the navigation error, s: a first-order Gauss-Markov process per axis
    //! of the sigmas above (spacecraft/sim/navigation.hpp); 0: white, drawn afresh at every
    //! control step (the default).
    double navigation_correlation_s = 0.0;
    bool navigation_bias = false;  //!< plus a constant bias per run, of the same sigmas
    //! Range-scaled navigation (spacecraft/sim/navigation.hpp): the position and velocity
    //! errors are the sigmas above at and beyond this range, m, and shrink in proportion to the
    //! true range inside it, down to navigation_range_floor of them; 0: not scaled (the default).
    double navigation_range_reference_m = 0.0;
    double navigation_range_floor = 0.1;  //!< in [0, 1]
  } dispersions;
  //! closed_loop.truth: the world the runs fly in (spacecraft/sim/truth.hpp). The planner plans
  //! with the scenario's dynamics whatever the truth.
  struct Truth {
    std::string model = "planner";  //!< planner (the scenario's dynamics, finer) | two_body
    bool j2 = false;                //!< two_body: the Earth's J2 on both bodies
    double eccentricity = 0.0;      //!< two_body: the target's orbit, [0, 1) (perigee above the Earth)
    double inclination_deg = 51.6;  //!< two_body: the target's inclination, [0, 180]
    double tolerance = 1e-10;       //!< two_body: relative local error per step, [1e-14, 1e-4]
  } truth;
  //! closed_loop.thrusters: the six body-axis thrusters (spacecraft/sim/thrusters.hpp), at the
  //! chaser's max_thrust_N, pulse-width modulated over each control period.
  struct Thrusters {
    double min_impulse_Ns = 0.0;    //!< minimum impulse bit, N s; 0: a continuous throttle (the default)
    std::string policy = "round";   //!< below the minimum impulse: round | accumulate | drop
    double noise = 0.0;             //!< relative 1-sigma of each pulse's thrust, [0, 0.5]
  } thrusters;

  //! nullptr, or the first unusable key, named as the YAML names it under `closed_loop`.
  const char* validate() const noexcept {
    if (runs < 1 || runs > 1000000) return "runs";
    if (!(replan_every_s > 0.0) || !(replan_every_s <= 1e5)) return "replan_every_s";
    if (!(replan_budget_s > 0.0) || !(replan_budget_s <= 1e3)) return "replan_budget_s";
    if (replan_budget_expansions < 0 || replan_budget_expansions > 100000000) return "replan_budget_expansions";
    if (!(replan_goal_scale > 0.0) || !(replan_goal_scale <= 1.0)) return "replan_goal_scale";
    if (replan_improve_iterations < 0) return "replan_improve_iterations";
    if (!(control_rate_hz >= 0.0) || !(control_rate_hz <= 100.0)) return "control_rate_hz";
    if (!(thrust_reserve >= 0.0) || !(thrust_reserve <= 0.5)) return "thrust_reserve";
    if (!(abort_horizon_s > 0.0) || !(abort_horizon_s <= 1e5)) return "abort_horizon_s";
    if (!(certify_clearance_fraction >= 0.0) || !(certify_clearance_fraction <= 1.0)) return "certify_clearance_fraction";
    if (!(approach_margin >= 0.0) || !(approach_margin <= 0.5)) return "approach_margin";
    const Dispersions& d = dispersions;
    struct Item {
      double v, max;
      const char* key;
    };
    const Item items[] = {
        {d.start_position_m, 1e7, "dispersions.start_position_m"},
        {d.start_velocity_mps, 1e3, "dispersions.start_velocity_mps"},
        {d.start_attitude_deg, 180.0, "dispersions.start_attitude_deg"},
        {d.start_angular_velocity_deg_s, 360.0, "dispersions.start_angular_velocity_deg_s"},
        {d.navigation_position_m, 1e7, "dispersions.navigation_position_m"},
        {d.navigation_velocity_mps, 1e3, "dispersions.navigation_velocity_mps"},
        {d.navigation_attitude_deg, 180.0, "dispersions.navigation_attitude_deg"},
        {d.navigation_angular_velocity_deg_s, 360.0, "dispersions.navigation_angular_velocity_deg_s"},
        {d.thrust_scale, 1.0, "dispersions.thrust_scale"},
        {d.thrust_misalignment_deg, 90.0, "dispersions.thrust_misalignment_deg"},
        {d.torque_scale, 1.0, "dispersions.torque_scale"},
    };
    for (const Item& it : items)
      if (!(it.v >= 0.0) || !(it.v <= it.max)) return it.key;
    if (!(d.navigation_correlation_s >= 0.0) || !(d.navigation_correlation_s <= 1e7))
      return "dispersions.navigation_correlation_s";
    if (!(d.navigation_range_reference_m >= 0.0) || !(d.navigation_range_reference_m <= 1e9))
      return "dispersions.navigation_range_reference_m";
    if (!(d.navigation_range_floor >= 0.0) || !(d.navigation_range_floor <= 1.0)) return "dispersions.navigation_range_floor";
    if (truth.model != "planner" && truth.model != "two_body") return "truth.model";
    if (!(truth.eccentricity >= 0.0) || !(truth.eccentricity < 1.0)) return "truth.eccentricity";
    if (!(truth.inclination_deg >= 0.0) || !(truth.inclination_deg <= 180.0)) return "truth.inclination_deg";
    if (!(truth.tolerance >= 1e-14) || !(truth.tolerance <= 1e-4)) return "truth.tolerance";
    if (!(thrusters.min_impulse_Ns >= 0.0) || !(thrusters.min_impulse_Ns <= 1e3)) return "thrusters.min_impulse_Ns";
    if (thrusters.policy != "round" && thrusters.policy != "accumulate" && thrusters.policy != "drop")
      return "thrusters.policy";
    if (!(thrusters.noise >= 0.0) || !(thrusters.noise <= 0.5)) return "thrusters.noise";
    return nullptr;
  }

  //! The upper bound validate() applies to `key` (for messages).
  static double limit(const std::string& key) noexcept {
    if (key == "runs") return 1e6;
    if (key == "replan_every_s") return 1e5;
    if (key == "replan_budget_s") return 1e3;
    if (key == "replan_goal_scale") return 1.0;
    if (key == "replan_budget_expansions") return 1e8;
    if (key == "control_rate_hz") return 100.0;
    if (key == "thrust_reserve") return 0.5;
    if (key == "abort_horizon_s") return 1e5;
    if (key == "certify_clearance_fraction") return 1.0;
    if (key == "dispersions.navigation_correlation_s") return 1e7;
    if (key == "dispersions.navigation_range_reference_m") return 1e9;
    if (key == "truth.inclination_deg") return 180.0;
    if (key == "truth.tolerance") return 1e-4;
    if (key == "thrusters.min_impulse_Ns") return 1e3;
    if (key == "thrusters.noise") return 0.5;
    if (key == "approach_margin") return 0.5;
    if (key.find("position_m") != std::string::npos) return 1e7;
    if (key.find("velocity_mps") != std::string::npos) return 1e3;
    if (key.find("angular_velocity_deg_s") != std::string::npos) return 360.0;
    if (key.find("attitude_deg") != std::string::npos) return 180.0;
    if (key.find("misalignment") != std::string::npos) return 90.0;
    return 1.0;
  }
};

}  // namespace sbmpo::io
