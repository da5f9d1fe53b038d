#pragma once
//! @file closed_loop.hpp
//! Closed-loop simulation and Monte Carlo campaigns: fly a plan with dispersed actuators from a
//! dispersed start, replan every `replan_every_s` from a navigation estimate (replanner.hpp), and
//! judge the executed TRUE trajectory against the goal and the obstacle checker.
//!
//! One run (simulate_run):
//!  - its random numbers come from one 64-bit run seed (flight/random.hpp), so a run is
//!    reproduced from its seed alone; the campaign gives run k the seed
//!    run_seed(campaign_seed, k);
//!  - the start is the problem's start plus Gaussian errors (position m and velocity m/s in the
//!    target frame T, attitude as a small rotation about the body axes, rad, body rate rad/s);
//!  - the truth is three pluggable models (flight/): the PLANT (the vehicle and its environment:
//!    reset, advance with a body-frame force and torque held constant, state, time), the
//!    ACTUATOR (a commanded control held over one period becomes at most kMaxActuatorPieces
//!    constant applied pieces) and the NAVIGATION (the estimate guidance sees, from the truth);
//!    the defaults are the scenario's own dynamics integrated finer than the planner does
//!    (ModelPlant: RK4 with `refinement` >= 4 times the planner model's sub-steps), actuators
//!    dispersed for the whole run (DispersedActuator: per-axis thrust scale, a fixed thrust
//!    misalignment, per-axis torque scale) and white-noise navigation (WhiteNoiseNavigation);
//!  - closed loop: at replan_every_s, 2 replan_every_s, ... (in flight, `replan_budget_s`; and
//!    at t = 0 with `initial_budget_s` when replan_at_start) the planner replans
//!    from the navigation estimate, warm-started from the remainder of the plan being
//!    flown; when a replan finds nothing the plan being flown is kept; open loop: the nominal
//!    plan is flown as it is;
//!  - the truth is recorded and checked once per actuator piece: each row of the executed
//!    trajectory holds one applied control;
//!  - the run stops at the end of the plan being flown (a plan whose start is already inside the
//!    goal ends at once), or at `max_time_factor` times the nominal duration;
//!  - success: the true final state is inside the goal tolerance, and every truth sample passed
//!    the checker's state check and every truth piece its edge check (edge_collision_free
//!    when the checker has it: the geometric test, not the eq. (10) pruning rule). Give the
//!    problem's whole checker (obstacles with a zero margin, approach rules, ...) so that success
//!    means what the problem means.
//!
//! Units: SI throughout (m, m/s, rad, rad/s, N, N m, s); frames as in state.hpp. This file knows
//! nothing of YAML or JSON; it allocates (trajectories), the planner inside it does not.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/flight/actuator.hpp"
#include "sbmpo/spacecraft/flight/campaign_summary.hpp"
#include "sbmpo/spacecraft/flight/checks.hpp"
#include "sbmpo/spacecraft/flight/navigation.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/flight/random.hpp"
#include "sbmpo/spacecraft/flight/run_outcome.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/metrics.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/replanner.hpp"

namespace sbmpo::spacecraft {

//! 1-sigma values of zero-mean Gaussians, per axis, SI units (rad, not deg). 0 turns one off.
struct Dispersions {
  double start_position_m = 0.0;                //!< target frame
  double start_velocity_mps = 0.0;              //!< target frame
  double start_attitude_rad = 0.0;              //!< rotation vector, body axes
  double start_angular_velocity_radps = 0.0;    //!< body frame
  double navigation_position_m = 0.0;           //!< estimate error at each replan, target frame
  double navigation_velocity_mps = 0.0;
  double navigation_attitude_rad = 0.0;
  double navigation_angular_velocity_radps = 0.0;
  double thrust_scale = 0.0;                    //!< relative, per run and body axis
  double thrust_misalignment_rad = 0.0;         //!< per run, rotation vector per axis
  double torque_scale = 0.0;                    //!< relative, per run and body axis

