#pragma once
//! @file translation_search.hpp
//! The analytic connector's translation phase (guidance/connector.hpp, phase 4): the duration
//! searches over the nominals, the min-fuel two-impulse search, and the flight of the chosen
//! transfer.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/guidance/detail/translation_nominals.hpp"

namespace sbmpo::spacecraft::detail {

template <class Dynamics>
class ConnectorTranslation : public ConnectorNominals<Dynamics> {
  using Base = ConnectorNominals<Dynamics>;

 public:
  using Base::Base;

 protected:
  using Vec3 = Eigen::Vector3d;
  using TranslationTask = typename Base::TranslationTask;
  using Base::thrust_box_N;
  using Base::seg_s;
  using Base::mul_t;
  using Base::room;
  using Base::quat;
  using Base::dyn;
  using Base::fail;
  using Base::emit_held;
  using Base::opt_;
  using Base::mass_kg_;
  using Base::report_;
  using Base::n_;
  using Base::reserve_;
  using Base::attempt_now_;
  using Base::x_;
  using Base::xpre_;
  using Base::tau_carry_;
  using Base::fits;
  using Base::finish_candidate;
  using Base::kFeedForwardMargin;
  using Base::finish_feedforward;
  using Base::build_bang_bang;
  using Base::build_line;
  using Base::build_min_energy;
  using Base::build_two_impulse;
  using Base::transfer_;
  using Base::nominal_ratio_;
  using Base::full_fit_;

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
      case Objective::MinPropellant:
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


};

}  // namespace sbmpo::spacecraft::detail
