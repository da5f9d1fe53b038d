#pragma once
//! @file translation_nominals.hpp
//! The analytic connector's translation nominals (guidance/connector.hpp, "Translation"): the
//! brake, the candidate checks and corrections, and the body-axis bang-bang, straight-line,
//! minimum-energy and finite-burn two-impulse nominals.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/guidance/detail/axis_profiles.hpp"
#include "sbmpo/spacecraft/guidance/detail/rotation_phases.hpp"
#include "sbmpo/spacecraft/guidance/detail/zoh_transfer.hpp"

namespace sbmpo::spacecraft::detail {

template <class Dynamics>
class ConnectorNominals : public ConnectorRotations<Dynamics> {
  using Base = ConnectorRotations<Dynamics>;

 public:
  using Base::Base;

 protected:
  using Vec3 = Eigen::Vector3d;
  using Base::thrust_box_N;
  using Base::seg_s;
  using Base::mul;
  using Base::mul_t;
  using Base::box_scale;
  using Base::pieces_for;
  using Base::room;
  using Base::pos;
  using Base::vel;
  using Base::quat;
  using Base::dyn;
  using Base::natural_accel;
  using Base::fail;
  using Base::emit_held;
  using Base::thrust_for;
  using Base::opt_;
  using Base::mass_kg_;
  using Base::reserve_;
  using Base::tau_carry_;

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
    const bool fuel = opt_.objective == Objective::MinFuel || opt_.objective == Objective::MinPropellant;
    if (!(cruise > 0.0) && fuel && w > 0.0 && std::isfinite(w))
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


  detail::ZohTransfer<Dynamics> transfer_{};
  //! The last feed-forward nominal's largest body-axis |acceleration| / bound (-1: none was
  //! measured; rotating frames only): the duration search steps by it.
  double nominal_ratio_ = -1.0;
  //! search_min_duration_natural()'s last resort: feed-forward nominals get the full correction.
  bool full_fit_ = false;
};

}  // namespace sbmpo::spacecraft::detail
