#pragma once
//! @file cw.hpp
//! Closed forms of the linear translational relative motion x' = A x + B a, x = [r; v] (m, m/s,
//! target frame T), B = [0; I], a = a constant (per interval) target-frame acceleration in
//! m/s², for the Clohessy-Wiltshire dynamics (Hcw, hcw.hpp) and free space (FreeSpace). Used by
//! the tests, the benchmarks and (later) the analytic connector.
//!
//!   - forcing_matrix(): Γ(t) = ∫₀ᵗ Φ(t − s) B ds = ∫₀ᵗ Φ(τ) B dτ, so that a constant a over t
//!     gives x(t) = Φ(t) x0 + Γ(t) a (forced_response());
//!   - zoh(): the zero-order-hold discretisation (Ad, Bd) = (Φ(h), Γ(h)) of one step h;
//!   - two_impulse(): the two-impulse transfer of a given duration (Δv1 at the start, Δv2 at the
//!     end), with a Singular status where Φ_rv(T) cannot be inverted;
//!   - controllability_gramian() and min_energy_controls(): the finite-horizon Gramian and the
//!     minimum-energy piecewise-constant acceleration sequence that lands exactly under the ZOH
//!     model.
//!
//! A policy with a closed-form forced response (forcing_matrix(), dynamics/traits.hpp: Hcw and
//! FreeSpace) uses it; any other goes through its transition() and composite Gauss-Legendre
//! quadrature. Everything is fixed-size Eigen,
//! noexcept and allocation-free; sequences are written to buffers the caller owns.
//! Accelerations here are in T; the body thrust that produces a is m R(q)ᵀ a.

#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"

