#pragma once
//! @file aligned_burns.hpp
//! The analytic connector's transfer of aligned burns (guidance/connector.hpp, the
//! min-propellant objective, and the min-fuel one under a rotating frame): coast, burn, coast,
//! burn, coast, with the body turned between the burns so that each burn fires along one body
//! axis. Six body-axis thrusters burn propellant in proportion to |u_x| + |u_y| + |u_z| (the L1
//! delta-v, DeltaVL1Cost); a burn along a single body axis has |u|₁ = |u|₂, so these burns
//! cost what the impulses of the two-impulse transfer cost, where a burn at a held attitude
//! pays up to √3 more. The turns are flown with the thrust off: reaction wheels cost no
//! propellant, and the translation meanwhile drifts (the drift is known in closed form and is
//! part of the design).
//!
//! Design (all from the state after the de-spin, x, at attitude q, toward x_pre, the state the
//! spin-up must start from, and its attitude q_pre):
//!   1. slew to A1 (t1 s, drift x1 = Φ(t1) x);
//!   2. burn 1 along A1's chosen body axis for tb1 s at 95 % of that axis' thrust;
//!   3. coast: slew A1 -> A2 (thrust off), then drift;
//!   4. burn 2 along A2's body axis, ending at x2 = Φ(−tf) x_pre;
//!   5. slew A2 -> q_pre in tf s (thrust off), drifting onto x_pre.
//! The transfer duration T (burn 1 start to burn 2 end) minimises |Δv1| + |Δv2| + w T over the
//! impulsive two-impulse transfers from x1 to x2 (w = fuel_time_weight_mps2; horizon up to three
//! orbits under a rotating frame). Each A_k turns the body axis nearest the burn direction
//! onto it (the least rotation). The two burns' target-frame accelerations a1, a2 then solve the
//! six landing equations
//!   Φ(T − tb1) Γ(tb1) a1 + Γ(tb2) a2 = x2 − Φ(T) x1
//! exactly, with the burn durations rescaled to 95 % of the axis' thrust (three rounds). The
//! whole design is made three times: the first from the impulses at the start attitude, each
//! next one with the attitudes aligned to the burns the one before solved (t1 and tf depend on
//! them); the last round's burns are solved for exactly the slews that are flown.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/guidance/detail/translation_search.hpp"

namespace sbmpo::spacecraft::detail {

template <class Dynamics>
class ConnectorBurns : public ConnectorTranslation<Dynamics> {
  using Base = ConnectorTranslation<Dynamics>;

 public:
  using Base::Base;

 protected:
  using Vec3 = Eigen::Vector3d;
  using SlewPlan = typename Base::SlewPlan;
  using Base::dyn;
  using Base::emit_held;
  using Base::fail;
  using Base::mass_kg_;
  using Base::mul;
  using Base::mul_t;
  using Base::n_;
  using Base::opt_;
  using Base::plan_slew;
  using Base::quat;
  using Base::report_;
  using Base::room;
  using Base::reserve_;
  using Base::seg_s;
  using Base::fly_slew;
  using Base::thrust_box_N;
  using Base::x_;
  using Base::xpre_;

  //! Fraction of the burn axis' thrust each burn is sized for: the solved burn has small
  //! components off its axis (the finite-burn correction), which the rest of the box takes.
  static constexpr double kBurnAuthority = 0.95;

  //! The horizon of the transfer's duration: three orbits of the frame's rate under a rotating
  //! frame, else the segment budget at seg_s (s).
  double transfer_horizon_s() const noexcept {
    const double c = dyn().frame_rate_T_radps().norm();
    if (Dynamics::kRotatingFrame && c > 0.0) return 3.0 * 6.283185307179586 / c;
    return seg_s() * static_cast<double>(room() - reserve_);
  }
  //! Longest coast edge, s: a twentieth of an orbit under a rotating frame (the edge check's
  //! cubic reference then strays from the arc by about 5e-4 of the range), seg_s otherwise.
  double coast_segment_s() const noexcept {
    const double c = dyn().frame_rate_T_radps().norm();
    if (Dynamics::kRotatingFrame && c > 0.0) return std::fmax(seg_s(), 0.05 * 6.283185307179586 / c);
    return seg_s();
  }

