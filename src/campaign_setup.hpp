#pragma once
//! @file campaign_setup.hpp
//! How a closed-loop campaign is set up from a scenario's closed_loop block, written ONCE for
//! every door that flies one (sbmpo-plan's campaign.cpp, the Python module's closed_loop_bind.cpp):
//! the library's dispersions, the problems of the nominal plan, the replans, the certifying checker
//! and the truth checker, and the ClosedLoopOptions. Units SI inside (the block's degrees turned
//! into radians here).

#include <cmath>

#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/constraints/approach.hpp"
#include "sbmpo/spacecraft/constraints/approach_capture.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::app {

//! The block's dispersions (degrees) as the library's (radians).
inline spacecraft::Dispersions library_dispersions(const io::ClosedLoopSettings::Dispersions& d) {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  spacecraft::Dispersions o;
  o.start_position_m = d.start_position_m;
  o.start_velocity_mps = d.start_velocity_mps;
  o.start_attitude_rad = d.start_attitude_deg * deg;
  o.start_angular_velocity_radps = d.start_angular_velocity_deg_s * deg;
  o.navigation_position_m = d.navigation_position_m;
  o.navigation_velocity_mps = d.navigation_velocity_mps;
  o.navigation_attitude_rad = d.navigation_attitude_deg * deg;
  o.navigation_angular_velocity_radps = d.navigation_angular_velocity_deg_s * deg;
  o.thrust_scale = d.thrust_scale;
  o.thrust_misalignment_rad = d.thrust_misalignment_deg * deg;
  o.torque_scale = d.torque_scale;
  return o;
}

//! A work-budget campaign (the default) is a function of its seeds: the nominal plan too is made
//! without the clock (bounded by planner.max_iterations).
inline void apply_campaign_budget(spacecraft::Problem& problem, const io::ClosedLoopSettings& cl) {
  if (cl.replan_budget_expansions > 0) problem.planner.time_budget_s = 0.0;
}

//! The goal's closing speed along the port axis, m/s (0 without a port): the tightened
//! closing-speed floor keeps it reachable.
inline double goal_closing_speed(const spacecraft::Problem& problem) {
  return problem.approach.enabled ? std::fmax(0.0, -problem.goal.velocity_mps.dot(problem.approach.port_axis)) : 0.0;
}

//! The nominal plan's problem: it aims inside the approach rules by closed_loop.approach_margin.
inline spacecraft::Problem nominal_problem_of(const spacecraft::Problem& problem, const io::ClosedLoopSettings& cl) {
  spacecraft::Problem p = problem;
  p.approach = spacecraft::tightened(problem.approach, cl.approach_margin, goal_closing_speed(problem));
  return p;
}

//! The replanning planners' problem: the scenario's settings, the replan budget as their budget:
//! work (expansions, no clock: deterministic) or, with replan_budget_expansions 0, the wall clock;
//! (1 - thrust_reserve) of the thrust box, the rest being the tracking law's authority; the goal
//! tolerances times replan_goal_scale; the approach rules tightened by approach_margin.
inline spacecraft::Problem replan_problem_of(const spacecraft::Problem& problem, const io::ClosedLoopSettings& cl) {
  spacecraft::Problem p = problem;
  const bool work_budget = cl.replan_budget_expansions > 0;
  p.planner.time_budget_s = work_budget ? 0.0 : cl.replan_budget_s;
  if (work_budget) p.planner.max_iterations = cl.replan_budget_expansions;
  p.spacecraft.max_thrust_N *= 1.0 - cl.thrust_reserve;
  p.planner.improve_iterations = cl.replan_improve_iterations;
  p.goal.tolerance.position_m *= cl.replan_goal_scale;
  p.goal.tolerance.velocity_mps *= cl.replan_goal_scale;
  p.goal.tolerance.attitude_rad *= cl.replan_goal_scale;
  p.goal.tolerance.angular_velocity_radps *= cl.replan_goal_scale;
  p.approach = spacecraft::tightened(problem.approach, cl.approach_margin, goal_closing_speed(problem));
  return p;
}

//! The problem of the checker guidance certifies with: the problem's, keeping
//! certify_clearance_fraction of its clearance from the obstacles (the rest absorbs the tracking
//! errors), the approach rules tightened by half the approach margin.
inline spacecraft::Problem certify_problem_of(const spacecraft::Problem& problem, const io::ClosedLoopSettings& cl) {
  spacecraft::Problem p = problem;
  p.planner.clearance_m *= cl.certify_clearance_fraction;
  p.approach = spacecraft::tightened(problem.approach, 0.5 * cl.approach_margin, goal_closing_speed(problem));
  return p;
}

//! The problem of the truth checker: a zero margin (touching is failing).
inline spacecraft::Problem truth_problem_of(const spacecraft::Problem& problem) {
  spacecraft::Problem p = problem;
  p.planner.clearance_m = 0.0;
  p.planner.imminent_collision = false;
  return p;
}

//! The options simulate_run flies with (open_loop: no replans, no supervisor, no feedback).
inline spacecraft::ClosedLoopOptions closed_loop_options(const spacecraft::Problem& problem,
                                                         const io::ClosedLoopSettings& cl, bool open_loop) {
  const bool work_budget = cl.replan_budget_expansions > 0;
  spacecraft::ClosedLoopOptions opt;
  opt.dispersions = library_dispersions(cl.dispersions);
  opt.replan = !open_loop;
  opt.replan_every_s = cl.replan_every_s;
  opt.replan_budget_s = work_budget ? 0.0 : cl.replan_budget_s;
  opt.initial_budget_s = work_budget ? 0.0 : problem.planner.time_budget_s;  // the plan before the flight
  opt.control_rate_hz = cl.control_rate_hz;
  opt.supervisor.abort_horizon_s = cl.abort_horizon_s;
  opt.capture = spacecraft::make_capture_region(problem.approach, problem.goal.tolerance.position_m, problem.goal.attitude);
  // A docking (the problem has a port) ends at the first arrival: the mechanism latches.
  // Committed within the plume range, where no fallback keeps every rule (arrival.hpp).
  const double commit_m = problem.approach.plume.enabled ? problem.approach.plume.range_m : 0.0;
  opt.supervisor.arrival = spacecraft::make_arrival_region(problem.approach.enabled, opt.capture, problem.goal, commit_m,
                                                           problem.approach.port_axis);
  return opt;
}

}  // namespace sbmpo::app