namespace sbmpo::spacecraft::cw {

//! 6x3 matrix from a target-frame acceleration (m/s²) to a translational state.
using ForcingMatrix = Eigen::Matrix<double, 6, 3>;

namespace detail {
//! The 5-point Gauss-Legendre rule on [-1, 1] (exact for polynomials of degree 9).
struct GaussLegendre5 {
  double node[5];
  double weight[5];
  GaussLegendre5() noexcept {
    const double a = std::sqrt(5.0 - 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double b = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double wa = (322.0 + 13.0 * std::sqrt(70.0)) / 900.0;
    const double wb = (322.0 - 13.0 * std::sqrt(70.0)) / 900.0;
    const double n[5] = {-b, -a, 0.0, a, b};
    const double w[5] = {wb, wa, 128.0 / 225.0, wa, wb};
    for (int i = 0; i < 5; ++i) {
      node[i] = n[i];
      weight[i] = w[i];
    }
  }
};
inline const GaussLegendre5& gauss_legendre5() noexcept {
  static const GaussLegendre5 rule;
  return rule;
}
//! ∫₀ᵗ f(τ) dτ by the 5-point rule on `panels` equal panels; f returns a fixed-size matrix.
template <class Mat, class F>
Mat integrate(const F& f, double t_s, int panels) noexcept {
  const GaussLegendre5& gl = gauss_legendre5();
  const int m = panels > 0 ? panels : 1;
  const double h = t_s / m;
  Mat acc = Mat::Zero();
  for (int p = 0; p < m; ++p) {
    const double mid = (p + 0.5) * h;
    for (int i = 0; i < 5; ++i) acc += (0.5 * h * gl.weight[i]) * f(mid + 0.5 * h * gl.node[i]);
  }
  return acc;
}
}  // namespace detail

//! Γ(t) = ∫₀ᵗ Φ(τ) B dτ: the policy's own closed form when it has one (forcing_matrix(),
//! dynamics/traits.hpp: Hcw and FreeSpace), else composite 5-point Gauss-Legendre quadrature of
//! Φ(τ) B over [0, t] (error of order (t/panels)^10 for analytic Φ).
template <class Dynamics>
ForcingMatrix forcing_matrix(const Dynamics& d, double t_s, int panels = 8) noexcept {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");
  if constexpr (kClosedFormTranslation<Dynamics>) {
    (void)panels;
    return d.forcing_matrix(t_s);
  } else {
    return detail::integrate<ForcingMatrix>(
        [&d](double tau) noexcept { return ForcingMatrix(d.transition(tau).template rightCols<3>()); },
        t_s, panels);
  }
}

//! x(t) = Φ(t) x0 + Γ(t) a: the exact response to a target-frame acceleration `a_T_mps2` held
//! for t_s seconds (e.g. body thrust with the attitude held, a = R(q) u / m).
template <class Dynamics>
TranslationState forced_response(const Dynamics& d, const TranslationState& x0,
                                 const Eigen::Vector3d& a_T_mps2, double t_s) noexcept {
  return d.transition(t_s) * x0 + forcing_matrix(d, t_s) * a_T_mps2;
}

// ---- zero-order hold ---------------------------------------------------------------------------

//! x_{k+1} = ad x_k + bd a_k for an acceleration held over each step of h seconds.
struct Zoh {
  TranslationMatrix ad = TranslationMatrix::Identity();  //!< Φ(h)
  ForcingMatrix bd = ForcingMatrix::Zero();              //!< Γ(h)
  double step_s = 0.0;                                   //!< h
  TranslationState propagate(const TranslationState& x, const Eigen::Vector3d& a_T) const noexcept {
    return ad * x + bd * a_T;
  }
};

//! The ZOH discretisation of a step h (closed form for Hcw and FreeSpace, quadrature otherwise).
template <class Dynamics>
Zoh zoh(const Dynamics& d, double h_s) noexcept {
  Zoh z;
  z.ad = d.transition(h_s);
  z.bd = forcing_matrix(d, h_s);
  z.step_s = h_s;
  return z;
}

// ---- two-impulse transfer ----------------------------------------------------------------------

enum class TransferStatus {
  Ok,               //!< Φ_rv(T) invertible: dv1, dv2 are the unique transfer
  Singular,         //!< Φ_rv(T) (numerically) singular: see TwoImpulse
  InvalidDuration,  //!< T not positive and finite, or an invalid policy
};

inline const char* to_string(TransferStatus s) noexcept {
  switch (s) {
    case TransferStatus::Ok: return "ok";
    case TransferStatus::Singular: return "singular";
    case TransferStatus::InvalidDuration: return "invalid_duration";
  }
  return "unknown";
}

//! A two-impulse transfer: an impulse dv1 at t = 0 puts the chaser on the drift arc from r0 that
//! reaches rf at t = T; dv2 at t = T matches vf. Velocities in T, m/s.
struct TwoImpulse {
  TransferStatus status = TransferStatus::InvalidDuration;
  Eigen::Vector3d dv1_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv2_mps = Eigen::Vector3d::Zero();
  double total_mps = 0.0;  //!< |dv1| + |dv2| (L2 norms), m/s
  //! σ_min / σ_max of Φ_rv(T) (the map from the departure velocity to the arrival position).
  double rcond = 0.0;
  //! For policies whose orbit-normal axis z is decoupled (Hcw, FreeSpace): which block of Φ_rv
  //! is singular. HCW: out-of-plane at n T = kπ; in-plane at n T = 2kπ and where
  //! tan(n T / 2) = 3 n T / 8 (n T ≈ 8.84, 15.36, 21.75, ...), from det = (8(1 − c) − 3 θ s) / n².
  bool in_plane_singular = false;
  bool out_of_plane_singular = false;
  //! When Singular: dv1 is the minimum-norm least-squares choice (pseudo-inverse) and this is how
  //! far its drift arc ends from rf, m (0 when rf happens to be reachable, e.g. a coplanar
  //! transfer at n T = π). Ok: the landing error of the solve, ~1e-12 relative.
  double position_residual_m = 0.0;
};

//! The two-impulse transfer of duration T from (r0, v0) to (rf, vf) under the policy's
//! transition(): v0⁺ = Φ_rv⁻¹ (rf − Φ_rr r0), dv1 = v0⁺ − v0, dv2 = vf − (Φ_vr r0 + Φ_vv v0⁺).
//! Singular when σ_min(Φ_rv) < rcond_tol σ_max(Φ_rv).
template <class Dynamics>
TwoImpulse two_impulse(const Dynamics& d, const Eigen::Vector3d& r0_m, const Eigen::Vector3d& v0_mps,
                       const Eigen::Vector3d& rf_m, const Eigen::Vector3d& vf_mps, double T_s,
                       double rcond_tol = 1e-9) noexcept {
  TwoImpulse out;
  if (!(T_s > 0.0) || !std::isfinite(T_s) || d.validate() != nullptr) return out;
  const TranslationMatrix phi = d.transition(T_s);
  const Eigen::Matrix3d prr = phi.topLeftCorner<3, 3>(), prv = phi.topRightCorner<3, 3>();
  const Eigen::Matrix3d pvr = phi.bottomLeftCorner<3, 3>(), pvv = phi.bottomRightCorner<3, 3>();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(prv, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();  // descending
  const double smax = sv[0];
  out.rcond = smax > 0.0 ? sv[2] / smax : 0.0;
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd2(prv.topLeftCorner<2, 2>());
  out.in_plane_singular = !(svd2.singularValues()[1] >= rcond_tol * smax);
  out.out_of_plane_singular = !(std::fabs(prv(2, 2)) >= rcond_tol * smax);
  const Eigen::Vector3d rhs = rf_m - prr * r0_m;
  // Pseudo-inverse solve, dropping singular directions below the tolerance.
  const Eigen::Vector3d ub = svd.matrixU().transpose() * rhs;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    if (sv[i] >= rcond_tol * smax && sv[i] > 0.0) y[i] = ub[i] / sv[i];
  const Eigen::Vector3d v0p = svd.matrixV() * y;
  out.status = out.rcond >= rcond_tol ? TransferStatus::Ok : TransferStatus::Singular;
  out.position_residual_m = (prr * r0_m + prv * v0p - rf_m).norm();
  out.dv1_mps = v0p - v0_mps;
  out.dv2_mps = vf_mps - (pvr * r0_m + pvv * v0p);
  out.total_mps = out.dv1_mps.norm() + out.dv2_mps.norm();
  return out;
}

// ---- controllability Gramian and minimum-energy control ------------------------------------------

//! The finite-horizon controllability Gramian W(T) = ∫₀ᵀ Φ(τ) B Bᵀ Φ(τ)ᵀ dτ (composite
//! Gauss-Legendre, `panels` panels of 5 nodes). Free space: [T³/3 I, T²/2 I; T²/2 I, T I].
//! The minimum of ∫|a|² dt over controls that take x0 to xf in T is dᵀ W⁻¹ d with
//! d = xf − Φ(T) x0.
template <class Dynamics>
TranslationMatrix controllability_gramian(const Dynamics& d, double T_s, int panels = 16) noexcept {
  return detail::integrate<TranslationMatrix>(
      [&d](double tau) noexcept {
        const ForcingMatrix pb = d.transition(tau).template rightCols<3>();
        return TranslationMatrix(pb * pb.transpose());
      },
      T_s, panels);
}

//! The discrete (ZOH) Gramian of N steps: W_N = Σ_{j<N} Ad^j Bd Bdᵀ (Ad^j)ᵀ, so that the state
//! reached by the sequence a_0..a_{N-1} is Ad^N x0 + Σ_k Ad^{N−1−k} Bd a_k.
inline TranslationMatrix discrete_gramian(const Zoh& z, int N) noexcept {
  TranslationMatrix w = TranslationMatrix::Zero();
  TranslationMatrix p = TranslationMatrix::Identity();
  for (int j = 0; j < N; ++j) {
    const ForcingMatrix m = p * z.bd;
    w.noalias() += m * m.transpose();
    p = z.ad * p;
  }
  return w;
}

enum class MinEnergyStatus {
  Ok,                //!< the sequence lands on xf exactly (to rounding) under the ZOH model
  Uncontrollable,    //!< the scaled ZOH Gramian is singular (e.g. N = 1: 3 inputs, 6 states)
  InvalidInput,      //!< T or N out of range, too small a buffer, or an invalid policy
};

struct MinEnergy {
  MinEnergyStatus status = MinEnergyStatus::InvalidInput;
  int segments = 0;            //!< N, each T / N seconds long
  double segment_s = 0.0;      //!< T / N
  double energy_m2ps3 = 0.0;   //!< ∫|a|² dt = (T/N) Σ |a_k|², m²/s³
  double peak_accel_mps2 = 0.0;  //!< max_k |a_k|
  double delta_v_mps = 0.0;    //!< (T/N) Σ |a_k| (L2), m/s
  //! Reciprocal condition of the Gramian after scaling to unit diagonal.
  double rcond = 0.0;
};

//! The minimum-energy sequence of N piecewise-constant target-frame accelerations a_k (m/s²,
//! each held T/N seconds) taking x0 = [r0; v0] to xf exactly under the ZOH model:
//!   a_k = Bdᵀ (Ad^{N−1−k})ᵀ λ,  W_N λ = xf − Ad^N x0,
//! the least-squares (minimum Σ|a_k|²) solution of the N-step reachability equation. W_N is
//! solved after scaling to unit diagonal (its position and velocity entries differ by T²).
//! Writes a_0..a_{N-1} to `accel_T_mps2[0..N)`; `capacity` is the buffer's length.
template <class Dynamics>
MinEnergy min_energy_controls(const Dynamics& d, const TranslationState& x0,
                              const TranslationState& xf, double T_s, int N,
                              Eigen::Vector3d* accel_T_mps2, int capacity,
                              double rcond_tol = 1e-13) noexcept {
  MinEnergy out;
  if (!(T_s > 0.0) || !std::isfinite(T_s) || N < 1 || N > capacity || accel_T_mps2 == nullptr ||
      d.validate() != nullptr)
    return out;
  out.segments = N;
  out.segment_s = T_s / N;
  const Zoh z = zoh(d, out.segment_s);
  // First pass: W_N and Ad^N.
  TranslationMatrix w = TranslationMatrix::Zero();
  TranslationMatrix p = TranslationMatrix::Identity();
  for (int j = 0; j < N; ++j) {
    const ForcingMatrix m = p * z.bd;
    w.noalias() += m * m.transpose();
    p = z.ad * p;
  }
  const TranslationState miss = xf - p * x0;
  TranslationState scale;
  for (int i = 0; i < 6; ++i) scale[i] = w(i, i) > 0.0 ? 1.0 / std::sqrt(w(i, i)) : 0.0;
  const TranslationMatrix ws = scale.asDiagonal() * w * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<TranslationMatrix> eig(ws);
  const double lmax = eig.eigenvalues()[5], lmin = eig.eigenvalues()[0];
  out.rcond = lmax > 0.0 ? lmin / lmax : 0.0;
  if (!(out.rcond >= rcond_tol)) {
    out.status = MinEnergyStatus::Uncontrollable;
    return out;
  }
  // λ = S (S W S)⁻¹ S miss, through the eigen-decomposition of the scaled Gramian.
  const TranslationState sm = scale.cwiseProduct(miss);
  const TranslationState y =
      eig.eigenvectors() *
      (eig.eigenvectors().transpose() * sm).cwiseQuotient(eig.eigenvalues());
  const TranslationState lambda = scale.cwiseProduct(y);
  // Second pass: a_{N-1-j} = (Ad^j Bd)ᵀ λ.
  p.setIdentity();
  double sum2 = 0.0, sum1 = 0.0;
  for (int j = 0; j < N; ++j) {
    const Eigen::Vector3d a = (p * z.bd).transpose() * lambda;
    accel_T_mps2[N - 1 - j] = a;
    const double an = a.norm();
    sum2 += an * an;
    sum1 += an;
    if (an > out.peak_accel_mps2) out.peak_accel_mps2 = an;
    p = z.ad * p;
  }
  out.energy_m2ps3 = out.segment_s * sum2;
  out.delta_v_mps = out.segment_s * sum1;
  out.status = MinEnergyStatus::Ok;
  return out;
}

}  // namespace sbmpo::spacecraft::cw