  //! The least rotation of q that turns its body axis nearest to `d` (unit, T) onto d; `axis`
  //! gets that body axis' index.
  static Quat aligned_attitude(const Quat& q, const Vec3& d, int& axis) noexcept {
    const Eigen::Matrix3d R = rotation_matrix(q);
    double best = -2.0;
    Vec3 b = Vec3::UnitX();
    axis = 0;
    for (int i = 0; i < 3; ++i)
      for (double sgn : {1.0, -1.0}) {
        const Vec3 bi = sgn * R.col(i);
        const double c = bi.dot(d);
        if (c > best) {
          best = c;
          b = bi;
          axis = i;
        }
      }
    const Vec3 k = b.cross(d);
    const double s = k.norm();
    const double ang = std::atan2(s, b.dot(d));
    if (!(s > 1e-15)) return q;  // already aligned (or exactly opposite, impossible: best >= 0)
    Quat out = quat_multiply(quat_from_rotation_vector_rad(ang * k / s), q);
    if (out[0] < 0.0) out = -out;
    return out;
  }

  static void drift(const Dynamics& d, const double x[6], double t, double out[6]) noexcept {
    const TranslationMatrix phi = d.transition(t);
    for (int i = 0; i < 6; ++i) {
      double v = 0.0;
      for (int j = 0; j < 6; ++j) v += phi(i, j) * x[j];
      out[i] = v;
    }
  }

