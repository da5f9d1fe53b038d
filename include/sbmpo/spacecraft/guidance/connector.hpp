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
//! Files, one concern each, as a chain of layers (each a class template deriving from the
//! one before): connector_types.hpp (options, statuses, report), detail/segment_writer.hpp
//! (state, limits, inverse dynamics, segment emission), detail/rotation_phases.hpp (rotations),
//! detail/translation_nominals.hpp (nominals and corrections), detail/translation_search.hpp
//! (duration searches, the translation phase), and this file (the orchestration of the phases).
//!
//! Real-time use: no allocation (fixed buffers sized by kMaxConnectSegments, ~30 kB in the
//! object), no exceptions, and every float-to-int conversion is range-checked first.

#include <cmath>
#include <cstdint>
#include <type_traits>

#include <Eigen/Core>

#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/connector_types.hpp"
#include "sbmpo/spacecraft/guidance/detail/aligned_burns.hpp"
#include "sbmpo/spacecraft/guidance/detail/zoh_transfer.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The analytic connector for the dynamics policy `Dynamics` (file comment).
template <class Dynamics = FreeSpace>
class RendezvousConnector : public detail::ConnectorBurns<Dynamics> {
  using Base = detail::ConnectorBurns<Dynamics>;

 public:
  using DynamicsType = Dynamics;
  using Model = typename Base::Model;

  RendezvousConnector() : RendezvousConnector(SpacecraftParams{}, GoalRegion{}) {}
  //! `model_options` and `dynamics` must be those of the planner's model, so that the
  //! connector's own flight of its proposal matches the planner's exactly.
  RendezvousConnector(const SpacecraftParams& craft, const GoalRegion& goal,
                      const ConnectorOptions& options = ConnectorOptions{},
                      const ModelOptions& model_options = ModelOptions{},
                      const Dynamics& dynamics = Dynamics{})
      : Base(craft, goal, options, model_options, dynamics) {}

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
  using Base::params;
  using Base::rot_seg_s;
  using Base::pieces_for;
  using Base::quat;
  using Base::dyn;
  using Base::model_;
  using Base::goal_;
  using Base::opt_;
  using Base::report_;
  using Base::out_u_;
  using Base::out_dt_;
  using Base::cap_;
  using Base::n_;
  using Base::reserve_;
  using Base::status_;
  using Base::attempt_;
  using Base::attempt_now_;
  using Base::x_;
  using Base::xpre_;
  using Base::design_alpha;
  using Base::track_rotation;
  using Base::despin;
  using Base::slew;
  using Base::brake;
  using Base::translate;
  using Base::aligned_burns;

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
    const bool fuel = opt_.objective == Objective::MinFuel || opt_.objective == Objective::MinPropellant;
    // Aligned burns (aligned_burns.hpp): for the propellant objective, and for the fuel one
    // under a rotating frame (transfers of up to three orbits); the held-attitude transfer
    // below is the fallback.
    bool burned = false;
    if (opt_.objective == Objective::MinPropellant || (fuel && Dynamics::kRotatingFrame)) {
      const int n_mark = n_;
      const State x_mark = x_;
      const ConnectReport rep_mark = report_;
      burned = aligned_burns(q_pre);
      if (!burned) {
        n_ = n_mark;
        x_ = x_mark;
        report_ = rep_mark;
        status_ = ConnectStatus::Connected;
      }
    }
    const bool brake_first = opt_.objective == Objective::MinDistance || (fuel && !Dynamics::kRotatingFrame);
    if (!burned && brake_first && !brake()) return status_;
    // The slew's attitude error (second order in the segment, for an anisotropic body or a
    // rotating frame) is removed by up to two more, short, slews (not after aligned burns: their
    // last slew ends the translation, and the chaser would drift on during the extra ones).
    for (int k = burned ? 3 : 0; k < 3; ++k) {
      if (k > 0 && !(attitude_angle_rad(quat(), q_pre) > 1e-9)) break;
      if (!slew(q_pre, head_start)) return status_;
    }
    if (!burned && !translate()) return status_;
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
};

}  // namespace sbmpo::spacecraft
