#pragma once
//! @file connector.hpp
//! Analytic expansion for the rendezvous planner (the Connector interface of concepts.hpp):
//! from a selected vertex, an open-loop manoeuvre that ends in the goal region, whatever the
//! goal state is (any attitude, a velocity in any direction, a non-zero body rate) and whatever
//! the relative-motion dynamics are (the `Dynamics` policy of dynamics.hpp: FreeSpace, Hcw, or
//! another). This is the "analytic expansion" of Hybrid A* / kinodynamic A*, a lever beyond
//! the paper: the planner integrates the proposal through the real model with its obstacle
//! checks, and keeps it only if every edge is valid and the end state is in the goal.
//!
//! ## Phases
//! Each phase is computed from the state the previous one really reached: the connector flies
//! its own proposal through `SpacecraftModel<NoObstacles, Dynamics>` (the same RK4, sub-steps
//! and rate limit as the planner's model, given the same ModelOptions), segment by segment.
//!
//!   0. spin-up design (from the goal alone). To arrive at (q_g, ω_g) the body spins up about
//!      the fixed body axis e = ω_g / |ω_g| at a constant rate of change α_s during the last
//!      T_s = |ω_g| / α_s seconds, sweeping θ_s = |ω_g|² / (2 α_s). Because e is fixed in the
//!      body and ω ∥ e, the attitude is q(t) = q_pre ⊗ exp(θ(t) e) (q' = ½ q ⊗ (0, ω)), so the
//!      spin-up must start at rest at q_pre = q_g ⊗ exp(−θ_s e). Nothing thrusts during it, so
//!      the translation must reach x_pre = Φ(T_s)⁻¹ x_g, the state that drifts onto x_g in T_s
//!      (free space: r_g − v_g T_s, v_g).
//!   1. de-spin: ω → 0 about the current rate's axis;
//!   2. brake (min-distance; min-fuel in a non-rotating frame): thrust against v at the held
//!      attitude until at rest in T, so that the translation can be a straight line;
//!   3. slew: rest-to-rest rotation about the fixed body axis of q⁻¹ q_pre (triangular rate
//!      profile, trapezoidal when the peak would pass 90 % of the model's rate limit);
//!   4. translate to x_pre with the attitude held (ω = 0 relative to T; section below);
//!   5. spin-up to ω_g about e (phase 0), thrust off.
//! In min-time mode the thrust is not idle during phases 1 and 3: each segment applies the
//! per-axis bang-bang command toward x_pre (target frame, with the acceleration every attitude
//! allows, minus the natural acceleration), rotated into the body at the segment's reference
//! mid-attitude and scaled into the thrust box. It is a head start; phase 4 lands.
//!
//! ## Rotations (phases 1, 3, 5)
//! Every rotation follows a reference ω_ref(t) = s(t) e with e fixed in the body and s(t)
//! piecewise linear. Its inverse dynamics (the model's rotational equation solved for τ) are
//!   τ = J (ṡ e − ω × c_B) + ω_I × J ω_I − τ_nat,   c_B = R(q)ᵀ c,  ω_I = ω + c_B,
//! which is J ṡ e + s² e × J e in free space: the gyroscopic feed-forward that an anisotropic
//! body needs to turn about a non-principal axis, and, under HCW, the torque that holds the
//! body at rest in the rotating frame. α = |ṡ| is the largest value for which this torque stays
//! within `rotation_authority` of the torque box at the profile's corners (s at both ends,
//! ±α, attitudes at the start, middle and end). Per segment the torque is fed forward at the
//! reference mid-point and then corrected by Newton steps on the segment's end rate
//! (Δτ = J (ω_target − ω_end) / h, up to four model integrations), so the rate lands on the
//! reference at every segment end; the attitude follows to second order in the segment.
//!
//! ## Translation (phase 4)
//! The attitude is held, so the thrust acceleration a_T = R(q) u / m is constant over each
//! segment and the body thrust box {|u_i| <= u_max,i} is, in the body axes, a box of per-axis
//! acceleration bounds b_i = u_max,i / m. The translation is a nominal piecewise-constant
//! profile plus the least-squares correction of detail/zoh_transfer.hpp that makes it land on
//! x_pre exactly under the policy's linear model (transition() and its ZOH); a candidate
//! counts only if every corrected segment's body thrust m R(q)ᵀ a_k fits the box. Nominals:
//!   - body-axis bang-bang (min-time): per body axis, the fixed-duration bang-bang of least
//!     peak acceleration (detail/axis_profiles.hpp), all axes ending together at T (a
//!     rest-to-rest manoeuvre is then a straight line); the acceleration the natural dynamics
//!     add along this reference path is subtracted (feed-forward), so for a linear policy the
//!     reference path is flown exactly in continuous time and the correction only removes the
//!     zero-order-hold residual. T is searched upward from the free-space minimum time at the
//!     full bounds (×1.04 steps, then bisection): the first feasible T. In free space the
//!     minimum time itself is feasible and the manoeuvre is the exact time-optimal bang-bang
//!     for the held attitude. With `alternate_profiles` every other attempt lets the axes
//!     that end at rest use their own time-optimal profile (a curved path, for obstacles);
//!   - straight line (min-distance, min-fuel in free space): from rest, accelerate / cruise /
//!     brake along the line to x_pre with the acceleration the box allows along that line at
//!     the held attitude (times a margin 1, 0.75, 0.5, 0.25 tried in turn when a natural
//!     acceleration must be fought). Only when the goal velocity lies along the line;
//!   - finite-burn two-impulse (min-fuel in a rotating frame, or off the line): the two
//!     impulses of the transfer of duration T through transition() (cw::two_impulse, solved
//!     here in fixed-order scalar code) as two burns at 80 % of the box along their
//!     directions, at the ends, with the correction weighted 100:1 onto the burns. T minimises
//!     Δv + fuel_time_weight·T over a 32-point scan (geometric, from the minimum time to the
//!     segment budget) refined by golden section;
//!   - minimum energy (fallback of every objective): zero nominal, so the corrected sequence
//!     is the minimum-energy ZOH control, on the first feasible T of a geometric scan.
//! Objectives: MinTime tries body-axis bang-bang, then minimum energy; MinDistance the line,
//! then the bang-bang, then minimum energy; MinFuel the line (free space), the two-impulse,
//! the bang-bang, then minimum energy.
//!
//! ## What is exact and what is not
//! Exact (to RK4 and rounding): the free-space translation (constant acceleration at a fixed
//! attitude is a quadratic, which RK4 integrates exactly), the HCW translation up to RK4's
//! ~1e-11 relative truncation (the ZOH model is exact for a linear policy), the drift during
//! the spin-up. Approximate: the rotations' attitude within a segment for an anisotropic body
//! or a rotating frame (the rate is corrected at every segment end; the attitude error this
//! leaves is measured by the tests, ~1e-9 rad), and a non-linear policy (its transition() is
//! a linearisation; one shooting refinement is made on the measured miss). Everything is
//! checked: the connector declines (returns 0, last_report() says why) unless its own flight of
//! the proposal ends in the goal.
//!
//! Segments are at most `segment_s` long (rotations at most `rotation_segment_s`) so the
//! planner's obstacle checks along each edge keep their chord assumption; a manoeuvre that
//! needs more segments than the capacity is declined.
//!
//! Real-time use: no allocation (fixed buffers sized by kMaxConnectSegments, ~30 kB in the
//! object), no exceptions, and every float-to-int conversion is range-checked first.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/detail/axis_profiles.hpp"
#include "sbmpo/spacecraft/guidance/detail/zoh_transfer.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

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

