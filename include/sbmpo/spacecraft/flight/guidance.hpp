#pragma once
//! @file guidance.hpp
//! The guidance loop flight software runs, one call per control cycle: replan on schedule,
//! certify the plan being flown, fall back when it cannot be certified, and command the
//! vehicle (the tracking law about a plan, or the fallback's law). No I/O, no allocation, no
//! exceptions; each cycle is bounded: at most one replan (its budget) and one certification
//! (supervisor.hpp), plus one fallback choice when a fallback is entered.
//!
//! ### One cycle: cycle(t, estimate)
//!  1. Replan when due: at replan_every_s, 2 replan_every_s, ... while a plan is flown (at t = 0
//!     too with replan_at_start), and every retry_every_s while a fallback is flown. The replan
//!     is warm-started from the rest of the adopted plan (Replanner::propose) and ADOPTED ONLY
//!     WHEN SOLVED AND CERTIFIED (supervise) from the estimate; a fallback ends when one is.
//!  2. Certify the plan being flown (supervise; not when one was just adopted). When it fails,
//!     replan at once (unless a replan was already tried in this cycle); when that gives no
//!     certified plan, enter the fallback the supervisor chooses (coast, avoid, hold). A replan
//!     that fails therefore never leaves the vehicle flying a plan the checker rejected while
//!     a verified fallback exists (except in a committed final approach, supervisor.arrival:
//!     there the plan is flown on while its prediction keeps clear of the obstacles, to the port's plane); when none does (every candidate predicted to break the
//!     hazards within abort_horizon_s), a rejected plan whose prediction is still contact-free
//!     (the optional `contact` checker: no margin) is flown on, flagged flying_uncertified,
//!     rather than a fallback predicted to touch something.
//!  3. While a fallback is flown, each failed retry re-verifies it from the new estimate and
//!     chooses again when it no longer holds (an unverified one: always).
//!  4. Command: about a plan, the tracking law (tracking.hpp) at the plan's reference and
//!     feed-forward at t (control_rate_hz = 0: the plan's control as it is); coast: nothing;
//!     avoid: the burn along its direction (from the estimated attitude) until its end, then
//!     nothing; hold: brake, then keep station. The command is to be held until hold_until_s
//!     (the control period, cut at the plan's segment ends, the next replan and the burn's end).
//! Units SI, frames as in state.hpp; times on the flight clock, s.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sbmpo/spacecraft/flight/hazards.hpp"
#include "sbmpo/spacecraft/flight/plan_view.hpp"
#include "sbmpo/spacecraft/flight/supervisor.hpp"
#include "sbmpo/spacecraft/flight/tracking.hpp"
#include "sbmpo/spacecraft/replanner.hpp"

