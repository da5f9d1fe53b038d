#pragma once
//! @file closed_loop.hpp
//! Closed-loop simulation and Monte Carlo campaigns: fly a plan with dispersed actuators from a
//! dispersed start, replan every `replan_every_s` from a navigation estimate (replanner.hpp), and
//! judge the executed TRUE trajectory against the goal and the obstacle checker.
//!
//! One run (simulate_run):
//!  - its dispersions come from one 64-bit run seed (std::mt19937_64, whose output sequence the
//!    C++ standard fixes, and Box-Muller Gaussians written here, not the implementation-defined
//!    std::normal_distribution), so a run is reproduced from its seed alone; the campaign gives
//!    run k the seed run_seed(campaign_seed, k);
//!  - the start is the problem's start plus Gaussian errors (position m and velocity m/s in the
//!    target frame T, attitude as a small rotation about the body axes, rad, body rate rad/s);
//!  - the actuators are dispersed for the whole run: thrust (1 + e_k) u_k per body axis k, then
//!    turned by a fixed small misalignment rotation (rotation vector with per-axis sigma);
//!    torque (1 + f_k) tau_k per body axis;
//!  - the truth is integrated with the scenario's own dynamics (spacecraft_derivative of
//!    model.hpp with the FreeSpace or Hcw policy) by RK4 with `refinement` (>= 4) times the
//!    sub-steps the planner's model takes over the same segment, quaternion renormalised after
//!    each sub-step;
//!  - closed loop: at replan_every_s, 2 replan_every_s, ... (in flight, `replan_budget_s`; and
//!    at t = 0 with `initial_budget_s` when replan_at_start) the planner replans
//!    from the truth plus a navigation error, warm-started from the remainder of the plan being
//!    flown; when a replan finds nothing the plan being flown is kept; open loop: the nominal
//!    plan is flown as it is;
//!  - the run stops at the end of the plan being flown (a plan whose start is already inside the
//!    goal ends at once), or at `max_time_factor` times the nominal duration;
//!  - success: the true final state is inside the goal tolerance, and every truth sample passed
//!    the checker's state check and every truth sub-step its edge check (edge_collision_free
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
  int refinement = 4;              //!< truth sub-steps per planner sub-step (>= 4 is enforced)
  double max_time_factor = 4.0;    //!< stop after this many nominal durations at most
  bool record_trajectory = true;   //!< keep the executed trajectory in the outcome
  //! Benchmark probe: before each in-flight replan, also plan COLD (no warm start) from the same
  //! estimate with the same budget, and record its latency (the run still flies the warm plan).
  bool cold_probe = false;
};

//! The per-run draws (what the seed gives, apart from the navigation errors drawn at replans).
struct RunDraws {
  State start = State::Zero();                                     //!< dispersed true start
  Eigen::Vector3d thrust_scale = Eigen::Vector3d::Ones();          //!< 1 + e_k
  Quat thrust_misalignment = quat_identity();                      //!< body to body
  Eigen::Vector3d torque_scale = Eigen::Vector3d::Ones();          //!< 1 + f_k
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
  //! refinement) or the run hit kMaxSimulationSteps; nothing was flown past that point.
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
  std::vector<double> cold_latency_s;    //!< cold_probe: planning_time_s of the cold plans
  int cold_unsolved = 0;                 //!< cold_probe: cold plans that found nothing
  bool initial_plan_solved = false;      //!< the t = 0 plan from the estimated start (closed loop)
  bool initial_plan_attempted = false;   //!< a t = 0 plan was made (replan_at_start)
  double initial_plan_latency_s = 0.0;   //!< its planning_time_s (meaningless unless attempted)
  RunDraws draws;
  // The executed truth: states[i] at times_s[i]; commanded[i] / applied[i] held to times_s[i+1]
  // (the last row's are zero). Body frame controls, N and N m.
  std::vector<State> states;
  std::vector<double> times_s;
  std::vector<Control> commanded, applied;
};