//! The analytic connector for the dynamics policy `Dynamics` (file comment).
template <class Dynamics = FreeSpace>
class RendezvousConnector {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");

 public:
  using DynamicsType = Dynamics;
  using Model = SpacecraftModel<NoObstacles, Dynamics>;

  RendezvousConnector() : RendezvousConnector(SpacecraftParams{}, GoalRegion{}) {}
  //! `model_options` and `dynamics` must be those of the planner's model, so that the
  //! connector's own flight of its proposal matches the planner's exactly.
  RendezvousConnector(const SpacecraftParams& params, const GoalRegion& goal,
                      const ConnectorOptions& options = ConnectorOptions{},
                      const ModelOptions& model_options = ModelOptions{},
                      const Dynamics& dynamics = Dynamics{})
      : model_(params, NoObstacles{}, model_options, dynamics), goal_(goal), opt_(options) {
    mass_kg_ = params.mass_kg;
    J_ = params.inertia_kgm2;
  }

  const ConnectorOptions& options() const noexcept { return opt_; }
  ConnectorOptions& options() noexcept { return opt_; }
  const Model& model() const noexcept { return model_; }
  const GoalRegion& goal() const noexcept { return goal_; }
  //! The reason and the figures of the last call.
  const ConnectReport& last_report() const noexcept { return report_; }

  //! Called by the planner at the start of every plan: the profile alternation restarts, so a
  //! plan depends only on its inputs and seed, not on the plans before it.
  void reset(std::uint64_t /*seed*/) noexcept { attempt_ = 0; }
  //! Called by the planner's set_goal(): the goal every proposal must end in.
  void set_goal(const GoalRegion& goal) noexcept { goal_ = goal; }

  //! Connector interface: writes at most `capacity` (control, duration) pairs to `u`, `dt_s`
  //! and returns how many, or 0 to decline (last_report().status says why).
  int operator()(const State& from, Control* u, double* dt_s, int capacity) noexcept {
    report_ = ConnectReport{};
    n_ = 0;
    const ConnectStatus st = connect(from, u, dt_s, capacity);
    report_.status = st;
    if (st != ConnectStatus::Connected) {
      report_.segments = 0;
      return 0;
    }
    report_.segments = n_;
    return n_;
  }

 private:
  using Vec3 = Eigen::Vector3d;

  // ---- limits and small helpers --------------------------------------------------------------
  const SpacecraftParams& params() const noexcept { return model_.params(); }
  Vec3 thrust_box_N() const noexcept { return params().max_thrust_N * authority(); }
  Vec3 torque_box_Nm() const noexcept { return params().max_torque_Nm * authority(); }
  Vec3 rotation_box_Nm() const noexcept {
    const double k = opt_.rotation_authority;
    return params().max_torque_Nm * std::fmin(k > 0.0 && k <= 1.0 ? k : 0.9, authority());
  }
  //! The authority option in (0, 1]: above 1 it is 1, unusable (<= 0, NaN) it is the default.
  double authority() const noexcept {
    const double k = opt_.authority;
    return k > 0.0 && k <= 1.0 ? k : (k > 1.0 ? 1.0 : 0.999);
  }
  double seg_s() const noexcept { return opt_.segment_s > 0.0 && std::isfinite(opt_.segment_s) ? opt_.segment_s : 2.0; }
  double rot_seg_s() const noexcept {
    const double r = opt_.rotation_segment_s > 0.0 && std::isfinite(opt_.rotation_segment_s) ? opt_.rotation_segment_s : 2.0;
    return std::fmin(r, seg_s());
  }
  //! M v and Mᵀ v for 3x3 M, summed in a fixed order: Eigen's Matrix3d * Vector3d product does
  //! not give the same bits with SSE2 and with AVX-512 (sbmpo/config.hpp: a plan must not
  //! change with -march=native), so every 3x3 product here goes through these.
  static Vec3 mul(const Eigen::Matrix3d& M, const Vec3& v) noexcept { return detail::mat3_vec(M, v); }
  static Vec3 mul_t(const Eigen::Matrix3d& M, const Vec3& v) noexcept { return detail::mat3t_vec(M, v); }
  //! Largest s >= 0 with |s b_i| <= lim_i for all i (inf for b = 0).
  static double box_scale(const Vec3& b, const Vec3& lim) noexcept {
    double s = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (b[i] != 0.0) s = std::fmin(s, lim[i] / std::fabs(b[i]));
    return s;
  }
  //! v scaled down uniformly into the box lim (direction kept); zero if not finite.
  static Vec3 into_box(const Vec3& v, const Vec3& lim) noexcept {
    if (!v.allFinite()) return Vec3::Zero();
    const double s = box_scale(v, lim);
    return s < 1.0 ? Vec3(v * s) : v;
  }
  //! Pieces of at most seg for a phase of T seconds, or -1 when T is not finite or needs more
  //! than `room` pieces (the float-to-int conversion is checked before it is made).
  static int pieces_for(double T, double seg, int room) noexcept {
    if (!(T >= 0.0) || !std::isfinite(T)) return -1;
    const double n = std::fmax(1.0, std::ceil(T / seg - 1e-9));
    if (!(n <= static_cast<double>(room))) return -1;
    return static_cast<int>(n);
  }
  int room() const noexcept { return cap_ - n_; }