namespace sbmpo::spacecraft {

struct GuidanceOptions {
  bool replan = true;              //!< false: fly the adopted plan (and no retries)
  double replan_every_s = 60.0;    //!< replanning period while a plan is flown, s (> 0)
  //! Wall-clock budget of one in-flight replan, s; <= 0: the planner's own limits (with
  //! time_budget_s 0 and max_iterations N, a work budget of N expansions: deterministic).
  double replan_budget_s = 0.0;
  bool replan_at_start = false;    //!< replan at the start time too
  double initial_budget_s = 0.0;   //!< budget of that first replan (<= 0: replan_budget_s)
  double control_rate_hz = 1.0;    //!< tracking control rate; 0: no feedback, plan controls held per segment
  bool supervise = true;           //!< certify and fall back (false: adopt every solved replan, never fall back)
  double retry_every_s = 10.0;     //!< replan attempts while a fallback is flown, s
  TrackingDesign tracking{};       //!< how the gains are chosen (tracking.hpp)
  SupervisorOptions supervisor{};  //!< horizons and fallback candidates (supervisor.hpp)
};

//! Why a replan was tried.
enum class ReplanCause : int { None = 0, Scheduled, Certification, Retry };

struct ReplanReport {
  ReplanCause cause = ReplanCause::None;
  bool solved = false;      //!< the planner found a plan
  bool certified = false;   //!< ... and the supervisor certified it (or supervise is off)
  bool adopted = false;     //!< ... and it is now flown
  bool warm = false;        //!< the warm start was the first incumbent
  bool initial = false;     //!< the replan at the start time (replan_at_start)
  double latency_s = 0.0;   //!< the planner's planning_time_s (wall clock)
  int expansions = 0;       //!< the planner's iterations (its work)
};

struct CycleReport {
  Control command_body = Control::Zero();  //!< thrust N, torque N m, body frame
  FlightMode mode = FlightMode::Nominal;   //!< what the command flies (an avoid's drift: Coast)
  double hold_until_s = 0.0;               //!< hold the command until this flight time at most
  bool plan_finished = false;              //!< a plan is flown and it has ended: arrived
  bool saturated = false;                  //!< the tracking law clipped an axis
  bool certification_failed = false;       //!< the plan flown until now was not certified
  //! ... and is flown on, the final approach being committed (arrival.hpp, commit_range_m):
  //! its prediction keeps clear of the obstacles to the port's plane.
  bool committed = false;
  //! ... and is flown on all the same: no fallback could be verified and the plan's prediction
  //! is contact-free (the `contact` checker) over the certification horizon.
  bool flying_uncertified = false;
  Certificate certificate{};               //!< the certification of the plan flown (when checked)
  bool fallback_entered = false;           //!< a fallback was (re)chosen in this cycle
  FallbackChoice fallback{};               //!< ... that one
  ReplanReport replan{};                   //!< the replan of this cycle (cause None: none)
};

template <class Checker, class Dynamics>
class Guidance {
 public:
  using ReplannerT = Replanner<Checker, Dynamics>;
  using ResultType = typename ReplannerT::ResultType;
  using Hazards = decltype(hazards_of(std::declval<const Checker&>()));
  using ObstacleOnly = decltype(obstacle_hazards_of(std::declval<const Checker&>()));
  using Supervisor = SafetySupervisor<Checker, Hazards, Dynamics>;

  //! `replanner`'s facade must be configured (its model gives the dynamics). `vehicle` is the
  //! real chaser: its mass, inertia and limits set the tracking gains and the clipping, and the
  //! fallbacks' burns; a planner configured with less thrust than the vehicle has (a reserve)
  //! leaves the feedback that much authority about its plans. `certify` is the whole checker
  //! plans are certified with and fallbacks verified against (its hazards, hazards.hpp); nullptr:
  //! the planner's own. A certifying checker with smaller margins than the planner's leaves the
  //! difference to the tracking errors. `contact` (optional) is the whole checker with no margin
  //! at all: when no fallback can be verified, a rejected plan whose prediction is contact-free
  //! over the horizon is flown on rather than an unverified fallback. Checkers must stay in place
  //! while this object lives. No allocation.
  Guidance(ReplannerT& replanner, const GuidanceOptions& options, const SpacecraftParams& vehicle,
           const Checker* certify = nullptr, const Checker* contact = nullptr) noexcept
      : rp_(&replanner), opt_(options), certify_(certify != nullptr ? certify : &model().checker()),
        contact_(contact), hazards_(hazards_of(*certify_)), obstacles_(obstacle_hazards_of(contact != nullptr ? *contact : *certify_)),
        supervisor_(vehicle, model().options(), model().dynamics(), *certify_, hazards_,
                    TrackingController(vehicle, tracking_gains(vehicle, period_s(), options.tracking)), period_s(),
                    options.supervisor) {}
  //! The vehicle is the planner's own chaser, plans are certified with the planner's checker.
  Guidance(ReplannerT& replanner, const GuidanceOptions& options) noexcept
      : Guidance(replanner, options, replanner.planner().craft()) {}
  Guidance(const Guidance&) = delete;
  Guidance& operator=(const Guidance&) = delete;

  //! Fly `plan` from flight time t_s (adopted as it is: the plan made before the flight).
  void start(const ResultType& plan, double t_s) noexcept {
    (void)rp_->accept(plan, t_s);  // an oversized plan is not adopted (the caller sees last_adopted())
    mode_ = FlightMode::Nominal;
    next_replan_ = opt_.replan_at_start ? t_s : t_s + every();
    next_retry_ = t_s;
    start_s_ = t_s;
  }

