#pragma once
//! @file supervisor.hpp
//! The safety supervisor: certifies the trajectory about to be flown, and finds a verified
//! fallback when it cannot be certified. Library code for flight software: no I/O, no
//! allocation, no exceptions, every call bounded (by the horizons and max_prediction_steps).
//!
//! ### Certification (certify)
//! The trajectory about to be flown is the closed loop of the tracking law (tracking.hpp) about
//! the plan, predicted from the current ESTIMATE with the planner's own model (the nominal
//! dynamics, no dispersion) at the control period (cut at the plan's segment ends), up to
//! `certify_horizon_s` ahead or the plan's end, or until a predicted state ARRIVES (the options'
//! `arrival`, arrival.hpp: docking, where the mechanism takes over). It is certified when every
//! predicted state and
//! every predicted edge (with its control) passes the problem's whole checker: the obstacles
//! and every approach rule (cone, closing speed, keep-out, plume, passive safety), as the
//! planner itself checks them. Near a port with a plume rule the tracking law fires only the
//! thrusters the rule allows (thrust_mask).
//!
//! ### Fallbacks (choose_fallback), in this order
//!  1. Coast: free drift (no thrust, no torque) from the estimate stays clear of the HAZARDS
//!     (hazards.hpp: the obstacles and keep-out zones) for `abort_horizon_s`.
//!  2. Avoid: a burn at the full thrust the box allows along a fixed direction in T, for one of
//!     `avoid_burn_s` seconds, then free drift for `abort_horizon_s`; the candidate directions
//!     are: away from the nearest hazard (the clearance's gradient), radial out (+x), radial in
//!     (-x), out of plane (+z, -z), back along the approach axis (the port's axis when the
//!     problem has a port, else from the goal toward the chaser). Each is predicted (burn and
//!     drift) and kept only when clear; of the kept ones, the one whose prediction keeps the
//!     largest worst clearance is flown (ties: the first in the order above).
//!  3. Hold: brake along -v at full thrust until |v| < hold_speed_mps, then keep station at
//!     that point (the tracking law's gains about a fixed point, with the natural acceleration
//!     cancelled), when its prediction is clear for abort_horizon_s.
//!  4. None of them verified: the one (coast, any burn, hold) whose prediction stays clear the
//!     longest (FallbackChoice::verified false): the retries then have that long to find a plan.
//! Predictions use the planner's model at `abort_step_s` steps; "clear" means every state and
//! edge passes the hazard checker.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/flight/arrival.hpp"
#include "sbmpo/spacecraft/flight/checks.hpp"
#include "sbmpo/spacecraft/flight/hazards.hpp"
#include "sbmpo/spacecraft/flight/plan_view.hpp"
#include "sbmpo/spacecraft/flight/tracking.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! What guidance is flying (the run CSV's `mode` column).
enum class FlightMode : int {
  Nominal = 0,  //!< the plan made before the flight
  Replan = 1,   //!< a plan made in flight
  Coast = 2,    //!< fallback: free drift
  Avoid = 3,    //!< fallback: a collision-avoidance burn (then free drift)
  Hold = 4,     //!< fallback: null the relative velocity and keep station
};
inline constexpr int kFlightModes = 5;

inline const char* to_string(FlightMode m) noexcept {
  switch (m) {
    case FlightMode::Nominal: return "nominal";
    case FlightMode::Replan: return "replan";
    case FlightMode::Coast: return "coast";
    case FlightMode::Avoid: return "avoid";
    case FlightMode::Hold: return "hold";
  }
  return "unknown";
}
inline bool is_fallback(FlightMode m) noexcept { return static_cast<int>(m) >= static_cast<int>(FlightMode::Coast); }

//! The avoidance directions, in the order they are tried (file comment).
enum class AvoidDirection : int { AwayFromHazard = 0, RadialOut, RadialIn, NormalPlus, NormalMinus, Retreat };
inline constexpr int kAvoidDirections = 6;
inline constexpr int kAvoidBurns = 2;

