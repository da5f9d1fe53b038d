#pragma once
//! @file connector_types.hpp
//! The analytic connector's options, the reasons it declines, the translation nominals it
//! knows and its report (guidance/connector.hpp).

#include <cstdint>
#include <limits>

#include "sbmpo/spacecraft/settings.hpp"

namespace sbmpo::spacecraft {

struct ConnectorOptions {
  Objective objective = Objective::MinTime;
  double segment_s = 2.0;  //!< longest segment of the proposal, s
  //! Longest segment of a rotation phase, s (and at most segment_s): shorter segments follow
  //! the rate reference more closely.
  double rotation_segment_s = 2.0;
  //! Decline (return 0) from vertices farther than this from the goal, m. Infinite: always try.
  double max_distance_m = std::numeric_limits<double>::infinity();
  //! Straight-line connections: cap on the cruise speed, m/s (<= 0: none, except that min-fuel
  //! then cruises at sqrt(fuel_time_weight L / 2), the speed that minimises Δv + weight T).
  double cruise_speed_mps = 0.0;
  //! Min-fuel: price on time, (m/s) per s, as RendezvousSettings::fuel_time_weight_mps2; it
  //! picks the duration of the transfer (0: cheapest Δv within the segment budget).
  double fuel_time_weight_mps2 = 1e-4;
  //! Fraction of the thrust and torque boxes any segment may use (a hard clamp).
  double authority = 0.999;
  //! Fraction of the torque box the rotation profiles are designed with; the rest is room for
  //! the per-segment corrections and the frame-rate terms sampled at three attitudes only.
  double rotation_authority = 0.9;
  //! Min-time: all body axes end together (a rest-to-rest manoeuvre is a straight line).
  bool synchronize_axes = true;
  //! With synchronize_axes: alternate the straight (synchronised) and the curved (each axis
  //! that ends at rest on its own time-optimal profile) translation from one attempt to the
  //! next, so a straight line blocked by an obstacle does not rule out the arc around it.
  bool alternate_profiles = true;
  //! Min-time: thrust toward the goal during the de-spin and the slew (a head start).
  bool thrust_during_rotation = true;
  //! Translation: active-set passes that clip a corrected sequence into the thrust box and
  //! correct it again (detail/zoh_transfer.hpp, fit_box); 0: the plain correction must fit.
  int box_fit_passes = 4;
  //! Decline unless the connector's own flight of the proposal ends in the goal (it is the
  //! planner's flight bit for bit when both models have the same parameters and options).
  bool verify_goal = true;
};

//! Why the last call returned what it did. Every decline has one of these reasons.
enum class ConnectStatus : std::uint8_t {
  Connected,            //!< a proposal was written and its flight ends in the goal
  NotAttempted,         //!< no call yet
  InvalidInput,         //!< non-finite or non-unit-quaternion state, unusable goal, params,
                        //!< dynamics, or no buffer (null pointers, capacity < 1)
  TooFar,               //!< farther from the goal than max_distance_m
  GoalRateUnreachable,  //!< |ω_goal| at or beyond 99.9 % of the model's body-rate limit, or a
                        //!< rate the torque box cannot spin up to (gyroscopic torque)
  StartRateTooHigh,     //!< the torque box cannot de-spin this start rate (gyroscopic torque)
  ExceedsCapacity,      //!< a phase needs more segments than the capacity left (too far, too
                        //!< fast, or too weak for segment_s and capacity)
  NoFeasibleTransfer,   //!< no translation duration within the segment budget fits the box
  ModelRejected,        //!< an edge of the connector's own flight was invalid (rate limit,
                        //!< non-finite state)
  MissedGoal,           //!< the connector's own flight ends outside the goal tolerances
  AlreadyAtGoal,        //!< the start is the goal state (to 1e-9): nothing to fly (the
                        //!< planner's own goal test takes such a vertex)
};

inline const char* to_string(ConnectStatus s) noexcept {
  switch (s) {
    case ConnectStatus::Connected: return "connected";
    case ConnectStatus::NotAttempted: return "not_attempted";
    case ConnectStatus::InvalidInput: return "invalid_input";
    case ConnectStatus::TooFar: return "too_far";
    case ConnectStatus::GoalRateUnreachable: return "goal_rate_unreachable";
    case ConnectStatus::StartRateTooHigh: return "start_rate_too_high";
    case ConnectStatus::ExceedsCapacity: return "exceeds_capacity";
    case ConnectStatus::NoFeasibleTransfer: return "no_feasible_transfer";
    case ConnectStatus::ModelRejected: return "model_rejected";
    case ConnectStatus::MissedGoal: return "missed_goal";
    case ConnectStatus::AlreadyAtGoal: return "already_at_goal";
  }
  return "unknown";
}

//! The translation nominal the last proposal used (file comment).
enum class TransferKind : std::uint8_t {
  None,               //!< no translation was needed (or none was built)
  BodyAxisBangBang,   //!< synchronised body-axis bang-bang
  CurvedBangBang,     //!< axes ending at rest on their own time-optimal profiles
  StraightLine,       //!< accelerate / cruise / brake along the line
  FiniteBurnTwoImpulse,
  MinimumEnergy,
  AlignedBurns,       //!< burns along one body axis each, the body turned between them
};

//! What the last call did: the reason, and for a connection its size, duration and cost.
struct ConnectReport {
  ConnectStatus status = ConnectStatus::NotAttempted;
  TransferKind transfer = TransferKind::None;
  int segments = 0;
  double duration_s = 0.0;      //!< the whole proposal
  double translation_s = 0.0;   //!< phase 4
  double spin_up_s = 0.0;       //!< phase 5
  double delta_v_mps = 0.0;     //!< Σ |u| dt / m (L2)
};

}  // namespace sbmpo::spacecraft