  //! One control cycle at flight time t_s from the navigation estimate (file comment).
  const CycleReport& cycle(double t_s, const State& estimate) noexcept {
    CycleReport& rep = report_;
    rep = CycleReport{};
    constexpr double kEps = 1e-9;
    bool adopted = false;
    if (opt_.replan) {
      if (!is_fallback(mode_) && t_s >= next_replan_ - kEps) {
        adopted = try_replan(t_s, estimate, ReplanCause::Scheduled);
        schedule_after(t_s);
      } else if (is_fallback(mode_) && t_s >= next_retry_ - kEps) {
        adopted = try_replan(t_s, estimate, ReplanCause::Retry);
        next_retry_ = t_s + opt_.retry_every_s;
        if (adopted) schedule_after(t_s);
      }
    }
    if (opt_.supervise && !is_fallback(mode_) && !adopted) {
      const Certificate c = supervisor_.certify(adopted_plan_view(*rp_), t_s, estimate);
      rep.certificate = c;
      if (!c.ok) {
        rep.certification_failed = true;
        if (opt_.replan && rep.replan.cause == ReplanCause::None) {
          adopted = try_replan(t_s, estimate, ReplanCause::Certification);
          if (adopted) schedule_after(t_s);
        }
        if (!adopted && opt_.supervisor.arrival.committed(estimate) &&
            supervisor_.certify_against(obstacles_, adopted_plan_view(*rp_), t_s, estimate, true).ok) {
          // The committed final approach (arrival.hpp): flown on while clear of the obstacles.
          rep.flying_uncertified = true;
          rep.committed = true;
        } else if (!adopted) {
          // No verified fallback either: a plan predicted contact-free is the better bet than
          // a fallback predicted to touch something.
          const FallbackChoice f = choose(estimate);
          if (!f.verified && contact_ != nullptr &&
              supervisor_.certify_against(*contact_, adopted_plan_view(*rp_), t_s, estimate).ok) {
            rep.flying_uncertified = true;
          } else {
            enter_fallback(t_s, f);
          }
        }
      }
    } else if (is_fallback(mode_) && rep.replan.cause == ReplanCause::Retry && !adopted) {
      // Still falling back: does what is flown (the rest of the burn and the drift, or the hold)
      // still hold from the new estimate? An unverified fallback is chosen again at every retry.
      bool holds = false;
      if (fallback_.verified && mode_ == FlightMode::Hold) {
        holds = supervisor_.predict_hold(estimate).clear;
      } else if (fallback_.verified) {
        const double burn_left = mode_ == FlightMode::Avoid ? std::max(0.0, burn_end_ - t_s) : 0.0;
        const Eigen::Vector3d dir = burn_left > 0.0 ? fallback_.direction_T : Eigen::Vector3d::Zero();
        holds = supervisor_.predict(estimate, dir, burn_left).clear;
      }
      if (!holds) enter_fallback(t_s, choose(estimate));
    }
    command(t_s, estimate, rep);
    return rep;
  }

  FlightMode mode() const noexcept { return mode_; }
  //! When the next scheduled replan falls (while a plan is flown).
  double next_replan_s() const noexcept { return next_replan_; }
  //! Whether cycle(t_s, ...) will try a replan before anything else.
  bool replan_due(double t_s) const noexcept {
    if (!opt_.replan) return false;
    return is_fallback(mode_) ? t_s >= next_retry_ - 1e-9 : t_s >= next_replan_ - 1e-9;
  }
  const FallbackChoice& fallback() const noexcept { return fallback_; }
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  const Hazards& hazards() const noexcept { return hazards_; }
  const GuidanceOptions& options() const noexcept { return opt_; }
  ReplannerT& replanner() noexcept { return *rp_; }

 private:
  const SpacecraftModel<Checker, Dynamics>& model() const noexcept { return *rp_->planner().model(); }
  double period_s() const noexcept { return opt_.control_rate_hz > 0.0 ? 1.0 / opt_.control_rate_hz : 0.0; }
  double every() const noexcept { return opt_.replan_every_s > 0.0 ? opt_.replan_every_s : 1e300; }
  void schedule_after(double t_s) noexcept {
    while (next_replan_ <= t_s + 1e-9) next_replan_ += every();
  }

