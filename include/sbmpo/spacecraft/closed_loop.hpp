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
//!    spacecraft/sim/ has the others behind the same seams (TruthPlant: planner or two-body + J2;
//!    ThrusterActuator: on-off PWM thrusters with those dispersions; GaussMarkovNavigation);
//!  - closed loop: guidance (flight/guidance.hpp) runs one cycle per control period (or per
//!    plan segment without a control rate) from the navigation estimate: it replans at
//!    replan_every_s, 2 replan_every_s, ... (warm-started from the rest of the plan being
//!    flown; at t = 0 too with replan_at_start, budget initial_budget_s), certifies the plan
//!    being flown (supervise), falls back (coast, avoid, hold) when no certified plan is
//!    available and resumes on the next certified replan, and commands the tracking law about
//!    the plan (control_rate_hz > 0) or the plan's controls as they are; open loop: the nominal
//!    plan's controls as they are, nothing else;
//!  - the truth is recorded and checked once per actuator piece: each row of the executed
//!    trajectory holds one applied control;
//!  - the run stops at the end of the plan being flown (a plan whose start is already inside the
//!    goal ends at once; a fallback is not a plan; in a docking's committed final approach a
//!    chaser still closing on the port coasts on to it), or at `max_time_factor` times the nominal
//!    duration; in a docking (supervisor.arrival enabled, flight/arrival.hpp) also at the first
//!    truth state inside the arrival region (capture envelope or goal): the mechanism latches;
//!    or at the first one at the port's plane outside it: a failed capture, counted as contact;
//!  - success: the true final state is inside the goal tolerance (or, with opt.capture, inside
//!    the docking port's capture envelope, approach_capture.hpp), and every truth sample passed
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
#include <ctime>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/constraints/approach_capture.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/flight/actuator.hpp"
#include "sbmpo/spacecraft/flight/campaign_summary.hpp"
#include "sbmpo/spacecraft/flight/checks.hpp"
#include "sbmpo/spacecraft/flight/guidance.hpp"
#include "sbmpo/spacecraft/flight/navigation.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/flight/random.hpp"
#include "sbmpo/spacecraft/flight/run_outcome.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/limits.hpp"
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
  //! Tracking control between replans (flight/tracking.hpp), Hz; 0: the plan's controls held
  //! as they are over each segment (no feedback).
  double control_rate_hz = 1.0;
  bool supervise = true;           //!< certify every cycle and fall back (flight/guidance.hpp)
  double retry_every_s = 10.0;     //!< replan attempts while a fallback is flown, s
  SupervisorOptions supervisor{};  //!< certification horizon, abort horizon, fallback candidates
  TrackingDesign tracking{};       //!< how the tracking gains are chosen from the vehicle
  //! A docking port's capture envelope (approach_capture.hpp): when enabled, a run's end is
  //! judged by it instead of the goal tolerance (make_capture_region of the problem's rules).
  CaptureRegion capture{};

  //! The guidance these options fly (open loop: no replan, no supervisor, no feedback).
  GuidanceOptions guidance() const noexcept {
    GuidanceOptions g;
    g.replan = replan;
    g.replan_every_s = replan_every_s;
    g.replan_budget_s = replan_budget_s;
    g.replan_at_start = replan_at_start;
    g.initial_budget_s = initial_budget_s;
    g.control_rate_hz = replan ? control_rate_hz : 0.0;
    g.supervise = replan && supervise;
    g.retry_every_s = retry_every_s;
    g.tracking = tracking;
    g.supervisor = supervisor;
    return g;
  }
};