struct SupervisorOptions {
  double certify_horizon_s = 120.0;  //!< how far ahead a plan is certified (or to its end), s
  double abort_horizon_s = 600.0;    //!< a fallback is verified clear this long, s
  double abort_step_s = 2.0;         //!< prediction step of the fallbacks, s
  double avoid_burn_s[kAvoidBurns] = {10.0, 30.0};  //!< burn durations of the avoidance candidates
  double hold_speed_mps = 0.005;     //!< hold: below this speed, braking ends and station-keeping starts
  int max_prediction_steps = 20000;  //!< bound of one prediction; a longer one is not certified
  //! Docking: a certification's prediction ends, certified, at the first predicted state inside
  //! this region (arrival.hpp; off: it goes on to the horizon or the plan's end).
  ArrivalRegion arrival{};
};

struct Certificate {
  bool ok = false;
  double until_s = 0.0;        //!< flight time up to which the prediction was checked
  double failed_at_s = -1.0;   //!< flight time of the first rejected predicted edge (when !ok)
  State failed_state = State::Zero();  //!< the predicted state that edge ends in (when !ok)
};

//! The fallback chosen, and what its prediction showed.
struct FallbackChoice {
  FlightMode mode = FlightMode::Hold;
  AvoidDirection direction = AvoidDirection::AwayFromHazard;  //!< Avoid
  Eigen::Vector3d direction_T = Eigen::Vector3d::Zero();      //!< Avoid: unit, target frame
  double burn_s = 0.0;                                        //!< Avoid
  //! Worst hazard clearance of the prediction (until it is no longer clear), m (+inf: the
  //! hazard checker has no clearance).
  double predicted_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double clear_for_s = 0.0;      //!< how long the prediction stays clear, s
  bool verified = true;          //!< clear for the whole horizon (false: the longest-clear of all)
  int candidates_clear = 0;      //!< Avoid: how many burns were clear
};

template <class Checker, class Hazards, class Dynamics>
class SafetySupervisor {
 public:
  //! `checker` the problem's whole checker, `hazards` its hazard checker (hazards.hpp), both
  //! referred to (keep them alive); `model_options` and `dynamics` the planner's; `controller`
  //! the tracking law flown between replans, at `control_period_s` (<= 0: no feedback, the
  //! plan's controls held per segment).
  SafetySupervisor(const SpacecraftParams& craft, const ModelOptions& model_options, const Dynamics& dynamics,
                   const Checker& checker, const Hazards& hazards, const TrackingController& controller,
                   double control_period_s, const SupervisorOptions& options = SupervisorOptions{}) noexcept
      : model_(craft, NoObstacles{}, model_options, dynamics), checker_(&checker), hazards_(&hazards),
        controller_(controller), period_s_(control_period_s), options_(options) {}