  bool try_replan(double t_s, const State& est, ReplanCause cause) noexcept {
    ReplanReport& r = report_.replan;
    r = ReplanReport{};
    r.cause = cause;
    r.initial = t_s <= start_s_ + 1e-9;
    const double budget = r.initial && opt_.initial_budget_s > 0.0 ? opt_.initial_budget_s : opt_.replan_budget_s;
    const ResultType& res = rp_->propose(est, t_s, budget);
    r.solved = res.solved();
    r.warm = res.warm_started;
    r.latency_s = res.planning_time_s;
    r.expansions = static_cast<int>(res.iterations);
    if (!r.solved) return false;
    r.certified = !opt_.supervise || supervisor_.certify(plan_view(res, t_s), t_s, est).ok;
    if (!r.certified) return false;
    if (!rp_->accept(res, t_s)) return false;  // beyond the reserved capacity: never adopted in part
    mode_ = FlightMode::Replan;
    r.adopted = true;
    return true;
  }

  FallbackChoice choose(const State& est) const noexcept {
    const Eigen::Vector3d axis = approach_axis_of(*certify_);
    Eigen::Vector3d retreat = axis;
    if (!(retreat.norm() > 0.0)) {
      const Eigen::Vector3d away = est.segment<3>(kPos) - rp_->planner().goal().position_m;
      retreat = away.norm() > 1e-9 ? Eigen::Vector3d(away.normalized()) : Eigen::Vector3d::Zero();
    }
    return supervisor_.choose_fallback(est, retreat);
  }

  void enter_fallback(double t_s, const FallbackChoice& f) noexcept {
    fallback_ = f;
    mode_ = fallback_.mode;
    burn_end_ = t_s + (mode_ == FlightMode::Avoid ? fallback_.burn_s : 0.0);
    station_ = false;
    next_retry_ = t_s + opt_.retry_every_s;
    report_.fallback_entered = true;
    report_.fallback = fallback_;
  }

  void command(double t_s, const State& est, CycleReport& rep) noexcept {
    const double period = period_s();
    const double cycle = period > 0.0 ? period : 1.0;  // the fallbacks' cycle without a control rate
    rep.mode = mode_;
    if (!is_fallback(mode_)) {
      const PlanView plan = adopted_plan_view(*rp_);
      if (plan.segments <= 0 || t_s >= plan.end_s() - 1e-9) {
        rep.plan_finished = true;
        rep.hold_until_s = t_s;
        return;
      }
      const int i = plan.segment_at(t_s);
      const Control& u_ff = plan.controls[i];
      if (period > 0.0) {
        const State ref = plan.reference_at(supervisor_.model(), i, t_s);
        rep.command_body =
            supervisor_.controller().command(est, ref, u_ff, &rep.saturated, supervisor_.thrust_mask(est));
      } else {
        rep.command_body = u_ff;
      }
      double until = plan.segment_end_s(i);
      if (period > 0.0) until = std::min(until, t_s + period);
      if (opt_.replan) until = std::min(until, next_replan_);
      rep.hold_until_s = until;
      return;
    }
    double until = t_s + cycle;
    if (opt_.replan) until = std::min(until, next_retry_);
    switch (mode_) {
      case FlightMode::Avoid:
        if (t_s < burn_end_ - 1e-9) {
          rep.command_body = supervisor_.burn_command(est, fallback_.direction_T);
          until = std::min(until, burn_end_);
        } else {
          rep.mode = FlightMode::Coast;
        }
        break;
      case FlightMode::Hold:
        if (!station_ && est.segment<3>(kVel).norm() < supervisor_.options().hold_speed_mps) {
          station_ = true;
          hold_point_ = est.segment<3>(kPos);
        }
        rep.command_body = supervisor_.hold_command(est, station_, hold_point_);
        break;
      default: break;  // Coast: nothing
    }
    rep.hold_until_s = until;
  }

  ReplannerT* rp_;
  GuidanceOptions opt_;
  const Checker* certify_;
  const Checker* contact_;
  Hazards hazards_;
  ObstacleOnly obstacles_;  // a committed final approach's hazards: the contact checker's obstacles (arrival.hpp)
  Supervisor supervisor_;
  FlightMode mode_ = FlightMode::Nominal;
  FallbackChoice fallback_{};
  double next_replan_ = 0.0, next_retry_ = 0.0, burn_end_ = 0.0, start_s_ = 0.0;
  bool station_ = false;
  Eigen::Vector3d hold_point_ = Eigen::Vector3d::Zero();
  CycleReport report_{};
};

}  // namespace sbmpo::spacecraft