namespace detail::closed_loop {

//! This thread's CPU time, s (0 where the platform has no per-thread clock).
inline double thread_cpu_s() noexcept {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
#endif
  return 0.0;
}

template <class P, class = void>
struct has_plant_ok : std::false_type {};
template <class P>
struct has_plant_ok<P, std::void_t<decltype(static_cast<bool>(std::declval<const P&>().ok()))>> : std::true_type {};

//! False when the plant has ok() and it reports a failed integration.
template <class P>
bool plant_ok(const P& p) noexcept {
  if constexpr (has_plant_ok<P>::value) return p.ok();
  else return true;
}

//! The control a truth piece is judged with: the applied torque; per body axis, the thrust of
//! the COMMANDED thrusters (the command's sign, |applied| or |commanded| whichever is larger; a
//! thruster not commanded does not fire), scaled up to the applied force's norm when shorter.
//! The plume rule then sees which thrusters fire, and the obstacle check's deviation bound a
//! force no smaller than the applied one.
inline Control firing_control(const Control& commanded, const Control& applied) noexcept {
  Control f = applied;
  for (int k = 0; k < 3; ++k) {
    const double c = commanded[kThrust + k];
    f[kThrust + k] = c == 0.0 ? 0.0 : std::copysign(std::fmax(std::fabs(applied[kThrust + k]), std::fabs(c)), c);
  }
  const double n = f.segment<3>(kThrust).norm(), na = applied.segment<3>(kThrust).norm();
  if (n > 0.0 && n < na) f.segment<3>(kThrust) *= na / n;
  return f;
}

template <class A, class = void>
struct has_actuator_draws : std::false_type {};
template <class A>
struct has_actuator_draws<A, std::void_t<decltype(ActuatorDraws(std::declval<const A&>().draws()))>>
    : std::true_type {};

}  // namespace detail::closed_loop