  //! Certify flying `plan` from the estimate `x` at flight time `t_s` (file comment).
  Certificate certify(const PlanView& plan, double t_s, const State& x) const noexcept {
    return certify_against(*checker_, plan, t_s, x);
  }
  //! The same prediction checked against `checker` (a contact-only one, say).
  //! `to_port_plane`: the prediction also ends, certified, once the centre reaches the port's
  //! plane (ArrivalRegion::at_port_plane: a committed final approach, guidance.hpp).
  template <class C>
  Certificate certify_against(const C& checker, const PlanView& plan, double t_s, const State& x,
                              bool to_port_plane = false) const noexcept {
    Certificate c;
    c.until_s = t_s;
    if (plan.segments <= 0) {
      c.ok = true;
      return c;
    }
    const double t_end = std::min(plan.end_s(), t_s + options_.certify_horizon_s);
    int i = plan.segment_at(t_s);
    State ref = plan.reference_at(model_, i, t_s);
    State xs = x;
    double tc = t_s;
    constexpr double kEps = 1e-9;
    for (int steps = 0; tc < t_end - kEps; ++steps) {
      if (options_.arrival.contains(xs)) break;  // docked: the mechanism takes over
      if (to_port_plane && options_.arrival.at_port_plane(xs)) break;
      if (steps >= options_.max_prediction_steps) return c;
      const double seg_end = plan.segment_end_s(i);
      double dt = std::min(seg_end, t_end) - tc;
      if (period_s_ > 0.0) dt = std::min(dt, period_s_);
      if (!(dt > kEps)) {  // at a segment end: the next segment
        if (i + 1 >= plan.segments) break;
        ref = plan.states[i + 1];
        ++i;
        continue;
      }
      const Control& u_ff = plan.controls[i];
      const Control u = period_s_ > 0.0 ? controller_.command(xs, ref, u_ff, nullptr, thrust_mask(xs)) : u_ff;
      const State xn = model_.step(xs, u, dt);
      if (!xn.allFinite() || !detail::flight::edge_ok(checker, xs, u, xn, dt) || !checker.state_valid(xn)) {
        c.failed_at_s = tc;
        c.failed_state = xn;
        return c;
      }
      xs = xn;
      tc += dt;
      ref = tc >= seg_end - kEps ? plan.states[i + 1] : model_.step(ref, u_ff, dt);
      if (tc >= seg_end - kEps && i + 1 < plan.segments) ++i;
    }
    c.ok = true;
    c.until_s = tc;
    return c;
  }

  //! The fallback to fly from the estimate `x` (file comment); `retreat_T` is the unit direction
  //! "back along the approach axis" (zero: that candidate is left out).
  FallbackChoice choose_fallback(const State& x, const Eigen::Vector3d& retreat_T) const noexcept {
    FallbackChoice f;
    Prediction p = predict(x, Eigen::Vector3d::Zero(), 0.0);
    Prediction longest = p;  // the candidate clear the longest, for when none is verified
    FallbackChoice longest_choice;
    longest_choice.mode = FlightMode::Coast;
    const auto keep_longest = [&](const Prediction& q, const FallbackChoice& c) noexcept {
      if (q.clear_for_s > longest.clear_for_s) {
        longest = q;
        longest_choice = c;
      }
    };
    if (p.clear) {
      f.mode = FlightMode::Coast;
      f.predicted_clearance_m = p.worst_clearance_m;
      f.clear_for_s = p.clear_for_s;
      return f;
    }
    Eigen::Vector3d dirs[kAvoidDirections];
    bool usable[kAvoidDirections];
    candidate_directions(x, retreat_T, dirs, usable);
    bool found = false;
    for (int d = 0; d < kAvoidDirections; ++d) {
      if (!usable[d]) continue;
      for (int b = 0; b < kAvoidBurns; ++b) {
        if (!(options_.avoid_burn_s[b] > 0.0)) continue;
        FallbackChoice c;
        c.mode = FlightMode::Avoid;
        c.direction = static_cast<AvoidDirection>(d);
        c.direction_T = dirs[d];
        c.burn_s = options_.avoid_burn_s[b];
        p = predict(x, dirs[d], c.burn_s);
        keep_longest(p, c);
        if (!p.clear) continue;
        ++f.candidates_clear;
        if (!found || p.worst_clearance_m > f.predicted_clearance_m) {
          found = true;
          const int n = f.candidates_clear;
          f = c;
          f.candidates_clear = n;
          f.predicted_clearance_m = p.worst_clearance_m;
          f.clear_for_s = p.clear_for_s;
        }
      }
    }
    if (found) return f;
    FallbackChoice h;
    h.mode = FlightMode::Hold;
    p = predict_hold(x);
    if (p.clear) {
      h.predicted_clearance_m = p.worst_clearance_m;
      h.clear_for_s = p.clear_for_s;
      return h;
    }
    keep_longest(p, h);
    // Nothing is verified: the candidate whose prediction stays clear the longest (the retries
    // may find a plan before it would touch anything).
    longest_choice.verified = false;
    longest_choice.predicted_clearance_m = longest.worst_clearance_m;
    longest_choice.clear_for_s = longest.clear_for_s;
    return longest_choice;
  }

