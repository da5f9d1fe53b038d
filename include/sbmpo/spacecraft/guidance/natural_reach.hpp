#pragma once
//! @file natural_reach.hpp
//! What a dynamics policy's natural acceleration can do to a chaser on its way to the goal: the
//! reachable range and speed that the rotating-frame widening of the heuristics uses
//! (min_time_heuristic.hpp, min_distance_heuristic.hpp, directional_time.hpp).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace sbmpo::spacecraft {

namespace detail {

//! What a dynamics policy's natural acceleration can do to a chaser on its way to the goal,
//! for the rotating-frame widening of the heuristics. Read once, at construction, from the
//! policy's members: b = a_nat(0, 0), K_r e_i = a_nat(e_i, 0) − b, K_v e_i = a_nat(0, e_i) − b.
//!
//! With ρ = |r|, σ = |v| and a chaser whose thrust acceleration is at most a:
//!   ρ' <= σ,   σ' = v̂·(a_thrust + b + K_r r + K_v v) <= a + |b| + ‖K_r‖ ρ + μ σ,
//! with μ the largest eigenvalue of the symmetric part of K_v. `valid` requires the policy to be
//! affine (checked at one off-axis point) and μ = 0, which holds for FreeSpace and Hcw: the HCW
//! velocity term is the Coriolis term −2c × v, skew, so it turns v without changing |v|. Then
//! (comparison lemma for this cooperative system) ρ and σ stay below the solution of
//! ρ'' = c0 + k² ρ, c0 = a + |b|, k² = ‖K_r‖:
//!   ρ(t) <= ρ0 + σ0 sinh(kt)/k + (c0 + k² ρ0) (cosh kt − 1)/k²
//!   σ(t) <= σ0 cosh(kt) + (c0 + k² ρ0) sinh(kt)/k
//! (t² / 2 and t for k = 0), both non-decreasing in t. Along a path of length L (time-free) the
//! energy form gives σ² <= σ0² + 2 L (c0 + k² (ρ0 + L)) and ρ <= ρ0 + L. A policy that is not
//! affine, or whose velocity term does work, gets valid = false and the heuristics fall back to
//! bounds that do not use the dynamics (documented on each).
struct NaturalReach {
  bool valid = false;
  double b_mps2 = 0.0;  //!< |a_nat(0, 0)|
  double k2_ps2 = 0.0;  //!< ‖K_r‖ (spectral norm), 1/s²

  NaturalReach() = default;
  template <class Dynamics>
  explicit NaturalReach(const Dynamics& d) noexcept {
    const Eigen::Vector3d z = Eigen::Vector3d::Zero();
    const Eigen::Vector3d b = d.natural_acceleration_mps2(z, z);
    Eigen::Matrix3d kr, kv;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
      kr.col(i) = d.natural_acceleration_mps2(e, z) - b;
      kv.col(i) = d.natural_acceleration_mps2(z, e) - b;
    }
    const Eigen::Vector3d rt(0.37, -1.21, 0.83), vt(-0.52, 0.44, 1.17);
    const Eigen::Vector3d lin = b + kr * rt + kv * vt;
    const double scale = b.norm() + (kr * rt).norm() + (kv * vt).norm();
    const bool affine = (d.natural_acceleration_mps2(rt, vt) - lin).norm() <= 1e-9 * scale + 1e-300;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> sym(0.5 * (kv + kv.transpose()),
                                                             Eigen::EigenvaluesOnly);
    const double mu = sym.eigenvalues()[2];
    const bool workless = mu <= 1e-12 * (kv.norm() + 1e-300);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rr(kr.transpose() * kr,
                                                            Eigen::EigenvaluesOnly);
    b_mps2 = b.norm();
    k2_ps2 = std::sqrt(std::fmax(0.0, rr.eigenvalues()[2]));
    valid = affine && workless && b.allFinite() && kr.allFinite() && kv.allFinite();
  }

  //! Bounds on |r| and |v| (m, m/s) over [0, t_s] from (ρ0, σ0) with thrust acceleration <= a.
  void over_time(double rho0_m, double sigma0_mps, double a_mps2, double t_s, double& range_m,
                 double& speed_mps) const noexcept {
    const double c0 = a_mps2 + b_mps2;
    const double k = std::sqrt(k2_ps2);
    const double kt = k * t_s;
    if (!(kt > 1e-8)) {  // series limit (relative error below 1e-16)
      range_m = rho0_m + sigma0_mps * t_s + 0.5 * (c0 + k2_ps2 * rho0_m) * t_s * t_s;
      speed_mps = sigma0_mps + (c0 + k2_ps2 * rho0_m) * t_s;
      return;
    }
    const double sh = std::sinh(kt), hs = std::sinh(0.5 * kt);
    const double f = c0 + k2_ps2 * rho0_m;
    range_m = rho0_m + sigma0_mps * sh / k + f * 2.0 * hs * hs / k2_ps2;
    speed_mps = sigma0_mps * std::cosh(kt) + f * sh / k;
  }

  //! Bounds on |r| and |v| along any path of length <= L_m from (ρ0, σ0).
  void over_length(double rho0_m, double sigma0_mps, double a_mps2, double L_m, double& range_m,
                   double& speed_mps) const noexcept {
    range_m = rho0_m + L_m;
    const double c = a_mps2 + b_mps2 + k2_ps2 * range_m;
    speed_mps = std::sqrt(sigma0_mps * sigma0_mps + 2.0 * c * L_m);
  }
};

}  // namespace detail

}  // namespace sbmpo::spacecraft