  //! The design (file comment) and its flight. False (status set) when it does not fit.
  bool aligned_burns(const Quat& q_pre) noexcept {
    const double w_opt = opt_.fuel_time_weight_mps2;
    const double w = w_opt > 0.0 && std::isfinite(w_opt) ? w_opt : 0.0;
    const Quat q0 = quat();
    double x0[6];
    for (int i = 0; i < 6; ++i) x0[i] = x_[i];
    const Vec3 box = thrust_box_N();
    Quat A1 = q0, A2 = q0;
    int ax1 = 0, ax2 = 0;
    double T = -1.0, tb[2] = {0.0, 0.0};
    Vec3 acc[2] = {Vec3::Zero(), Vec3::Zero()};
    SlewPlan s1, s12, sf;
    double x1[6], x2[6];
    const double horizon = transfer_horizon_s();
    for (int round = 0; round < 3; ++round) {
      s1 = plan_slew(q0, A1);
      sf = plan_slew(A2, q_pre);
      if (!s1.ok || !sf.ok) return fail(ConnectStatus::StartRateTooHigh);
      drift(dyn(), x0, s1.total_s, x1);
      drift(dyn(), xpre_, -sf.total_s, x2);
      Impulses ti;
      if (round == 0) {  // the duration, once: least |Δv1| + |Δv2| + w T
        T = best_two_impulse_duration(x1, x2, w, horizon - s1.total_s - sf.total_s);
        if (!(T > 0.0)) return fail(ConnectStatus::NoFeasibleTransfer);
      }
      if (!two_impulse(dyn(), x1, x2, T, ti)) return fail(ConnectStatus::NoFeasibleTransfer);
      const Vec3 dv[2] = {Vec3(ti.dv1[0], ti.dv1[1], ti.dv1[2]), Vec3(ti.dv2[0], ti.dv2[1], ti.dv2[2])};
      if (round == 0) {  // the first attitudes from the impulses (their body axes for the limits)
        if (dv[0].norm() > 1e-12) (void)aligned_attitude(q0, dv[0].normalized(), ax1);
        if (dv[1].norm() > 1e-12) (void)aligned_attitude(q0, dv[1].normalized(), ax2);
      }
      const int axk[2] = {ax1, ax2};
      for (int k = 0; k < 2; ++k) tb[k] = dv[k].norm() / (kBurnAuthority * box[axk[k]] / mass_kg_);
      for (int it = 0; it < 3; ++it) {
        if (!(tb[0] + tb[1] < T)) return fail(ConnectStatus::NoFeasibleTransfer);
        if (!solve_burns(x1, x2, T, tb, acc)) return fail(ConnectStatus::NoFeasibleTransfer);
        for (int k = 0; k < 2; ++k) {
          const double a_lim = kBurnAuthority * box[axk[k]] / mass_kg_;
          if (acc[k].norm() > 0.0) tb[k] *= acc[k].norm() / a_lim;
        }
      }
      if (!solve_burns(x1, x2, T, tb, acc)) return fail(ConnectStatus::NoFeasibleTransfer);
      // The attitudes the next round designs with (the last round's are the ones flown, so
      // its burns are solved for exactly the slews that are flown).
      if (round < 2) {
        if (acc[0].norm() > 1e-15) A1 = aligned_attitude(q0, acc[0].normalized(), ax1);
        if (acc[1].norm() > 1e-15) A2 = aligned_attitude(A1, acc[1].normalized(), ax2);
      }
    }
    s12 = plan_slew(A1, A2);
    if (!s12.ok) return fail(ConnectStatus::StartRateTooHigh);
    const double coast = T - tb[0] - tb[1];
    if (!(coast >= s12.total_s)) return fail(ConnectStatus::NoFeasibleTransfer);
    // The body thrust of each burn must fit the box at its attitude.
    const Vec3 u1 = mul_t(rotation_matrix(A1), acc[0] * mass_kg_);
    const Vec3 u2 = mul_t(rotation_matrix(A2), acc[1] * mass_kg_);
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(u1[i]) <= box[i]) || !(std::fabs(u2[i]) <= box[i]))
        return fail(ConnectStatus::NoFeasibleTransfer);
    // Fly it. Each burn's body thrust is taken at the attitude the slew really reached (within
    // ~1e-5 rad of A_k), so the target-frame acceleration is the solved one exactly.
    if (!fly_slew(s1)) return false;
    if (!emit_pieces(burn_thrust(acc[0]), tb[0], seg_s())) return false;
    if (!fly_slew(s12)) return false;
    if (!emit_pieces(Vec3::Zero(), coast - s12.total_s, coast_segment_s())) return false;
    if (!emit_pieces(burn_thrust(acc[1]), tb[1], seg_s())) return false;
    if (!fly_slew(sf)) return false;
    report_.translation_s = T;
    report_.transfer = TransferKind::AlignedBurns;
    return true;
  }

  //! The body thrust giving the target-frame acceleration a at the current attitude (N).
  Vec3 burn_thrust(const Vec3& a) const noexcept { return mul_t(rotation_matrix(quat()), a * mass_kg_); }

  //! Held-attitude segments of body thrust u over `dur` s, in equal pieces of at most `piece`.
  bool emit_pieces(const Vec3& u, double dur, double piece) noexcept {
    if (!(dur > 1e-9)) return true;
    const double np = std::ceil(dur / piece - 1e-9);
    if (!(np <= static_cast<double>(room() - reserve_))) return fail(ConnectStatus::ExceedsCapacity);
    const int n = np < 1.0 ? 1 : static_cast<int>(np);
    const Quat q = quat();
    for (int k = 0; k < n; ++k)
      if (!emit_held(u, q, dur / n)) return false;
    return true;
  }

  //! Accelerations a1 over [0, tb1] and a2 over [T − tb2, T] landing x1 on x2 in T (6 x 6).
  bool solve_burns(const double x1[6], const double x2[6], double T, const double tb[2], Vec3 acc[2]) const noexcept {
    const TranslationMatrix phiT = dyn().transition(T);
    const TranslationMatrix phic = dyn().transition(T - tb[0]);
    const cw::ForcingMatrix g1 = cw::forcing_matrix(dyn(), tb[0]);
    const cw::ForcingMatrix g2 = cw::forcing_matrix(dyn(), tb[1]);
    double A[6][6], b[6], y[6];
    for (int i = 0; i < 6; ++i) {
      double v = x2[i];
      for (int j = 0; j < 6; ++j) v -= phiT(i, j) * x1[j];
      b[i] = v;
      for (int j = 0; j < 3; ++j) {
        double m = 0.0;
        for (int l = 0; l < 6; ++l) m += phic(i, l) * g1(l, j);
        A[i][j] = m;
        A[i][3 + j] = g2(i, j);
      }
    }
    if (!solve6(A, b, y)) return false;
    acc[0] = Vec3(y[0], y[1], y[2]);
    acc[1] = Vec3(y[3], y[4], y[5]);
    return acc[0].allFinite() && acc[1].allFinite();
  }

  //! The duration in (0, T_max] of least |Δv1| + |Δv2| + w T (impulsive, x1 to x2): a scan
  //! of 64 geometric (from 1 s) and 128 evenly spaced durations (the cheap transfers of several
  //! orbits sit in narrow valleys just short of whole orbits, where Φ_rv turns singular),
  //! refined by golden section around the best three.
  double best_two_impulse_duration(const double x1[6], const double x2[6], double w, double T_max) const noexcept {
    const double T_lo = 1.0;
    if (!(T_max > 2.0 * T_lo)) return -1.0;
    const auto cost = [&](double T) noexcept {
      Impulses ti;
      if (!two_impulse(dyn(), x1, x2, T, ti)) return std::numeric_limits<double>::infinity();
      return ti.total_mps + w * T;
    };
    constexpr int KG = 64, KL = 128, K = KG + KL;
    double Ts[K], Cs[K];
    const double ratio = std::pow(T_max / T_lo, 1.0 / (KG - 1));
    for (int k = 0; k < KG; ++k) Ts[k] = k == KG - 1 ? T_max : T_lo * std::pow(ratio, k);
    for (int k = 0; k < KL; ++k) Ts[KG + k] = T_max * (k + 1) / KL;
    for (int i = 1; i < K; ++i)  // insertion sort by duration
      for (int j = i; j > 0 && Ts[j - 1] > Ts[j]; --j) {
        const double tmp = Ts[j];
        Ts[j] = Ts[j - 1];
        Ts[j - 1] = tmp;
      }
    for (int k = 0; k < K; ++k) Cs[k] = cost(Ts[k]);
    double best_T = -1.0, best_c = std::numeric_limits<double>::infinity();
    bool tried[K] = {};
    for (int attempt = 0; attempt < 3; ++attempt) {
      int j = -1;
      for (int k = 0; k < K; ++k)
        if (!tried[k] && std::isfinite(Cs[k]) && (j < 0 || Cs[k] < Cs[j])) j = k;
      if (j < 0) break;
      tried[j] = true;
      double a = Ts[j > 0 ? j - 1 : 0], b = Ts[j < K - 1 ? j + 1 : K - 1];
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double c = b - g * (b - a), d = a + g * (b - a);
      double fc = cost(c), fd = cost(d);
      for (int it = 0; it < 30; ++it) {
        if (fc < fd) {
          b = d, d = c, fd = fc;
          c = b - g * (b - a), fc = cost(c);
        } else {
          a = c, c = d, fc = fd;
          d = a + g * (b - a), fd = cost(d);
        }
      }
      const double Tb = fc < fd ? c : d, cb = std::fmin(fc, fd);
      if (cb < best_c) {
        best_c = cb;
        best_T = Tb;
      }
      if (Cs[j] < best_c) {
        best_c = Cs[j];
        best_T = Ts[j];
      }
    }
    return best_T;
  }
};

}  // namespace sbmpo::spacecraft::detail