  //! What a fallback's prediction showed: clear for the whole horizon or not, for how long it
  //! was clear (s, from its start), and its lowest hazard clearance until then (+inf without one).
  struct Prediction {
    bool clear = false;
    double clear_for_s = 0.0;
    double worst_clearance_m = std::numeric_limits<double>::infinity();
  };

  //! Free drift from `x` (a burn along unit `dir_T` for burn_s first, when burn_s > 0), predicted
  //! for burn_s + abort_horizon_s against the hazards.
  Prediction predict(const State& x, const Eigen::Vector3d& dir_T, double burn_s) const noexcept {
    return run_prediction(x, burn_s, [&](const State& xs, double t) noexcept {
      return t < burn_s - 1e-9 ? burn_command(xs, dir_T) : Control::Zero();
    });
  }
  //! The hold law from `x` (brake, then keep station), predicted for abort_horizon_s.
  Prediction predict_hold(const State& x) const noexcept {
    bool station = false;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    return run_prediction(x, 0.0, [&](const State& xs, double) noexcept {
      if (!station && xs.segment<3>(kVel).norm() < options_.hold_speed_mps) {
        station = true;
        point = xs.segment<3>(kPos);
      }
      return hold_command(xs, station, point);
    });
  }
  //! predict() as a yes or no, with the worst clearance when clear (tests, re-verification).
  bool predict(const State& x, const Eigen::Vector3d& dir_T, double burn_s, double* worst_clearance_m) const noexcept {
    const Prediction p = predict(x, dir_T, burn_s);
    if (p.clear && worst_clearance_m != nullptr) *worst_clearance_m = p.worst_clearance_m;
    return p.clear;
  }

  //! The body thrust (no torque) giving the largest acceleration the thrust box allows along
  //! the unit target-frame direction `dir_T` at the attitude of `x`.
  Control burn_command(const State& x, const Eigen::Vector3d& dir_T) const noexcept {
    const Eigen::Vector3d d_B = rotate(quat_conjugate(Quat(x.segment<4>(kQuat))), dir_T);
    double s = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      if (std::fabs(d_B[k]) > 1e-12) s = std::fmin(s, model_.params().max_thrust_N[k] / std::fabs(d_B[k]));
    Control u = Control::Zero();
    if (std::isfinite(s)) u.segment<3>(kThrust) = s * d_B;
    return clip_to_limits(u, model_.params());
  }

  //! The hold law at the estimate `x` (file comment). `hold_point_m` is the station (set by the
  //! caller once braking ends, i.e. once |v| < hold_speed_mps); `station` false while braking.
  Control hold_command(const State& x, bool station, const Eigen::Vector3d& hold_point_m) const noexcept {
    const Eigen::Vector3d r = x.segment<3>(kPos), v = x.segment<3>(kVel);
    const Quat q = x.segment<4>(kQuat);
    const Eigen::Vector3d w = x.segment<3>(kOmega);
    if (!station) {
      const double speed = v.norm();
      if (!(speed > 0.0)) return controller_.accelerate(q, w, Eigen::Vector3d::Zero());
      Control u = burn_command(x, -v / speed);
      const Control damp = controller_.accelerate(q, w, Eigen::Vector3d::Zero());
      u.segment<3>(kTorque) = damp.segment<3>(kTorque);
      return u;
    }
    const TrackingGains& g = controller_.gains();
    const Eigen::Vector3d a = -g.kp_per_s2 * (r - hold_point_m) - g.kd_per_s * v -
                              model_.dynamics().natural_acceleration_mps2(r, v);
    return controller_.accelerate(q, w, a);
  }

