#pragma once
//! @file run_outcome.hpp
//! What one closed-loop run (closed_loop.hpp, simulate_run) gives back: its verdict, its
//! figures and, when recorded, the executed truth. Units SI, frames as in state.hpp.

#include <cstdint>
#include <limits>
#include <vector>

#include "sbmpo/spacecraft/flight/actuator.hpp"
#include "sbmpo/spacecraft/flight/supervisor.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The per-run draws: the dispersed true start and what the actuator model drew (identity
//! values for an actuator model without ActuatorDraws).
struct RunDraws {
  State start = State::Zero();                                     //!< dispersed true start
  Eigen::Vector3d thrust_scale = Eigen::Vector3d::Ones();          //!< 1 + e_k
  Quat thrust_misalignment = quat_identity();                      //!< body to body
  Eigen::Vector3d torque_scale = Eigen::Vector3d::Ones();          //!< 1 + f_k
};

//! A fallback entered during a run.
struct FallbackEvent {
  double time_s = 0.0;
  FlightMode mode = FlightMode::Hold;                      //!< Coast, Avoid or Hold
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    //!< the estimate's, target frame
  double predicted_clearance_m = 0.0;                      //!< FallbackChoice's
  bool verified = true;                                    //!< FallbackChoice's: clear for the horizon
  double clear_for_s = 0.0;                                //!< FallbackChoice's
  //! How far ahead the plan given up was predicted to break the checker, s (-1: no plan was
  //! given up, e.g. a fallback chosen again while one was flown).
  double violation_ahead_s = -1.0;
};

struct RunOutcome {
  int index = 0;
  std::uint64_t seed = 0;
  bool success = false;
  bool in_goal = false;          //!< true final state inside the goal tolerance
  bool collision_free = true;    //!< every state and edge check passed
  bool obstacle_contact = false; //!< the first failed check was the obstacles' (a collision)
  bool rule_violation = false;   //!< the first failed check was another rule's (approach rules)
  //! A status instead of a hang: the options were out of the limits.hpp bounds (replan period,
  //! refinement), the nominal plan did not fit the replanner, or the run hit
  //! limits::kMaxSimulationSteps; nothing was flown past that point.
  bool aborted = false;
  double first_violation_time_s = -1.0;
  double duration_s = 0.0;
  double delta_v_mps = 0.0;      //!< sum |applied thrust| dt / m along the truth
  GoalErrors final_errors{};
  double min_clearance_m = std::numeric_limits<double>::infinity();  //!< when the checker has min_clearance
  int replans = 0;               //!< in-flight replans attempted (t > 0)
  int replans_unsolved = 0;      //!< of those, how many kept the old plan
  int replans_warm = 0;          //!< of those, how many had the warm start as first incumbent
  std::vector<double> replan_latency_s;  //!< planning_time_s of each in-flight replan
  std::vector<double> replan_expansions; //!< expansions (the planner's iterations) of each in-flight replan
  //! Thread CPU time of each guidance cycle, s (the cycles with an in-flight replan, and the
  //! others): what the flight computer would spend, free of the preemption a wall clock counts.
  std::vector<double> replan_cycle_cpu_s, cycle_cpu_s;
  std::vector<double> cold_latency_s;    //!< cold_probe: planning_time_s of the cold plans
  int cold_unsolved = 0;                 //!< cold_probe: cold plans that found nothing
  bool initial_plan_solved = false;      //!< the t = 0 plan from the estimated start (closed loop)
  bool initial_plan_attempted = false;   //!< a t = 0 plan was made (replan_at_start)
  double initial_plan_latency_s = 0.0;   //!< its planning_time_s (meaningless unless attempted)
  int replans_uncertified = 0;   //!< in-flight replans solved but not certified (not flown)
  int certification_failures = 0;  //!< cycles whose plan being flown was not certified
  int uncertified_cycles = 0;      //!< of those, cycles it was flown on (no fallback verified, contact-free)
  int fallbacks[kFlightModes] = {};  //!< fallbacks entered, by kind (Coast, Avoid, Hold)
  int fallbacks_unverified = 0;      //!< of those, how many no candidate was verified for (the longest-clear)
  double fallback_time_s = 0.0;  //!< time flown in a fallback
  //! Lowest truth obstacle clearance while a fallback was flown, m (+inf: none flown).
  double fallback_min_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<FallbackEvent> fallback_events;
  int cycles = 0;                //!< guidance cycles
  int saturated_cycles = 0;      //!< of those, how many the tracking law clipped
  RunDraws draws;
  // The executed truth: states[i] at times_s[i]; commanded[i] / applied[i] held to times_s[i+1]
  // (the last row's are zero), flown in modes[i] from the estimate estimates[i] (the cycle's).
  // Body frame controls, N and N m.
  std::vector<State> states;
  std::vector<double> times_s;
  std::vector<Control> commanded, applied;
  std::vector<State> estimates;
  std::vector<FlightMode> modes;

  int fallbacks_total() const noexcept {
    return fallbacks[static_cast<int>(FlightMode::Coast)] + fallbacks[static_cast<int>(FlightMode::Avoid)] +
           fallbacks[static_cast<int>(FlightMode::Hold)];
  }
};

}  // namespace sbmpo::spacecraft