//! One run with the given truth models (plant.hpp, actuator.hpp, navigation.hpp). `replanner`
//! wraps a configured RendezvousPlanner (its goal is the problem's; its craft the chaser, or the
//! chaser with a thrust reserve kept for the feedback), `nominal` the plan from the undispersed
//! start `nominal_start` (flown open loop, and the first warm start closed loop), `vehicle` the
//! real chaser (guidance's gains and limits; the delta-v's mass), `goal` the success region,
//! `truth_checker` the success checker, `certify_checker` the checker guidance certifies plans
//! and verifies fallbacks with (nullptr: the planner's), `contact_checker` its no-margin
//! counterpart (optional; guidance.hpp says what for). The models are reset here from the run
//! seed: the start dispersion from the run seed itself, the actuator and the navigation from
//! their own streams (random.hpp). `replanner` is reused across runs (it holds no state between
//! them).
template <class Checker, class Dynamics, class TruthChecker, class Plant, class Actuator, class Navigation>
RunOutcome simulate_run(Replanner<Checker, Dynamics>& replanner,
                        const typename Replanner<Checker, Dynamics>::ResultType& nominal, const State& nominal_start,
                        const SpacecraftParams& vehicle, const GoalRegion& goal, const TruthChecker& truth_checker, const ClosedLoopOptions& opt,
                        std::uint64_t seed, int index, Plant& plant, Actuator& actuator, Navigation& navigation,
                        const Checker* certify_checker = nullptr, const Checker* contact_checker = nullptr) {
  static_assert(check_plant<Plant>::value, "Plant interface (flight/plant.hpp): reset, advance, state, time_s");
  static_assert(check_actuator<Actuator>::value, "Actuator interface (flight/actuator.hpp): reset, apply");
  static_assert(check_navigation<Navigation>::value, "Navigation interface (flight/navigation.hpp): reset, estimate");
  using detail::flight::clearance_of;
  using detail::flight::edge_ok;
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
  const double mass_kg = vehicle.mass_kg;
  if (replanner.planner().model() == nullptr) return out;  // an unconfigured planner: nothing to fly

  if (!(opt.replan_every_s >= limits::kMinReplanPeriod_s) && opt.replan) {
    out.aborted = true;  // a period below the bound would replan without end
    return out;
  }
  Guidance<Checker, Dynamics> guidance(replanner, opt.guidance(), vehicle, certify_checker, contact_checker);
  guidance.start(nominal, 0.0);
  if (!replanner.last_adopted()) {  // longer than the replanner's capacity: nothing to fly
    out.aborted = true;
    return out;
  }
  const double t_cap = opt.max_time_factor * std::max(replanner.end_time_s(), 1.0);

  plant.reset(out.draws.start, 0.0);
  State x = plant.state();
  double t = 0.0;
  FlightMode mode = FlightMode::Nominal;
  State est = x;
  const auto record = [&](const State& s, double ts, const Control& uc, const Control& ua) {
    if (!opt.record_trajectory) return;
    out.states.push_back(s);
    out.times_s.push_back(ts);
    out.commanded.push_back(uc);
    out.applied.push_back(ua);
    out.estimates.push_back(est);
    out.modes.push_back(mode);
  };
  const auto check_state = [&](const State& s, double ts) {
    const double c = clearance_of(truth_checker, s);
    out.min_clearance_m = std::min(out.min_clearance_m, c);
    if (is_fallback(mode)) out.fallback_min_clearance_m = std::min(out.fallback_min_clearance_m, c);
    if (out.collision_free && !truth_checker.state_valid(s)) {
      out.collision_free = false;
      out.first_violation_time_s = ts;
      out.obstacle_contact = detail::flight::obstacles_reject(truth_checker, s);
      out.rule_violation = !out.obstacle_contact;
    }
  };
  const auto tally = [&](const CycleReport& c) {
    ++out.cycles;
    out.saturated_cycles += c.saturated ? 1 : 0;
    out.certification_failures += c.certification_failed ? 1 : 0;
    out.uncertified_cycles += c.flying_uncertified ? 1 : 0;
    const ReplanReport& r = c.replan;
    if (r.cause != ReplanCause::None) {
      if (r.initial) {
        out.initial_plan_attempted = true;
        out.initial_plan_solved = r.solved;
        out.initial_plan_latency_s = r.latency_s;
      } else {
        ++out.replans;
        out.replan_latency_s.push_back(r.latency_s);
        out.replan_expansions.push_back(static_cast<double>(r.expansions));
        if (!r.solved) ++out.replans_unsolved;  // kept the plan being flown (or a fallback)
        if (r.solved && !r.certified) ++out.replans_uncertified;
        if (r.warm) ++out.replans_warm;
      }
    }
    if (c.fallback_entered) {
      ++out.fallbacks[static_cast<int>(c.fallback.mode)];
      out.fallbacks_unverified += c.fallback.verified ? 0 : 1;
      if (opt.record_trajectory)
        out.fallback_events.push_back({t, c.fallback.mode, est.segment<3>(kPos), c.fallback.predicted_clearance_m,
                                       c.fallback.verified, c.fallback.clear_for_s,
                                       c.certification_failed ? c.certificate.failed_at_s - t : -1.0});
    }
  };
  check_state(x, 0.0);

  constexpr double kEps = 1e-9;
  bool arrived = false;  // docked: the truth entered supervisor.arrival
  ActuatorPiece pieces[kMaxActuatorPieces];
  for (long long guard = 0;; ++guard) {
    if (guard >= limits::kMaxSimulationSteps) {
      out.aborted = true;
      break;
    }
    est = navigation.estimate(x, t);
    if (opt.cold_probe && t > kEps && guidance.replan_due(t)) {
      const double budget = opt.replan_budget_s;
      if (budget > 0.0) replanner.planner().set_time_budget_s(budget);
      const auto& c = replanner.planner().plan(est);
      out.cold_latency_s.push_back(c.planning_time_s);
      if (!c.solved()) ++out.cold_unsolved;
    }
    const double cpu0 = detail::closed_loop::thread_cpu_s();
    const CycleReport& c = guidance.cycle(t, est);
    const double cpu = detail::closed_loop::thread_cpu_s() - cpu0;
    if (c.replan.cause != ReplanCause::None && !c.replan.initial) out.replan_cycle_cpu_s.push_back(cpu);
    else out.cycle_cpu_s.push_back(cpu);
    mode = c.mode;
    tally(c);
    // A docking whose plan has ended short of the port, in the committed final approach and
    // still closing: it coasts in (no thrust) until it arrives, or the time cap.
    // (Closing: the estimated velocity along the port's axis, not the estimated position, which
    // may lie a few centimetres past the port.)
    const bool coast_in = c.plan_finished && opt.supervisor.arrival.committed(est) &&
                          -est.segment<3>(kVel).dot(opt.supervisor.arrival.axis) > 0.0;
    if ((c.plan_finished && !coast_in) || t >= t_cap - kEps) break;
    double stop = std::min(coast_in ? t + 1.0 : c.hold_until_s, t_cap);
    if (!(stop - t > kEps)) stop = t + 1e-6;  // a sliver below the tolerance: step over it
    const Control uc = coast_in ? Control::Zero() : c.command_body;
    const double dt = stop - t;
    const int n_pieces = std::clamp(actuator.apply(uc, dt, pieces), 1, kMaxActuatorPieces);
    for (int p = 0; p < n_pieces; ++p) {
      const Control& ua = pieces[p].applied_body;
      const double h = p + 1 == n_pieces ? stop - t : pieces[p].duration_s;
      if (!(h > 0.0) || t + h == t) continue;  // a piece the clock cannot resolve is no row
      record(x, t, uc, ua);
      plant.advance(ua, h);
      const State nx = plant.state();
      const double nt = p + 1 == n_pieces ? stop : t + h;
      out.delta_v_mps += ua.segment<3>(kThrust).norm() * (nt - t) / mass_kg;
      out.propellant_delta_v_mps += ua.segment<3>(kThrust).lpNorm<1>() * (nt - t) / mass_kg;
      if (is_fallback(mode)) out.fallback_time_s += nt - t;
      // The edge is judged with the thrusters that FIRE (the command's per-axis signs), not the
      // applied force: a thrust misalignment tilts a lateral thruster's force a little toward
      // the port without firing the thruster that exhausts at it (the plume rule). Its
      // magnitude is at least the applied force's (the obstacle check's deviation bound).
      const Control firing = detail::closed_loop::firing_control(uc, ua);
      if (out.collision_free && !edge_ok(truth_checker, x, firing, nx, nt - t)) {
        out.collision_free = false;
        out.first_violation_time_s = t;
        out.obstacle_contact = detail::flight::obstacles_reject_edge(truth_checker, x, firing, nx, nt - t);
        out.rule_violation = !out.obstacle_contact;
      }
      x = nx;
      t = nt;
      check_state(x, t);
      if (!detail::closed_loop::plant_ok(plant)) break;
      const bool docked = opt.supervisor.arrival.contains(x);
      if (docked || opt.supervisor.arrival.at_port_plane(x)) {
        // Contact with the docking mechanism: docked inside the envelope, else a failed capture
        // (the chaser meets the port outside it: a contact with the target).
        arrived = true;
        if (!docked && out.collision_free) {
          out.collision_free = false;
          out.first_violation_time_s = t;
          out.obstacle_contact = true;
          out.rule_violation = false;
        }
        break;
      }
    }
    if (arrived) break;
    if (!detail::closed_loop::plant_ok(plant)) {  // the truth cannot go on (its status says why)
      out.aborted = true;
      break;
    }
  }
  record(x, t, Control::Zero(), Control::Zero());
  out.duration_s = t;
  out.final_errors = goal.errors(x);
  out.in_goal = x.allFinite() && (opt.capture.enabled ? opt.capture.contains(x) : goal.contains(x));
  out.success = out.in_goal && out.collision_free && !out.aborted;
  return out;
}