  Vec3 pos() const noexcept { return x_.segment<3>(kPos); }
  Vec3 vel() const noexcept { return x_.segment<3>(kVel); }
  Quat quat() const noexcept { return x_.segment<4>(kQuat); }
  Vec3 omega() const noexcept { return x_.segment<3>(kOmega); }
  const Dynamics& dyn() const noexcept { return model_.dynamics(); }
  //! The natural acceleration the model adds (model.hpp: only under a rotating frame).
  Vec3 natural_accel(const Vec3& r, const Vec3& v) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)r;
      (void)v;
      return Vec3::Zero();
    } else {
      return dyn().natural_acceleration_mps2(r, v);
    }
  }

  //! The model's rotational equation solved for the torque (file comment, "Rotations").
  Vec3 inverse_dynamics(const Vec3& w, const Quat& q, const Vec3& wdot, const Vec3& r) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)q;
      (void)r;
      return mul(J_, wdot) + w.cross(mul(J_, w));
    } else {
      const Vec3 cB = mul_t(rotation_matrix(q), dyn().frame_rate_T_radps());
      const Vec3 wI = w + cB;
      return mul(J_, wdot - w.cross(cB)) + wI.cross(mul(J_, wI)) - dyn().natural_torque_Nm(r, q, J_);
    }
  }

  // ---- emission ------------------------------------------------------------------------------
  //! Fly (u, h) through the model from x_ and append it; false (status set) when the model
  //! rejects the edge or the buffer is full.
  bool append(const Control& c, double h, const State& next) noexcept {
    if (n_ >= cap_) return fail(ConnectStatus::ExceedsCapacity);
    out_u_[n_] = c;
    out_dt_[n_] = h;
    ++n_;
    x_ = next;
    report_.duration_s += h;
    report_.delta_v_mps += c.segment<3>(kThrust).norm() * h / mass_kg_;
    return true;
  }
  bool fail(ConnectStatus s) noexcept {
    status_ = s;
    return false;
  }

  //! One segment of h seconds with body thrust `thrust_B` and the torque that brings the body
  //! rate to `w_target` at the segment's end while following the reference (mid-point rate
  //! and attitude `q_mid`): inverse-dynamics feed-forward, then Newton steps on the end rate.
  bool emit_tracked(const Vec3& thrust_B, const Vec3& w_target, const Quat& q_mid, double h) noexcept {
    if (!(h > 0.0) || !std::isfinite(h)) return fail(ConnectStatus::ExceedsCapacity);
    if (n_ >= cap_) return fail(ConnectStatus::ExceedsCapacity);
    const Vec3 w0 = omega();
    const Vec3 w_mid = 0.5 * (w0 + w_target);
    Vec3 tau = inverse_dynamics(w_mid, q_mid, (w_target - w0) / h, pos());
    if constexpr (Dynamics::kRotatingFrame) tau += tau_carry_;
    Control c = Control::Zero();
    c.segment<3>(kThrust) = clamp_box(thrust_B, thrust_box_N());
    State next;
    // Rate tolerance at the segment's end. Under a rotating frame the mid-point feed-forward
    // misses by ~1e-8 relative (the frame-rate terms turn with the body within the segment) and
    // each Newton step gains only ~1/(n h): 1e-8 relative there (a rate error below 1e-9 rad/s
    // per segment, which the next segment removes), 1e-13 otherwise.
    const double tol = 1e-15 + (Dynamics::kRotatingFrame ? 1e-8 : 1e-13) * w_target.norm();
    const Vec3 tau_first = tau;
    for (int it = 0; it < 4; ++it) {
      c.segment<3>(kTorque) = clamp_box(tau, torque_box_Nm());
      if (!model_.propagate(x_, c, h, next)) return fail(ConnectStatus::ModelRejected);
      const Vec3 err = w_target - next.segment<3>(kOmega);
      if (!(err.norm() > tol)) break;
      tau += mul(J_, err) / h;
    }
    // What the Newton steps added changes little from one segment of a rotation to the next
    // (the frame-rate coupling turns slowly): the next segment starts from it.
    if constexpr (Dynamics::kRotatingFrame) tau_carry_ += tau - tau_first;
    return append(c, h, next);
  }
  //! A segment at the held attitude q (rate brought to, and kept at, zero). Under a rotating
  //! frame whose translation has a closed form (dynamics/traits.hpp) it is flown in closed form
  //! (emit_held_closed_form); otherwise through the model.
  bool emit_held(const Vec3& thrust_B, const Quat& q, double h) noexcept {
    if constexpr (Dynamics::kRotatingFrame && kClosedFormTranslation<Dynamics>) {
      const int r = emit_held_closed_form(thrust_B, q, h);
      if (r >= 0) return r == 1;
    }
    return emit_tracked(thrust_B, Vec3::Zero(), q, h);
  }
  //! The held segment in closed form: the torque is the inverse dynamics that keeps the body at
  //! rest in T (and removes the start's residual rate, ~1e-12 rad/s after a tracked rotation);
  //! the attitude stays, the rate ends at zero, and [r; v] goes through Φ(h), Γ(h) with the
  //! constant a = R(q) u / m, exactly what the model's equations give for a body at rest
  //! (the planner's RK4 replay agrees to its truncation, ~1e-11 relative). 1: emitted; 0:
  //! failed (status set); -1: not applicable (the torque does not fit the box: fly it).
  int emit_held_closed_form(const Vec3& thrust_B, const Quat& q, double h) noexcept {
    if (!(h > 0.0) || !std::isfinite(h) || n_ >= cap_) {
      fail(ConnectStatus::ExceedsCapacity);
      return 0;
    }
    const Vec3 w0 = omega();
    const Vec3 tau = inverse_dynamics(0.5 * w0, q, -w0 / h, pos());
    const Vec3 lim = torque_box_Nm();
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(tau[i]) <= lim[i])) return -1;
    Control c = Control::Zero();
    c.segment<3>(kThrust) = clamp_box(thrust_B, thrust_box_N());
    c.segment<3>(kTorque) = tau;
    if (!(h == held_zoh_.step_s)) held_zoh_ = cw::zoh(dyn(), h);
    const Vec3 a = mul(rotation_matrix(q), c.segment<3>(kThrust)) / mass_kg_;
    State next = x_;
    for (int i = 0; i < 6; ++i) {
      double v = 0.0;
      for (int j = 0; j < 6; ++j) v += held_zoh_.ad(i, j) * x_[j];
      next[i] = v + (held_zoh_.bd(i, 0) * a[0] + held_zoh_.bd(i, 1) * a[1] + held_zoh_.bd(i, 2) * a[2]);
    }
    next.segment<3>(kOmega).setZero();
    if (!next.allFinite()) {
      fail(ConnectStatus::ModelRejected);
      return 0;
    }
    return append(c, h, next) ? 1 : 0;
  }
  static Vec3 clamp_box(const Vec3& v, const Vec3& lim) noexcept {
    Vec3 o;
    for (int i = 0; i < 3; ++i) {
      const double x = std::isfinite(v[i]) ? v[i] : 0.0;
      o[i] = x > lim[i] ? lim[i] : (x < -lim[i] ? -lim[i] : x);
    }
    return o;
  }

  //! Body thrust (N) for the target-frame acceleration a_T at attitude q, scaled into the box.
  Vec3 thrust_for(const Vec3& a_T, const Quat& q) const noexcept {
    return into_box(mul_t(rotation_matrix(q), a_T * mass_kg_), thrust_box_N());
  }

  //! Min-time head start during rotations: the per-axis bang-bang acceleration toward x_pre
  //! averaged over the next h seconds, with the bound every attitude allows (min_i b_i), minus
  //! the natural acceleration (target frame, m/s²).
  Vec3 head_start_accel(double h) const noexcept {
    const Vec3 box = thrust_box_N();
    const double b = box.minCoeff() / mass_kg_;
    Vec3 a = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const BangBangProfile p =
          bang_bang_profile(x_[kPos + i], x_[kVel + i], xpre_[i], xpre_[3 + i], b, b);
      if (!p.feasible) continue;
      const double h1 = std::fmin(p.t1, h);
      const double h2 = std::fmin(p.t2, std::fmax(0.0, h - h1));
      a[i] = (p.a1 * h1 + p.a2 * h2) / h;
    }
    return a - natural_accel(pos(), vel());
  }

  // ---- rotations -----------------------------------------------------------------------------
  //! Torque check of a rotation reference about e: at s in {s_a, s_b}, ṡ = each of `sdots`, at
  //! the attitudes qs, the inverse-dynamics torque fits rotation_box_Nm().
  bool rotation_fits(const Vec3& e, double s_a, double s_b, const double* sdots, int nsd,
                     const Quat* qs, int nq) const noexcept {
    const Vec3 lim = rotation_box_Nm();
    const double ss[2] = {s_a, s_b};
    for (int iq = 0; iq < nq; ++iq)
      for (double s : ss)
        for (int k = 0; k < nsd; ++k) {
          const Vec3 tau = inverse_dynamics(s * e, qs[iq], sdots[k] * e, pos());
          for (int i = 0; i < 3; ++i)
            if (!(std::fabs(tau[i]) <= lim[i])) return false;
        }
    return true;
  }
  //! The body-rate ceiling of the rotation references: 90 % of the model's limit.
  double rate_cap_radps() const noexcept {
    const double lim = model_.options().max_angular_rate_radps;
    return lim > 0.0 && std::isfinite(lim) ? 0.9 * lim : std::numeric_limits<double>::infinity();
  }
  //! Largest α (rad/s²) for the rotation about e whose peak rate is peak(α) (file comment).
  template <class Peak>
  double design_alpha(const Vec3& e, double s_start, const Peak& peak, bool both_signs,
                      bool decelerate, const Quat* qs, int nq) const noexcept {
    double alpha = box_scale(mul(J_, e), rotation_box_Nm());
    if (!(alpha > 0.0) || !std::isfinite(alpha)) return 0.0;
    for (int it = 0; it < 80; ++it) {
      const double sd[2] = {decelerate ? -alpha : alpha, decelerate ? alpha : -alpha};
      if (rotation_fits(e, s_start, peak(alpha), sd, both_signs ? 2 : 1, qs, nq)) return alpha;
      alpha *= 0.8;
    }
    return 0.0;
  }

  //! Follow ω_ref = s(t) e from s0 through `arcs` arcs of constant ṡ (rad/s², s), the attitude
  //! reference being q_start ⊗ exp(θ(t) e). Thrust: the head start (when `thrust`) or none.
  bool track_rotation(const Vec3& e, double s0, const double* sdot, const double* dur, int arcs,
                      bool thrust) noexcept {
    const Quat q0 = quat();
    tau_carry_.setZero();
    double s = s0, theta = 0.0;
    for (int a = 0; a < arcs; ++a) {
      if (!(dur[a] > 0.0)) continue;
      const int pieces = pieces_for(dur[a], rot_seg_s(), room() - reserve_);
      if (pieces < 0) return fail(ConnectStatus::ExceedsCapacity);
      const double h = dur[a] / pieces;
      for (int i = 0; i < pieces; ++i) {
        const double s_end = s + sdot[a] * h;
        const double th_mid = theta + 0.5 * s * h + 0.125 * sdot[a] * h * h;
        const Quat q_mid = quat_multiply(q0, quat_from_rotation_vector_rad(th_mid * e));
        const Vec3 thr = thrust ? thrust_for(head_start_accel(h), q_mid) : Vec3::Zero();
        if (!emit_tracked(thr, s_end * e, q_mid, h)) return false;
        theta += s * h + 0.5 * sdot[a] * h * h;
        s = s_end;
      }
    }
    return true;
  }

  //! Phase 1: bring the body rate to zero about its own axis.
  bool despin(bool thrust) noexcept {
    const Vec3 w = omega();
    const double s0 = w.norm();
    if (!(s0 > 1e-15)) return true;
    const Vec3 e = w / s0;
    const Quat qs[1] = {quat()};
    const double alpha =
        design_alpha(e, s0, [](double) noexcept { return 0.0; }, false, true, qs, 1);
    if (!(alpha > 0.0)) return fail(ConnectStatus::StartRateTooHigh);
    const double sd[1] = {-alpha}, du[1] = {s0 / alpha};
    return track_rotation(e, s0, sd, du, 1, thrust);
  }

  //! Phase 3: rest-to-rest rotation to q_target about the fixed body axis of q⁻¹ q_target.
  bool slew(const Quat& q_target, bool thrust) noexcept {
    const Vec3 phi = rotation_vector_rad(quat_multiply(quat_conjugate(quat()), q_target));
    const double theta = phi.norm();
    if (!(theta > 1e-12)) return true;
    const Vec3 e = phi / theta;
    const Quat q_now = quat();
    const Quat qs[3] = {q_now, quat_multiply(q_now, quat_from_rotation_vector_rad(0.5 * theta * e)),
                        q_target};
    const double cap = rate_cap_radps();
    const auto peak = [theta, cap](double a) noexcept { return std::fmin(std::sqrt(a * theta), cap); };
    const double alpha = design_alpha(e, 0.0, peak, true, false, qs, 3);
    if (!(alpha > 0.0)) return fail(ConnectStatus::StartRateTooHigh);
    double sd[3], du[3];
    int arcs;
    if (alpha * theta <= cap * cap) {  // triangular
      const double ta = std::sqrt(theta / alpha);
      sd[0] = alpha, du[0] = ta, sd[1] = -alpha, du[1] = ta;
      arcs = 2;
    } else {  // trapezoidal: accelerate to the cap, coast, brake
      const double ta = cap / alpha, th_a = 0.5 * cap * cap / alpha;
      sd[0] = alpha, du[0] = ta, sd[1] = 0.0, du[1] = (theta - 2.0 * th_a) / cap;
      sd[2] = -alpha, du[2] = ta;
      arcs = 3;
    }
    return track_rotation(e, 0.0, sd, du, arcs, thrust);
  }

  // ---- translation ---------------------------------------------------------------------------
  //! Phase 2: thrust against v at the held attitude until at rest in T: each segment asks for
  //! the uniform deceleration that stops at the planned end, plus the natural acceleration.
  bool brake() noexcept {
    const Vec3 v = vel();
    const double vn = v.norm();
    if (!(vn > 1e-12)) return true;
    const Quat q = quat();
    const double a = box_scale(mul_t(rotation_matrix(q), -v / vn), thrust_box_N()) / mass_kg_;
    if (!(a > 0.0) || !std::isfinite(a)) return fail(ConnectStatus::NoFeasibleTransfer);
    const double T = vn / a;
    const int pieces = pieces_for(T, seg_s(), room() - reserve_);
    if (pieces < 0) return fail(ConnectStatus::ExceedsCapacity);
    const double h = T / pieces;
    tau_carry_.setZero();
    for (int i = 0; i < pieces; ++i) {
      const double left = T - i * h;
      const Vec3 a_T = -vel() / left - natural_accel(pos(), vel());
      if (!emit_held(thrust_for(a_T, q), q, h)) return false;
    }
    return true;
  }

  struct TranslationTask {
    double x0[6], xf[6];
    Eigen::Matrix3d R;       //!< held attitude, body to T
    Vec3 b;                  //!< body-axis acceleration bounds, m/s²
    double T0 = 0.0;         //!< free-space minimum time at the bounds b, s
    double T_budget = 0.0;   //!< longest duration the segment budget allows, s
    int budget = 0;          //!< segments available
  };

  //! Body thrust of target-frame acceleration a within the box (tolerance 1e-9 relative)?
  bool fits(const TranslationTask& t, const Vec3& a) const noexcept {
    const Vec3 u = mul_t(t.R, a * mass_kg_);
    const Vec3 box = thrust_box_N();
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(u[i]) <= box[i] * (1.0 + 1e-9))) return false;
    return true;
  }
  //! Correct the nominal on transfer_ to land exactly and check the box.
  bool finish_candidate(const TranslationTask& t) noexcept {
    transfer_.discretize(dyn());
    transfer_.set_attitude(t.R);
    if (!transfer_.correct(t.x0, t.xf, 1e-9, 1e-12)) return false;
    return transfer_.fit_box(t.x0, t.xf, t.b, opt_.box_fit_passes, 1e-3, 1e-9, 1e-12);
  }
  //! The same for a feed-forward nominal (bang-bang, line: the reference path's acceleration
  //! minus the natural acceleration along it), which misses only by the zero-order-hold
  //! residual. Where the policy has natural motion, a nominal that does not fit the box less
  //! kFeedForwardMargin is declined at once (O(N), no Gramian: the duration searches try many;
  //! its box ratio is left in nominal_ratio_),
  //! and one that does gets the O(1) two-piece correction of ZohTransfer, which the margin
  //! leaves room for; only when that fails is the full Gramian correction made. Without natural
  //! motion the nominal lands exactly and this is finish_candidate().
  static constexpr double kFeedForwardMargin = 1e-3;
  bool finish_feedforward(const TranslationTask& t) noexcept {
    if constexpr (Dynamics::kRotatingFrame) {
      if (full_fit_) return finish_candidate(t);
      transfer_.set_attitude(t.R);
      nominal_ratio_ = transfer_.box_ratio(t.b);
      if (!(nominal_ratio_ <= 1.0 - kFeedForwardMargin)) return false;
      transfer_.discretize(dyn());
      if (transfer_.correct_two_piece(dyn(), t.x0, t.xf, 1e-9, 1e-12) && transfer_.within_box(t.b))
        return true;
      return finish_candidate(t);
    } else {
      return finish_candidate(t);
    }
  }

  //! Nominal: per body axis fixed-duration (or curved: time-optimal then rest) bang-bang of
  //! duration T, minus the natural acceleration along the reference path.
  bool build_bang_bang(const TranslationTask& t, double T, bool curved) noexcept {
    double p0[3], w0[3], pf[3], wf[3];
    for (int i = 0; i < 3; ++i) {
      p0[i] = w0[i] = pf[i] = wf[i] = 0.0;
      for (int j = 0; j < 3; ++j) {  // body coordinates: Rᵀ r
        p0[i] += t.R(j, i) * t.x0[j];
        w0[i] += t.R(j, i) * t.x0[3 + j];
        pf[i] += t.R(j, i) * t.xf[j];
        wf[i] += t.R(j, i) * t.xf[3 + j];
      }
    }
    // A curved axis flies its time-optimal profile at its bound. Under natural motion that
    // bound is first lowered by the margin and then, pass by pass, by the largest natural
    // acceleration along the axis that the previous pass's path met, so the thrust the
    // feed-forward adds still fits (free space: one pass at the full bound).
    double shave[3] = {0.0, 0.0, 0.0};
    const int passes = Dynamics::kRotatingFrame && curved ? 3 : 1;
    for (int pass = 0; pass < passes; ++pass) {
      detail::AxisProfile prof[3];
      for (int i = 0; i < 3; ++i) {
        double bound = t.b[i];
        if constexpr (Dynamics::kRotatingFrame) bound = t.b[i] * (1.0 - 2.0 * kFeedForwardMargin) - shave[i];
        if (curved && std::fabs(wf[i]) <= 1e-12 && bound > 0.0)
          prof[i] = detail::min_time_then_rest(p0[i], w0[i], pf[i], wf[i], bound, T);
        if (!prof[i].ok) prof[i] = detail::fixed_time_bang_bang(p0[i], w0[i], pf[i], wf[i], T);
        if (!prof[i].ok) return false;
      }
      if (!lay_bang_bang(t, T, prof, p0, w0, shave)) return false;
      nominal_ratio_ = -1.0;
      if (finish_feedforward(t)) return true;
      if (!(nominal_ratio_ > 1.0 - kFeedForwardMargin)) return false;  // not the box: no pass helps
    }
    return false;
  }
  //! The pieces and the feed-forward nominal of the per-axis profiles `prof` (body axes, from
  //! p0, w0) over T; `nat_body` gets the largest |natural acceleration| along each body axis.
  bool lay_bang_bang(const TranslationTask& t, double T, const detail::AxisProfile* prof,
                     const double* p0, const double* w0, double* nat_body) noexcept {
    double brk[3 * detail::AxisProfile::kMaxArcs + 1];
    int nb = 0;
    for (int i = 0; i < 3; ++i) {
      double c = 0.0;
      for (int a = 0; a < prof[i].arcs; ++a) {
        c += prof[i].duration_s[a];
        if (c < T * (1.0 - 1e-12)) brk[nb++] = c;
      }
    }
    brk[nb++] = T;
    for (int i = 1; i < nb; ++i)  // insertion sort (at most 10 entries)
      for (int j = i; j > 0 && brk[j - 1] > brk[j]; --j) {
        const double tmp = brk[j];
        brk[j] = brk[j - 1];
        brk[j - 1] = tmp;
      }
    transfer_.clear();
    double prev = 0.0;
    for (int k = 0; k < nb; ++k) {
      if (brk[k] - prev <= 1e-9 * (1.0 + T)) continue;
      if (!transfer_.add_piece(brk[k] - prev, seg_s(), t.budget)) return false;
      prev = brk[k];
    }
    if (transfer_.segments() == 0) return false;
    for (int k = 0; k < transfer_.segments(); ++k) {
      const double tm = transfer_.start_s(k) + 0.5 * transfer_.segment_s(k);
      Vec3 aB, pB, vB;
      for (int i = 0; i < 3; ++i) {
        aB[i] = prof[i].accel_at(tm);
        prof[i].state_at(p0[i], w0[i], tm, pB[i], vB[i]);
      }
      const Vec3 nat = natural_accel(mul(t.R, pB), mul(t.R, vB));
      transfer_.accel_T_mps2(k) = mul(t.R, aB) - nat;
      if constexpr (Dynamics::kRotatingFrame) {
        const Vec3 nb_k = mul_t(t.R, nat);
        for (int i = 0; i < 3; ++i) nat_body[i] = std::fmax(nat_body[i], std::fabs(nb_k[i]));
      }
    }
    return true;
  }

  //! Nominal: along the line to x_pre from (near) rest, with the line's acceleration times
  //! `margin`, minus the natural acceleration along it. Requires the goal velocity on the line.
  bool build_line(const TranslationTask& t, double margin) noexcept {
    const Vec3 r0(t.x0[0], t.x0[1], t.x0[2]), v0(t.x0[3], t.x0[4], t.x0[5]);
    const Vec3 rf(t.xf[0], t.xf[1], t.xf[2]), vf(t.xf[3], t.xf[4], t.xf[5]);
    const Vec3 d = rf - r0;
    const double L = d.norm();
    if (!(L > 1e-9)) return false;
    const Vec3 dir = d / L;
    const double vf_l = vf.dot(dir), v0_l = v0.dot(dir);
    if ((vf - vf_l * dir).norm() > 1e-9 * (1.0 + vf.norm())) return false;  // goal velocity off the line
    if ((v0 - v0_l * dir).norm() > 1e-4) return false;                       // not (nearly) at rest
    const double a = box_scale(mul_t(t.R, dir), thrust_box_N()) / mass_kg_ * margin;
    if (!(a > 0.0) || !std::isfinite(a)) return false;
    double cruise = opt_.cruise_speed_mps;
    const double w = opt_.fuel_time_weight_mps2;
    if (!(cruise > 0.0) && opt_.objective == Objective::MinFuel && w > 0.0 && std::isfinite(w))
      cruise = std::sqrt(0.5 * w * L);
    if (cruise > 0.0) cruise = std::fmax(cruise, L / (0.9 * t.T_budget));  // fit the budget
    const detail::AxisProfile p = detail::line_profile(L, v0_l, vf_l, a, cruise);
    if (!p.ok) return false;
    transfer_.clear();
    for (int k = 0; k < p.arcs; ++k)
      if (!transfer_.add_piece(p.duration_s[k], seg_s(), t.budget)) return false;
    if (transfer_.segments() == 0) return false;
    for (int k = 0; k < transfer_.segments(); ++k) {
      const double tm = transfer_.start_s(k) + 0.5 * transfer_.segment_s(k);
      double s, sv;
      p.state_at(0.0, v0_l, tm, s, sv);
      transfer_.accel_T_mps2(k) = p.accel_at(tm) * dir - natural_accel(r0 + s * dir, sv * dir);
    }
    return finish_feedforward(t);
  }

  //! Nominal: zero, N >= 2 equal segments (the corrected sequence is the minimum-energy one).
  bool build_min_energy(const TranslationTask& t, double T) noexcept {
    transfer_.clear();
    const double seg = std::fmin(seg_s(), 0.5 * T);
    if (!transfer_.add_piece(T, seg, t.budget)) return false;
    return finish_candidate(t);
  }

  //! Nominal: the two impulses of duration T as finite burns at the ends (80 % of the box along
  //! each direction), the correction weighted 100:1 onto the burns.
  bool build_two_impulse(const TranslationTask& t, double T) noexcept {
    detail::Impulses ti;
    if (!detail::two_impulse(dyn(), t.x0, t.xf, T, ti)) return false;
    double tb[2] = {0.0, 0.0};
    Vec3 ab[2] = {Vec3::Zero(), Vec3::Zero()};
    const Vec3 dv[2] = {Vec3(ti.dv1[0], ti.dv1[1], ti.dv1[2]), Vec3(ti.dv2[0], ti.dv2[1], ti.dv2[2])};
    for (int k = 0; k < 2; ++k) {
      const double m = dv[k].norm();
      if (!(m > 1e-12)) continue;
      const Vec3 dir = dv[k] / m;
      const double a = 0.8 * box_scale(mul_t(t.R, dir), thrust_box_N()) / mass_kg_;
      if (!(a > 0.0) || !std::isfinite(a)) return false;
      tb[k] = m / a;
      ab[k] = a * dir;
    }
    if (!(tb[0] + tb[1] <= 0.9 * T)) return false;
    transfer_.clear();
    const double seg = seg_s();
    if (!transfer_.add_piece(tb[0], seg, t.budget)) return false;
    const int n1 = transfer_.segments();
    if (!transfer_.add_piece(T - tb[0] - tb[1], seg, t.budget)) return false;
    const int n2 = transfer_.segments();
    if (!transfer_.add_piece(tb[1], seg, t.budget)) return false;
    if (transfer_.segments() < 2) return false;
    for (int k = 0; k < transfer_.segments(); ++k) {
      const bool burn1 = k < n1, burn2 = k >= n2;
      transfer_.accel_T_mps2(k) = burn1 ? ab[0] : (burn2 ? ab[1] : Vec3::Zero());
      transfer_.weight(k).setConstant((burn1 || burn2) ? 1.0 : 0.01);
    }
    return finish_candidate(t);
  }

  //! Smallest feasible duration of build(T) in [t.T0, t.T_budget]: ×`grow` steps up from T0,
  //! then bisection. Leaves the feasible candidate on transfer_.
  //! Under natural motion (search_min_duration_natural) the search is steered by the nominal's
  //! box ratio instead.
  template <class Build>
  bool search_min_duration(const TranslationTask& t, double T_lo, double grow, const Build& build) noexcept {
    if constexpr (Dynamics::kRotatingFrame) return search_min_duration_natural(t, T_lo, grow, build);
    return search_min_duration_plain(t, T_lo, grow, build);
  }
  template <class Build>
  bool search_min_duration_plain(const TranslationTask& t, double T_lo, double grow, const Build& build) noexcept {
    double lo = 0.0, hi = -1.0;
    double T = T_lo;
    for (int it = 0; it < 400 && T <= t.T_budget; ++it) {
      if (build(T)) {
        hi = T;
        break;
      }
      lo = T;
      T *= it < 40 ? grow : 1.25;  // fine steps near the minimum time, coarse beyond
    }
    if (hi < 0.0) return false;
    if (lo > 0.0) {
      for (int it = 0; it < 8; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (build(mid)) hi = mid;
        else lo = mid;
      }
    }
    return build(hi);
  }
  //! The same search where the policy has natural motion. Every feed-forward build leaves its
  //! nominal's box ratio r(T) (nominal_ratio_, finish_feedforward()), which falls with T; the
  //! first feasible T is where r meets 1 − kFeedForwardMargin. Steps up from T_lo by the
  //! secant through the last two ratios (the first by sqrt(r), a rest-to-rest bang-bang's peak
  //! falling as 1/T²; each step at least 0.1 % and at most 25 %; `grow` when a build gives no
  //! ratio), then regula falsi on the bracket until it is 0.3 % wide: about 3 builds where the
  //! plain search makes 10 to 15.
  template <class Build>
  bool search_min_duration_natural(const TranslationTask& t, double T_lo, double grow,
                                   const Build& build) noexcept {
    const double target = (1.0 - kFeedForwardMargin) * (1.0 - 2e-4);
    const auto usable = [](double r) noexcept { return r > 0.0 && std::isfinite(r); };
    double lo = 0.0, r_lo = -1.0, hi = -1.0, r_hi = -1.0;
    double T = T_lo;
    for (int it = 0; it < 400 && T <= t.T_budget; ++it) {
      nominal_ratio_ = -1.0;
      if (build(T)) {
        hi = T;
        r_hi = nominal_ratio_;
        break;
      }
      const double r = nominal_ratio_;
      double g = it < 40 ? grow : 1.25;
      if (usable(r)) {
        if (lo > 0.0 && usable(r_lo) && r_lo > r)
          g = 1.0 + (1.0 - lo / T) * (r - target) / (r_lo - r);  // secant
        else
          g = std::sqrt(r / target);
        g = std::fmin(1.25, std::fmax(1.001, g));
      }
      lo = T;
      r_lo = r;
      T *= g;
    }
    if (hi < 0.0) {
      // No feed-forward nominal fits: far from the target, or on a weak axis, the natural
      // acceleration it fights is a good part of the box. The full correction (Gramian and box
      // fit, finish_candidate()) lets the path bend with the natural motion: the plain search
      // with it, as the last resort.
      full_fit_ = true;
      const bool ok = search_min_duration_plain(t, T_lo, grow, build);
      full_fit_ = false;
      return ok;
    }
    bool last_ok = true;
    for (int it = 0; it < 16 && lo > 0.0 && hi - lo > 3e-3 * hi; ++it) {
      double mid = 0.5 * (lo + hi);
      if (usable(r_lo) && r_hi >= 0.0 && std::isfinite(r_hi) && r_lo > r_hi) {
        const double f = (r_lo - target) / (r_lo - r_hi);
        mid = lo + (hi - lo) * std::fmin(0.95, std::fmax(0.05, f));
      }
      nominal_ratio_ = -1.0;
      last_ok = build(mid);
      if (last_ok) {
        hi = mid;
        r_hi = nominal_ratio_;
      } else {
        lo = mid;
        r_lo = nominal_ratio_;
      }
    }
    return last_ok || build(hi);
  }

  //! Min-fuel duration of the two-impulse transfer (Δv + w T), then its finite-burn build.
  bool search_two_impulse(const TranslationTask& t) noexcept {
    const double w_opt = opt_.fuel_time_weight_mps2;
    const double w = w_opt > 0.0 && std::isfinite(w_opt) ? w_opt : 0.0;
    const auto cost = [&](double T) noexcept {
      detail::Impulses ti;
      if (!detail::two_impulse(dyn(), t.x0, t.xf, T, ti)) return std::numeric_limits<double>::infinity();
      return ti.total_mps + w * T;
    };
    const double T_lo = std::fmax(t.T0, 1.0), T_hi = t.T_budget;
    if (!(T_hi > T_lo)) return false;
    constexpr int K = 32;
    double Ts[K], Cs[K];
    const double ratio = std::pow(T_hi / T_lo, 1.0 / (K - 1));
    for (int k = 0; k < K; ++k) {
      Ts[k] = k == K - 1 ? T_hi : T_lo * std::pow(ratio, k);
      Cs[k] = cost(Ts[k]);
    }
    bool tried[K] = {};
    for (int attempt = 0; attempt < 6; ++attempt) {
      int j = -1;
      for (int k = 0; k < K; ++k)
        if (!tried[k] && std::isfinite(Cs[k]) && (j < 0 || Cs[k] < Cs[j])) j = k;
      if (j < 0) return false;
      tried[j] = true;
      // golden section on [T_{j-1}, T_{j+1}]
      double a = Ts[j > 0 ? j - 1 : 0], b = Ts[j < K - 1 ? j + 1 : K - 1];
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double c = b - g * (b - a), d = a + g * (b - a);
      double fc = cost(c), fd = cost(d);
      for (int it = 0; it < 20; ++it) {
        if (fc < fd) {
          b = d, d = c, fd = fc;
          c = b - g * (b - a), fc = cost(c);
        } else {
          a = c, c = d, fc = fd;
          d = a + g * (b - a), fd = cost(d);
        }
      }
      const double T_best = fc < fd ? c : d;
      const double T_pick = std::fmin(fc, fd) <= Cs[j] ? T_best : Ts[j];
      if (build_two_impulse(t, T_pick)) return true;
      if (T_pick != Ts[j] && build_two_impulse(t, Ts[j])) return true;
    }
    return false;
  }

  //! Phase 4: from the current state to x_pre_ with the attitude held.
  bool translate() noexcept {
    TranslationTask t;
    for (int i = 0; i < 6; ++i) {
      t.x0[i] = x_[i];
      t.xf[i] = xpre_[i];
    }
    double d[6];
    for (int i = 0; i < 6; ++i) d[i] = t.xf[i] - t.x0[i];
    if (!detail::ZohTransfer<Dynamics>::miss_exceeds(d, 1e-9, 1e-12)) return true;  // already there
    const Quat q = quat();
    t.R = rotation_matrix(q);
    t.b = thrust_box_N() / mass_kg_;
    t.budget = std::min(room() - reserve_, static_cast<int>(kMaxConnectSegments));
    if (t.budget < 1) return fail(ConnectStatus::ExceedsCapacity);
    t.T_budget = t.budget * seg_s();  // an upper bound: add_piece() enforces the exact count
    double T0 = 0.0;
    for (int i = 0; i < 3; ++i) {
      double p0 = 0.0, w0 = 0.0, pf = 0.0, wf = 0.0;
      for (int j = 0; j < 3; ++j) {
        p0 += t.R(j, i) * t.x0[j];
        w0 += t.R(j, i) * t.x0[3 + j];
        pf += t.R(j, i) * t.xf[j];
        wf += t.R(j, i) * t.xf[3 + j];
      }
      T0 = std::fmax(T0, bang_bang_min_time(p0, w0, pf, wf, t.b[i], t.b[i]));
    }
    if (!std::isfinite(T0)) return fail(ConnectStatus::InvalidInput);
    if (!(T0 <= t.T_budget)) return fail(ConnectStatus::ExceedsCapacity);
    t.T0 = T0 > 1e-6 ? T0 : 1e-6;

    const bool rotating = Dynamics::kRotatingFrame;
    bool curved = false;
    if (opt_.objective == Objective::MinTime) {
      curved = !opt_.synchronize_axes || (opt_.alternate_profiles && (attempt_now_ & 1u));
    }
    bool ok = false;
    const auto bang = [&](double T) noexcept { return build_bang_bang(t, T, curved); };
    const auto energy = [&](double T) noexcept { return build_min_energy(t, T); };
    const auto line = [&]() noexcept {
      for (double m : {1.0, 0.75, 0.5, 0.25})
        if (build_line(t, m)) return true;
      return false;
    };
    switch (opt_.objective) {
      case Objective::MinTime: break;
      case Objective::MinDistance:
        ok = line();
        if (ok) report_.transfer = TransferKind::StraightLine;
        break;
      case Objective::MinFuel:
        if (!rotating) {
          ok = line();
          if (ok) report_.transfer = TransferKind::StraightLine;
        }
        if (!ok) {
          ok = search_two_impulse(t);
          if (ok) report_.transfer = TransferKind::FiniteBurnTwoImpulse;
        }
        break;
    }
    if (!ok) {
      ok = search_min_duration(t, t.T0, 1.04, bang);
      if (ok) report_.transfer = curved ? TransferKind::CurvedBangBang : TransferKind::BodyAxisBangBang;
    }
    if (!ok) {
      ok = search_min_duration(t, t.T0, 1.1, energy);
      if (ok) report_.transfer = TransferKind::MinimumEnergy;
    }
    if (!ok) return fail(ConnectStatus::NoFeasibleTransfer);
    report_.translation_s = transfer_.total_s();
    return fly_transfer(t);
  }

  //! Fly the segments on transfer_ at the held attitude (thrust m Rᵀ a_k, torque holding ω at 0)
  //! and, when the measured miss exceeds 1e-6 m or 1e-8 m/s (a non-linear policy, say), correct
  //! once for it and fly again.
  bool fly_transfer(const TranslationTask& t) noexcept {
    const int n_start = n_;
    const State x_start = x_;
    const ConnectReport rep_start = report_;
    const Quat q = quat();
    for (int pass = 0; pass < 2; ++pass) {
      tau_carry_.setZero();
      for (int k = 0; k < transfer_.segments(); ++k) {
        const Vec3 u = mul_t(t.R, transfer_.accel_T_mps2(k) * mass_kg_);
        if (!emit_held(u, q, transfer_.segment_s(k))) return false;
      }
      double d[6];
      for (int i = 0; i < 6; ++i) d[i] = t.xf[i] - x_[i];
      if (!detail::ZohTransfer<Dynamics>::miss_exceeds(d, 1e-6, 1e-8) || pass == 1) return true;
      if (!transfer_.correct_miss(d)) return true;
      for (int k = 0; k < transfer_.segments(); ++k)
        if (!fits(t, transfer_.accel_T_mps2(k))) return true;  // keep the first flight
      n_ = n_start;
      x_ = x_start;
      report_ = rep_start;
    }
    return true;
  }

  // ---- the whole manoeuvre -------------------------------------------------------------------
  ConnectStatus connect(const State& from, Control* u, double* dt_s, int capacity) noexcept {
    if (u == nullptr || dt_s == nullptr || capacity < 1) return ConnectStatus::InvalidInput;
    if (model_.params_error() != nullptr || goal_.validate() != nullptr)
      return ConnectStatus::InvalidInput;
    if (!from.allFinite()) return ConnectStatus::InvalidInput;
    if (std::fabs(from.segment<4>(kQuat).norm() - 1.0) > model_.options().quat_norm_tolerance)
      return ConnectStatus::InvalidInput;
    if (!((from.segment<3>(kPos) - goal_.position_m).norm() <= opt_.max_distance_m))
      return ConnectStatus::TooFar;
    out_u_ = u;
    out_dt_ = dt_s;
    cap_ = capacity < kMaxConnectSegments ? capacity : kMaxConnectSegments;
    x_ = from;
    status_ = ConnectStatus::Connected;
    const bool timed = opt_.objective == Objective::MinTime;
    const bool head_start = timed && opt_.thrust_during_rotation;
    attempt_now_ = attempt_++;

    // Phase 0: the spin-up, designed from the goal.
    const Vec3 wg = goal_.angular_velocity_radps;
    const double S = wg.norm();
    Vec3 e_s = Vec3::UnitX();
    double alpha_s = 0.0, T_s = 0.0;
    Quat q_pre = goal_.attitude;
    reserve_ = 0;
    if (S > 0.0) {
      if (!(S < 0.999 * model_.options().max_angular_rate_radps)) return ConnectStatus::GoalRateUnreachable;
      e_s = wg / S;
      const Quat qs[1] = {goal_.attitude};
      alpha_s = design_alpha(e_s, 0.0, [S](double) noexcept { return S; }, false, false, qs, 1);
      if (!(alpha_s > 0.0)) return ConnectStatus::GoalRateUnreachable;
      T_s = S / alpha_s;
      const double theta_s = 0.5 * S * S / alpha_s;
      q_pre = quat_multiply(goal_.attitude, quat_from_rotation_vector_rad(-theta_s * e_s));
      reserve_ = pieces_for(T_s, rot_seg_s(), cap_);
      if (reserve_ < 0) return ConnectStatus::ExceedsCapacity;
    }
    if (q_pre[0] < 0.0) q_pre = -q_pre;
    // x_pre: the state that drifts onto the goal's (r, v) in T_s.
    {
      TranslationState xg;
      xg << goal_.position_m, goal_.velocity_mps;
      TranslationState xp = xg;
      if (T_s > 0.0) {
        if constexpr (!Dynamics::kRotatingFrame) {  // no natural motion: a straight drift
          xp.head<3>() = goal_.position_m - T_s * goal_.velocity_mps;
        } else if constexpr (kClosedFormTranslation<Dynamics>) {  // exact and time-invariant
          const TranslationMatrix phi = dyn().transition(-T_s);  // Φ(T)⁻¹ = Φ(−T)
          for (int i = 0; i < 6; ++i) {
            double v = 0.0;
            for (int j = 0; j < 6; ++j) v += phi(i, j) * xg[j];
            xp[i] = v;
          }
        } else {
          const TranslationMatrix phi = dyn().transition(T_s);
          double A[6][6], b[6], y[6];
          for (int i = 0; i < 6; ++i) {
            b[i] = xg[i];
            for (int j = 0; j < 6; ++j) A[i][j] = phi(i, j);
          }
          if (!detail::solve6(A, b, y)) return ConnectStatus::InvalidInput;
          for (int i = 0; i < 6; ++i) xp[i] = y[i];
        }
      }
      if (!xp.allFinite()) return ConnectStatus::InvalidInput;
      for (int i = 0; i < 6; ++i) xpre_[i] = xp[i];
    }

    if (!despin(head_start)) return status_;
    const bool brake_first = opt_.objective == Objective::MinDistance ||
                             (opt_.objective == Objective::MinFuel && !Dynamics::kRotatingFrame);
    if (brake_first && !brake()) return status_;
    // The slew's attitude error (second order in the segment, for an anisotropic body or a
    // rotating frame) is removed by up to two more, short, slews.
    for (int k = 0; k < 3; ++k) {
      if (k > 0 && !(attitude_angle_rad(quat(), q_pre) > 1e-9)) break;
      if (!slew(q_pre, head_start)) return status_;
    }
    if (!translate()) return status_;
    if (S > 0.0) {
      const double sd[1] = {alpha_s}, du[1] = {T_s};
      reserve_ = 0;
      const double t0 = report_.duration_s;
      if (!track_rotation(e_s, 0.0, sd, du, 1, false)) return status_;
      report_.spin_up_s = report_.duration_s - t0;
    }
    if (n_ < 1) return ConnectStatus::AlreadyAtGoal;
    if (opt_.verify_goal && !goal_.contains(x_)) return ConnectStatus::MissedGoal;
    return ConnectStatus::Connected;
  }

  Model model_;
  GoalRegion goal_;
  ConnectorOptions opt_;
  double mass_kg_ = 100.0;
  Eigen::Matrix3d J_ = Eigen::Matrix3d::Identity();
  ConnectReport report_{};
  // Per-call scratch (one planner, one call at a time).
  Control* out_u_ = nullptr;
  double* out_dt_ = nullptr;
  int cap_ = 0, n_ = 0, reserve_ = 0;
  ConnectStatus status_ = ConnectStatus::Connected;
  std::uint32_t attempt_ = 0, attempt_now_ = 0;
  State x_ = State::Zero();
  double xpre_[6] = {};
  detail::ZohTransfer<Dynamics> transfer_{};
  //! The last feed-forward nominal's largest body-axis |acceleration| / bound (-1: none was
  //! measured; rotating frames only): the duration search steps by it.
  double nominal_ratio_ = -1.0;
  //! search_min_duration_natural()'s last resort: feed-forward nominals get the full correction.
  bool full_fit_ = false;
  //! Rotating frames: the Newton correction of the last tracked segment, carried to the next
  //! (reset at the start of every rotation and of every held phase).
  Vec3 tau_carry_ = Vec3::Zero();
  //! Φ(h), Γ(h) of the last closed-form held segment (consecutive segments share h).
  cw::Zoh held_zoh_{};
};

}  // namespace sbmpo::spacecraft