  StateSigmas start() const noexcept {
    return {start_position_m, start_velocity_mps, start_attitude_rad, start_angular_velocity_radps};
  }
  StateSigmas navigation() const noexcept {
    return {navigation_position_m, navigation_velocity_mps, navigation_attitude_rad, navigation_angular_velocity_radps};
  }
  //! The default actuator model with these dispersions.
  DispersedActuator actuator() const noexcept {
    return DispersedActuator(thrust_scale, thrust_misalignment_rad, torque_scale);
  }
  //! The default navigation model with these dispersions.
  WhiteNoiseNavigation navigation_model() const noexcept { return WhiteNoiseNavigation(navigation()); }
};

struct ClosedLoopOptions {
  Dispersions dispersions;
  bool replan = true;              //!< false: open loop (fly the nominal plan as it is)
  double replan_every_s = 60.0;    //!< replanning period, s (> 0)
  double replan_budget_s = 0.05;   //!< wall-clock budget of one in-flight replan, s (<= 0: the planner's own)
  //! Budget of the plan made at t = 0 from the estimated dispersed start, before the flight
  //! (<= 0: replan_budget_s). It is not in-flight and not latency-bound: the ground's plan.
  double initial_budget_s = 0.0;
  //! Replan at t = 0 too (from the estimated start, with initial_budget_s); false: fly the
  //! nominal plan until the first in-flight replan at replan_every_s.
  bool replan_at_start = false;
  int refinement = 4;              //!< truth sub-steps per planner sub-step (>= 4 is enforced; ModelPlant)
  double max_time_factor = 4.0;    //!< stop after this many nominal durations at most
  bool record_trajectory = true;   //!< keep the executed trajectory in the outcome
  //! Benchmark probe: before each in-flight replan, also plan COLD (no warm start) from the same
  //! estimate with the same budget, and record its latency (the run still flies the warm plan).
  bool cold_probe = false;
};

namespace detail::closed_loop {

using detail::flight::clearance_of;
using detail::flight::edge_ok;

template <class A, class = void>
struct has_actuator_draws : std::false_type {};
template <class A>
struct has_actuator_draws<A, std::void_t<decltype(ActuatorDraws(std::declval<const A&>().draws()))>>
    : std::true_type {};

}  // namespace detail::closed_loop

//! One run with the given truth models (plant.hpp, actuator.hpp, navigation.hpp). `replanner`
//! wraps a configured RendezvousPlanner (its goal is the problem's; its craft is the chaser's),
//! `nominal` the plan from the undispersed start `nominal_start` (flown open loop, and the first
//! warm start closed loop), `goal` the success region, `truth_checker` the success checker. The
//! models are reset here from the run seed: the start dispersion from the run seed itself, the
//! actuator and the navigation from their own streams (random.hpp). `replanner` is reused
//! across runs (it holds no state between them).
template <class Checker, class Dynamics, class TruthChecker, class Plant, class Actuator, class Navigation>
RunOutcome simulate_run(Replanner<Checker, Dynamics>& replanner,
                        const typename Replanner<Checker, Dynamics>::ResultType& nominal, const State& nominal_start,
                        const GoalRegion& goal, const TruthChecker& truth_checker, const ClosedLoopOptions& opt,
                        std::uint64_t seed, int index, Plant& plant, Actuator& actuator, Navigation& navigation) {
  static_assert(check_plant<Plant>::value, "Plant interface (flight/plant.hpp): reset, advance, state, time_s");
  static_assert(check_actuator<Actuator>::value, "Actuator interface (flight/actuator.hpp): reset, apply");
  static_assert(check_navigation<Navigation>::value, "Navigation interface (flight/navigation.hpp): reset, estimate");
  RunOutcome out;
  out.index = index;
  out.seed = seed;
  {
    std::mt19937_64 g(stream_seed(seed, RandomStream::Start));
    out.draws.start = perturb_gaussian(nominal_start, opt.dispersions.start(), g);
  }
  actuator.reset(stream_seed(seed, RandomStream::Actuator));
  navigation.reset(stream_seed(seed, RandomStream::Navigation));
  if constexpr (detail::closed_loop::has_actuator_draws<Actuator>::value) {
    const ActuatorDraws& a = actuator.draws();
    out.draws.thrust_scale = a.thrust_scale;
    out.draws.thrust_misalignment = a.thrust_misalignment;
    out.draws.torque_scale = a.torque_scale;
  }
  const double mass_kg = replanner.planner().craft().mass_kg;

  replanner.adopt(nominal);
  const double nominal_end = replanner.end_time_s();
  const double t_cap = opt.max_time_factor * std::max(nominal_end, 1.0);
  const double period = opt.replan_every_s > 0.0 ? opt.replan_every_s : 1e300;
  double next_replan = !opt.replan ? 1e300 : opt.replan_at_start ? 0.0 : period;

  plant.reset(out.draws.start, 0.0);
  State x = plant.state();
  double t = 0.0;
  const auto record = [&](const State& s, double ts, const Control& uc, const Control& ua) {
    if (!opt.record_trajectory) return;
    out.states.push_back(s);
    out.times_s.push_back(ts);
    out.commanded.push_back(uc);
    out.applied.push_back(ua);
  };
  const auto check_state = [&](const State& s, double ts) {
    out.min_clearance_m = std::min(out.min_clearance_m, detail::closed_loop::clearance_of(truth_checker, s));
    if (out.collision_free && !truth_checker.state_valid(s)) {
      out.collision_free = false;
      out.first_violation_time_s = ts;
    }
  };
  check_state(x, 0.0);

  constexpr double kEps = 1e-9;
  ActuatorPiece pieces[kMaxActuatorPieces];
  for (int guard = 0; guard < 10000000; ++guard) {
    if (t >= next_replan - kEps) {
      const State est = navigation.estimate(x, t);
      const bool initial = t <= kEps;
      const double budget = initial && opt.initial_budget_s > 0.0 ? opt.initial_budget_s : opt.replan_budget_s;
      if (opt.cold_probe && !initial) {
        if (budget > 0.0) replanner.planner().set_time_budget_s(budget);
        const auto& c = replanner.planner().plan(est);
        out.cold_latency_s.push_back(c.planning_time_s);
        if (!c.solved()) ++out.cold_unsolved;
      }
      const auto& r = replanner.replan(est, t, budget);
      if (initial) {
        out.initial_plan_solved = r.solved();
        out.initial_plan_latency_s = r.planning_time_s;
      } else {
        ++out.replans;
        out.replan_latency_s.push_back(r.planning_time_s);
        if (!r.solved()) ++out.replans_unsolved;
        if (r.warm_started) ++out.replans_warm;
      }
      next_replan += period;
      while (next_replan <= t + kEps) next_replan += period;
    }
    const double t_end = std::min(replanner.end_time_s(), t_cap);
    if (t >= t_end - kEps) break;
    // The segment under way on the adopted plan's clock, and where this stretch stops.
    const double off = replanner.plan_time_offset_s();
    const std::vector<double>& ts = replanner.times_s();
    std::size_t i = 0;
    while (i + 1 < ts.size() && ts[i + 1] + off <= t + kEps) ++i;
    if (i >= replanner.controls().size()) break;
    const Control uc = replanner.controls()[i];
    const double seg_end = ts[i + 1] + off;
    const double stop = std::min({seg_end, next_replan, t_end});
    const double dt = stop - t;
    if (!(dt > kEps)) {
      t = stop;  // a sliver below the tolerance: skip it
      continue;
    }
    const int n_pieces = std::clamp(actuator.apply(uc, dt, pieces), 1, kMaxActuatorPieces);
    for (int p = 0; p < n_pieces; ++p) {
      const Control& ua = pieces[p].applied_body;
      const double h = p + 1 == n_pieces ? stop - t : pieces[p].duration_s;
      if (!(h > 0.0)) continue;
      record(x, t, uc, ua);
      plant.advance(ua, h);
      const State nx = plant.state();
      const double nt = p + 1 == n_pieces ? stop : t + h;
      out.delta_v_mps += ua.segment<3>(kThrust).norm() * (nt - t) / mass_kg;
      if (out.collision_free && !detail::closed_loop::edge_ok(truth_checker, x, ua, nx, nt - t)) {
        out.collision_free = false;
        out.first_violation_time_s = t;
      }
      x = nx;
      t = nt;
      check_state(x, t);
    }
  }
  record(x, t, Control::Zero(), Control::Zero());
  out.duration_s = t;
  out.final_errors = goal.errors(x);
  out.in_goal = x.allFinite() && goal.contains(x);
  out.success = out.in_goal && out.collision_free;
  return out;
}

//! One run with the default truth models: the scenario's own dynamics (ModelPlant with
//! opt.refinement), the dispersed actuators and white-noise navigation of opt.dispersions.
//! `dynamics` and `model_options` are the planner's own (the truth is its model, finer).
template <class Checker, class Dynamics, class TruthChecker>
RunOutcome simulate_run(Replanner<Checker, Dynamics>& replanner,
                        const typename Replanner<Checker, Dynamics>::ResultType& nominal, const State& nominal_start,
                        const SpacecraftParams& craft, const GoalRegion& goal, const ModelOptions& model_options,
                        const Dynamics& dynamics, const TruthChecker& truth_checker,
                        const ClosedLoopOptions& opt, std::uint64_t seed, int index = 0) {
  ModelPlant<Dynamics> plant(craft, model_options, dynamics, opt.refinement);
  DispersedActuator actuator = opt.dispersions.actuator();
  WhiteNoiseNavigation navigation = opt.dispersions.navigation_model();
  return simulate_run(replanner, nominal, nominal_start, goal, truth_checker, opt, seed, index, plant, actuator,
                      navigation);
}

}  // namespace sbmpo::spacecraft