//! One run with the default truth models: the scenario's own dynamics (ModelPlant with
//! opt.refinement), the dispersed actuators and white-noise navigation of opt.dispersions.
//! `craft` is the real chaser; `dynamics` and `model_options` are the planner's own (the truth is
//! its model, finer).
template <class Checker, class Dynamics, class TruthChecker>
RunOutcome simulate_run(Replanner<Checker, Dynamics>& replanner,
                        const typename Replanner<Checker, Dynamics>::ResultType& nominal, const State& nominal_start,
                        const SpacecraftParams& craft, const GoalRegion& goal, const ModelOptions& model_options,
                        const Dynamics& dynamics, const TruthChecker& truth_checker,
                        const ClosedLoopOptions& opt, std::uint64_t seed, int index = 0,
                        const Checker* certify_checker = nullptr, const Checker* contact_checker = nullptr) {
  ModelPlant<Dynamics> plant(craft, model_options, dynamics, opt.refinement);
  DispersedActuator actuator = opt.dispersions.actuator();
  WhiteNoiseNavigation navigation = opt.dispersions.navigation_model();
  return simulate_run(replanner, nominal, nominal_start, craft, goal, truth_checker, opt, seed, index, plant, actuator,
                      navigation, certify_checker, contact_checker);
}

}  // namespace sbmpo::spacecraft