//! The seed of run `index` of a campaign seeded `campaign_seed` (splitmix64 of both).
inline std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t index) noexcept {
  const auto mix = [](std::uint64_t z) noexcept {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  return mix(mix(campaign_seed) ^ (index * 0xD1B54A32D192ED03ULL + 1));
}

namespace detail::closed_loop {

//! A standard normal from two 53-bit uniforms in (0, 1) (Box-Muller, cosine branch).
inline double gaussian(std::mt19937_64& g) noexcept {
  const double u1 = (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}
inline Eigen::Vector3d gaussian3(std::mt19937_64& g, double sigma) noexcept {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = sigma * gaussian(g);  // always drawn: the sequence is fixed
  return v;
}
//! x with errors: r and v in T, attitude turned by a body-axes rotation vector, omega in B.
inline State perturb(const State& x, const Eigen::Vector3d& dr, const Eigen::Vector3d& dv,
                     const Eigen::Vector3d& dphi, const Eigen::Vector3d& dw) noexcept {
  State y = x;
  y.segment<3>(kPos) += dr;
  y.segment<3>(kVel) += dv;
  Quat q = quat_normalized(quat_multiply(x.segment<4>(kQuat), quat_from_rotation_vector_rad(dphi)));
  if (q[0] < 0.0) q = -q;
  y.segment<4>(kQuat) = q;
  y.segment<3>(kOmega) += dw;
  return y;
}

template <class C, class = void>
struct has_min_clearance : std::false_type {};
template <class C>
struct has_min_clearance<C, std::void_t<decltype(static_cast<double>(
                                std::declval<const C&>().min_clearance(std::declval<const State&>())))>>
    : std::true_type {};

//! The obstacle clearance of `s`, m: the checker's own min_clearance, or that of the first part
//! of a composite checker (sbmpo::AllOf<ObstacleField, ...>: the obstacles come first); +inf
//! when neither has one.
template <class C, class = void>
struct has_first_part : std::false_type {};
template <class C>
struct has_first_part<C, std::void_t<decltype(std::declval<const C&>().template get<0>())>> : std::true_type {};

template <class C>
double clearance_of(const C& c, const State& s) noexcept {
  if constexpr (has_min_clearance<C>::value) {
    return c.min_clearance(s);
  } else if constexpr (has_first_part<C>::value) {
    return clearance_of(c.template get<0>(), s);
  } else {
    (void)c;
    (void)s;
    return std::numeric_limits<double>::infinity();
  }
}

//! True when the obstacles (the checker, or the first part of a composite one) reject `s`.
template <class C>
bool obstacles_reject(const C& c, const State& s) noexcept {
  if constexpr (has_first_part<C>::value) return !c.template get<0>().state_valid(s);
  else return !c.state_valid(s);
}

template <class C>
bool edge_ok(const C& c, const State& a, const Control& u, const State& b, double dt) noexcept;

//! True when the obstacles (the checker, or the first part of a composite one) reject the edge.
template <class C>
bool obstacles_reject_edge(const C& c, const State& a, const Control& u, const State& b, double dt) noexcept {
  if constexpr (has_first_part<C>::value) return !edge_ok(c.template get<0>(), a, u, b, dt);
  else return !edge_ok(c, a, u, b, dt);
}

template <class C>
bool edge_ok(const C& c, const State& a, const Control& u, const State& b, double dt) noexcept {
  if constexpr (spacecraft::detail::has_edge_collision_free_u<C>::value) {
    return static_cast<bool>(c.edge_collision_free(a, u, b, dt));
  } else if constexpr (spacecraft::detail::has_edge_collision_free<C>::value) {
    return static_cast<bool>(c.edge_collision_free(a, b, dt));
  } else if constexpr (spacecraft::detail::has_edge_valid_u<C>::value) {
    return static_cast<bool>(c.edge_valid(a, u, b, dt));
  } else {
    return static_cast<bool>(c.edge_valid(a, b, dt));
  }
}

}  // namespace detail::closed_loop

//! The per-run draws of `seed` (start and actuators); the navigation errors follow in the same
//! generator, 12 draws per replan.
inline RunDraws draw_run(std::mt19937_64& g, const State& nominal_start, const Dispersions& d) noexcept {
  using detail::closed_loop::gaussian3;
  RunDraws w;
  const Eigen::Vector3d dr = gaussian3(g, d.start_position_m);
  const Eigen::Vector3d dv = gaussian3(g, d.start_velocity_mps);
  const Eigen::Vector3d dphi = gaussian3(g, d.start_attitude_rad);
  const Eigen::Vector3d dw = gaussian3(g, d.start_angular_velocity_radps);
  w.start = detail::closed_loop::perturb(nominal_start, dr, dv, dphi, dw);
  w.thrust_scale = Eigen::Vector3d::Ones() + gaussian3(g, d.thrust_scale);
  w.thrust_misalignment = quat_from_rotation_vector_rad(gaussian3(g, d.thrust_misalignment_rad));
  w.torque_scale = Eigen::Vector3d::Ones() + gaussian3(g, d.torque_scale);
  return w;
}

//! The control the dispersed actuators deliver for the command `u` (body frame).
inline Control applied_control(const RunDraws& w, const Control& u) noexcept {
  Control a;
  const Eigen::Vector3d f = w.thrust_scale.cwiseProduct(u.segment<3>(kThrust));
  a.segment<3>(kThrust) = rotate(w.thrust_misalignment, f);
  a.segment<3>(kTorque) = w.torque_scale.cwiseProduct(u.segment<3>(kTorque));
  return a;
}

//! One run. `replanner` wraps a configured RendezvousPlanner (its goal is the problem's), `nominal`
//! the plan from the undispersed start (flown open loop, and the first warm start closed loop),
//! `dynamics` the truth's relative-motion policy (the planner's own), `truth_checker` the
//! success checker. `replanner` is reused across runs (it holds no state between them).
template <class Checker, class Dynamics, class TruthChecker>
RunOutcome simulate_run(Replanner<Checker, Dynamics>& replanner,
                        const typename Replanner<Checker, Dynamics>::ResultType& nominal, const State& nominal_start,
                        const SpacecraftParams& craft, const GoalRegion& goal, const ModelOptions& model_options,
                        const Dynamics& dynamics, const TruthChecker& truth_checker,
                        const ClosedLoopOptions& opt, std::uint64_t seed, int index = 0) {
  using detail::closed_loop::gaussian3;
  RunOutcome out;
  out.index = index;
  out.seed = seed;
  std::mt19937_64 g(seed);
  out.draws = draw_run(g, nominal_start, opt.dispersions);
  const RunDraws& w = out.draws;
  const Dispersions& d = opt.dispersions;

  // The truth model: no checker (checks are done here), the planner's sub-step rule.
  const SpacecraftModel<NoObstacles, Dynamics> truth(craft, NoObstacles{}, model_options, dynamics);
  const int refine = std::min(std::max(4, opt.refinement), limits::kMaxRefinement);
  if (!(opt.replan_every_s >= limits::kMinReplanPeriod_s) && opt.replan) {
    out.aborted = true;  // a period below the bound would replan without end
    return out;
  }

  if (!replanner.adopt(nominal)) {  // longer than the replanner's capacity: nothing to fly
    out.aborted = true;
    return out;
  }
  const double nominal_end = replanner.end_time_s();
  const double t_cap = opt.max_time_factor * std::max(nominal_end, 1.0);
  const double period = opt.replan_every_s > 0.0 ? opt.replan_every_s : 1e300;
  double next_replan = !opt.replan ? 1e300 : opt.replan_at_start ? 0.0 : period;

  State x = w.start;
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
      out.obstacle_contact = detail::closed_loop::obstacles_reject(truth_checker, s);
      out.rule_violation = !out.obstacle_contact;
    }
  };
  check_state(x, 0.0);

  constexpr double kEps = 1e-9;
  for (long long guard = 0;; ++guard) {
    if (guard >= limits::kMaxSimulationSteps) {
      out.aborted = true;
      break;
    }
    if (t >= next_replan - kEps) {
      const State est = detail::closed_loop::perturb(
          x, gaussian3(g, d.navigation_position_m), gaussian3(g, d.navigation_velocity_mps),
          gaussian3(g, d.navigation_attitude_rad), gaussian3(g, d.navigation_angular_velocity_radps));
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
        out.initial_plan_attempted = true;
        out.initial_plan_solved = r.solved();
        out.initial_plan_latency_s = r.planning_time_s;
      } else {
        ++out.replans;
        out.replan_latency_s.push_back(r.planning_time_s);
        if (!r.solved() || !replanner.last_adopted()) ++out.replans_unsolved;  // kept the old plan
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
    const Control ua = applied_control(w, uc);
    // int64 product, capped: refinement x sub-steps cannot overflow (limits.hpp).
    const long long n_wide = static_cast<long long>(refine) * static_cast<long long>(truth.substeps_for(x, dt));
    const int n = static_cast<int>(std::min<long long>(std::max<long long>(n_wide, 1), limits::kMaxTruthSubsteps));
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      record(x, t, uc, ua);
      const State nx = truth.step(x, ua, h, 1);
      const double nt = (k + 1 == n) ? stop : t + h;
      out.delta_v_mps += ua.segment<3>(kThrust).norm() * (nt - t) / craft.mass_kg;
      if (out.collision_free && !detail::closed_loop::edge_ok(truth_checker, x, ua, nx, nt - t)) {
        out.collision_free = false;
        out.first_violation_time_s = t;
        out.obstacle_contact = detail::closed_loop::obstacles_reject_edge(truth_checker, x, ua, nx, nt - t);
        out.rule_violation = !out.obstacle_contact;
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
  out.success = out.in_goal && out.collision_free && !out.aborted;
  return out;
}

//! p-quantile (p in [0, 1]) by linear interpolation between order statistics; 0 when empty.
inline double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Spread {
  double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};
inline Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  s.p50 = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  s.p99 = quantile(v, 0.99);
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

//! A campaign's statistics over its runs.
struct CampaignSummary {
  int runs = 0, successes = 0, in_goal = 0;
  int collisions = 0;       //!< runs whose truth touched an obstacle
  int rule_violations = 0;  //!< runs whose truth broke another rule of the checker (approach), no contact
  int aborted = 0;          //!< runs stopped by a limits.hpp bound
  Spread delta_v_mps, position_error_m, velocity_error_mps, attitude_error_rad, rate_error_radps;
  Spread replans_per_run, replan_latency_s, duration_s, initial_plan_latency_s;
  int replans_unsolved = 0, replans_warm = 0, replans_total = 0, initial_plans_unsolved = 0;
  int initial_plans = 0;  //!< runs that planned at t = 0 (replan_at_start)
  double worst_clearance_m = std::numeric_limits<double>::infinity();
  double success_rate() const noexcept { return runs > 0 ? static_cast<double>(successes) / runs : 0.0; }
};

inline CampaignSummary summarize(const std::vector<RunOutcome>& runs) {
  CampaignSummary s;
  std::vector<double> dv, pe, ve, ae, we, rp, lat, du, init;
  for (const RunOutcome& r : runs) {
    ++s.runs;
    s.successes += r.success ? 1 : 0;
    s.in_goal += r.in_goal ? 1 : 0;
    s.collisions += (!r.collision_free && !r.rule_violation) ? 1 : 0;  // unclassified counts as contact
    s.rule_violations += (!r.collision_free && r.rule_violation) ? 1 : 0;
    s.aborted += r.aborted ? 1 : 0;
    s.replans_unsolved += r.replans_unsolved;
    s.replans_warm += r.replans_warm;
    s.replans_total += r.replans;
    s.initial_plans_unsolved += (r.initial_plan_attempted && !r.initial_plan_solved) ? 1 : 0;
    if (r.initial_plan_attempted) {
      init.push_back(r.initial_plan_latency_s);
      ++s.initial_plans;
    }
    s.worst_clearance_m = std::min(s.worst_clearance_m, r.min_clearance_m);
    dv.push_back(r.delta_v_mps);
    pe.push_back(r.final_errors.position_m);
    ve.push_back(r.final_errors.velocity_mps);
    ae.push_back(r.final_errors.attitude_rad);
    we.push_back(r.final_errors.angular_velocity_radps);
    rp.push_back(static_cast<double>(r.replans));
    du.push_back(r.duration_s);
    lat.insert(lat.end(), r.replan_latency_s.begin(), r.replan_latency_s.end());
  }
  s.delta_v_mps = spread(dv);
  s.position_error_m = spread(pe);
  s.velocity_error_mps = spread(ve);
  s.attitude_error_rad = spread(ae);
  s.rate_error_radps = spread(we);
  s.replans_per_run = spread(rp);
  s.replan_latency_s = spread(lat);
  s.duration_s = spread(du);
  s.initial_plan_latency_s = spread(init);
  return s;
}

}  // namespace sbmpo::spacecraft