  //! The thrusters the certifying checker's plume rule lets the tracking law fire at x, for two
  //! control periods ahead (a command is held for one; the second covers its cut pieces).
  ThrustMask thrust_mask(const State& x) const noexcept {
    return thrust_mask_of(*checker_, x, 2.0 * std::max(period_s_, 0.0));
  }

  const SupervisorOptions& options() const noexcept { return options_; }
  const SpacecraftModel<NoObstacles, Dynamics>& model() const noexcept { return model_; }
  const TrackingController& controller() const noexcept { return controller_; }
  double control_period_s() const noexcept { return period_s_; }

 private:
  //! Fly `law(state, t)` (a body command, re-evaluated every abort_step_s, cut at burn_s) from x
  //! for burn_s + abort_horizon_s on the planner's model against the hazards.
  template <class Law>
  Prediction run_prediction(const State& x, double burn_s, Law&& law) const noexcept {
    Prediction p;
    const double total = std::max(0.0, burn_s) + options_.abort_horizon_s;
    const double h = options_.abort_step_s > 0.0 ? options_.abort_step_s : 1.0;
    if (!hazards_->state_valid(x)) return p;
    p.worst_clearance_m = detail::flight::clearance_of(*hazards_, x);
    State xs = x;
    double t = 0.0;
    for (int steps = 0; t < total - 1e-9; ++steps) {
      if (steps >= options_.max_prediction_steps) return p;
      const double dt = t < burn_s - 1e-9 ? std::min(h, burn_s - t) : std::min(h, total - t);
      const Control u = law(xs, t);
      const State xn = model_.step(xs, u, dt);
      if (!xn.allFinite() || !detail::flight::edge_ok(*hazards_, xs, u, xn, dt) || !hazards_->state_valid(xn))
        return p;
      p.worst_clearance_m = std::fmin(p.worst_clearance_m, detail::flight::clearance_of(*hazards_, xn));
      xs = xn;
      t += dt;
      p.clear_for_s = t;
    }
    p.clear = true;
    return p;
  }

  //! The candidate directions (file comment) at x; usable[d] false when d has no direction.
  void candidate_directions(const State& x, const Eigen::Vector3d& retreat_T, Eigen::Vector3d* dirs,
                            bool* usable) const noexcept {
    for (int d = 0; d < kAvoidDirections; ++d) usable[d] = true;
    // Away from the nearest hazard: the clearance's gradient by central differences (5 cm).
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    constexpr double kDelta = 0.05;
    for (int k = 0; k < 3; ++k) {
      State a = x, b = x;
      a[kPos + k] += kDelta;
      b[kPos + k] -= kDelta;
      grad[k] = (detail::flight::clearance_of(*hazards_, a) - detail::flight::clearance_of(*hazards_, b)) / (2.0 * kDelta);
    }
    const double gn = grad.norm();
    usable[0] = std::isfinite(gn) && gn > 1e-9;
    dirs[0] = usable[0] ? Eigen::Vector3d(grad / gn) : Eigen::Vector3d::Zero();
    dirs[1] = Eigen::Vector3d::UnitX();
    dirs[2] = -Eigen::Vector3d::UnitX();
    dirs[3] = Eigen::Vector3d::UnitZ();
    dirs[4] = -Eigen::Vector3d::UnitZ();
    const double rn = retreat_T.norm();
    usable[5] = std::isfinite(rn) && rn > 1e-9;
    dirs[5] = usable[5] ? Eigen::Vector3d(retreat_T / rn) : Eigen::Vector3d::Zero();
  }

  SpacecraftModel<NoObstacles, Dynamics> model_;
  const Checker* checker_;
  const Hazards* hazards_;
  TrackingController controller_;
  double period_s_ = 1.0;
  SupervisorOptions options_;
};

}  // namespace sbmpo::spacecraft
