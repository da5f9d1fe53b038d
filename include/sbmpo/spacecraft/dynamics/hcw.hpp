#pragma once
//! @file hcw.hpp
//! Hill-Clohessy-Wiltshire relative motion (Hill 1878; Clohessy & Wiltshire, J. Aerospace Sci.
//! 27(9), 1960): the chaser near a target on a circular orbit of mean motion n. Meets the policy
//! interface of dynamics.hpp; the paper (Francis et al.) flies in free space, this is the
//! orbital case its future-work section points to.
//!
//! The target frame T is the target's LVLH (Hill) frame:
//!   x radial, away from the Earth;  y along-track (the direction of the orbital velocity);
//!   z orbit normal (x × y, along the orbital angular momentum).
//! T turns about its z axis at the constant rate n, so c = frame_rate_T_radps() = (0, 0, n).
//! Linearised about the target (|r| << orbit radius), the unforced motion relative to T is
//!
//!   ẍ =  3n² x + 2n ẏ        (HCW 1)
//!   ÿ = −2n ẋ                (HCW 2)
//!   z̈ = −n² z                (HCW 3)
//!
//! natural_acceleration_mps2() returns these right-hand sides; the thrust R(q)u/m is added by
//! the model (model.hpp). They are the sum of the Coriolis term −2c × v = (2nẏ, −2nẋ, 0), the
//! centrifugal term −c × (c × r) = n²(x, y, 0) and the tidal (gravity-difference) term
//! n²(2x, −y, −z); the Coriolis term is perpendicular to v and does no work.
//!
//! The closed-form state-transition matrix (transition(), derived below) and the forced and
//! discrete forms built on it are in cw.hpp.

#include <cmath>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/limits.hpp"

namespace sbmpo::spacecraft {

namespace detail::cw_series {
// Functions of theta = n t whose direct forms cancel for small theta. Below |theta| = 0.5 they
// are summed from their Taylor series (8 terms: the series alternate, and the first omitted term
// is below 1e-20 of the value); above it the direct forms lose at most ~5e-15 relative.

//! 1 − cos(theta), without cancellation: 2 sin²(theta / 2).
inline double one_minus_cos(double th) noexcept {
  const double s = std::sin(0.5 * th);
  return 2.0 * s * s;
}
//! theta − sin(theta) = theta³ Σ_k (−theta²)^k / (2k + 3)!.
inline double theta_minus_sin(double th) noexcept {
  if (std::fabs(th) >= 0.5) return th - std::sin(th);
  const double t2 = th * th;
  double term = th * t2 / 6.0, sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    sum += term;
    term *= -t2 / ((2.0 * k + 4.0) * (2.0 * k + 5.0));
  }
  return sum;
}
//! theta²/2 − (1 − cos(theta)) = theta⁴ Σ_k (−theta²)^k / (2k + 4)!.
inline double half_theta2_minus_one_minus_cos(double th) noexcept {
  const double t2 = th * th;
  if (std::fabs(th) >= 0.5) return 0.5 * t2 - one_minus_cos(th);
  double term = t2 * t2 / 24.0, sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    sum += term;
    term *= -t2 / ((2.0 * k + 5.0) * (2.0 * k + 6.0));
  }
  return sum;
}
}  // namespace detail::cw_series

//! The Hill-Clohessy-Wiltshire dynamics policy (file comment).
struct Hcw {
  static constexpr const char* kName = "hcw";
  static constexpr bool kRotatingFrame = true;

  //! Earth's gravitational parameter (km³/s²) and equatorial radius (km), WGS-84 / EGM-96; the
  //! same values as problem.hpp (tests/spacecraft/test_hcw_model.cpp checks that they agree).
  //! They are repeated here so that this header does not depend on the problem value type.
  static constexpr double kEarthMuKm3ps2 = 398600.4418;
  static constexpr double kEarthRadiusKm = 6378.137;

  double mean_motion_radps = 0.0;  //!< n, the target's orbital rate, rad/s (0 < n <= 0.01)
  //! Apply the gravity-gradient torque in natural_torque_Nm() (off by default: it is below
  //! 1e-5 N m for the paper's 1 m cube in low orbit, and zero for its isotropic inertia).
  bool gravity_gradient = false;

  Hcw() = default;
  explicit Hcw(double mean_motion_radps_in, bool gravity_gradient_in = false) noexcept
      : mean_motion_radps(mean_motion_radps_in), gravity_gradient(gravity_gradient_in) {}

  //! The policy for a circular orbit `altitude_km` above the equatorial radius:
  //! n = sqrt(mu / a³), a = R_E + altitude (400 km: n = 1.1314e-3 rad/s, a 92.6 min orbit).
  static Hcw for_altitude_km(double altitude_km, bool gravity_gradient_in = false) noexcept {
    const double a_km = kEarthRadiusKm + altitude_km;
    return Hcw(std::sqrt(kEarthMuKm3ps2 / (a_km * a_km * a_km)), gravity_gradient_in);
  }

  //! nullptr, or "mean_motion_rad_s" unless 1e-6 <= n <= 0.01 rad/s (limits::mean_motion_ok;
  //! the same rule as DynamicsChoice::validate()).
  const char* validate() const noexcept {
    const double n = mean_motion_radps;
    if (!limits::mean_motion_ok(n)) return "mean_motion_rad_s";
    return nullptr;
  }

  //! c = (0, 0, n) rad/s: T turns about its own z axis (the orbit normal).
  Eigen::Vector3d frame_rate_T_radps() const noexcept {
    return Eigen::Vector3d(0.0, 0.0, mean_motion_radps);
  }

  //! (HCW 1-3): (3n² x + 2n ẏ, −2n ẋ, −n² z), m/s², target frame.
  Eigen::Vector3d natural_acceleration_mps2(const Eigen::Vector3d& r_T,
                                            const Eigen::Vector3d& v_T) const noexcept {
    const double n = mean_motion_radps, n2 = n * n;
    return Eigen::Vector3d(3.0 * n2 * r_T[0] + 2.0 * n * v_T[1], -2.0 * n * v_T[0],
                           -n2 * r_T[2]);
  }

  //! Gravity-gradient torque, body axes, N m (zero unless `gravity_gradient`):
  //!   tau = 3 n² r̂_B × (J r̂_B),  r̂_B = R(q)ᵀ e_x,
  //! with r̂ the unit vector from the Earth's centre to the chaser, which is the target's
  //! radial axis e_x to within |r| / (orbit radius) (the same linearisation as HCW 1-3), and
  //! mu / a³ = n². `inertia_kgm2` is J about the centre of mass in body axes.
  Eigen::Vector3d natural_torque_Nm(const Eigen::Vector3d&, const Eigen::Vector4d& q,
                                    const Eigen::Matrix3d& inertia_kgm2) const noexcept {
    if (!gravity_gradient) return Eigen::Vector3d::Zero();
    // R(q)ᵀ e_x is the first row of R(q).
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const Eigen::Vector3d rb(1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z),
                             2.0 * (x * z + w * y));
    const double k = 3.0 * mean_motion_radps * mean_motion_radps;
    return k * rb.cross(inertia_kgm2 * rb);
  }

  //! The Clohessy-Wiltshire state-transition matrix Φ(t) on [r; v] (exact for HCW 1-3). With
  //! θ = n t, s = sin θ, c = cos θ, derived by integrating HCW 2 once (ẏ = −2n x + ẏ0 + 2n x0),
  //! which turns HCW 1 into the oscillator ẍ = −n² x + 2n(ẏ0 + 2n x0):
  //!   x(t) = (4 − 3c) x0 + (s/n) ẋ0 + (2/n)(1 − c) ẏ0
  //!   y(t) = 6(s − θ) x0 + y0 − (2/n)(1 − c) ẋ0 + (4s − 3θ)/n ẏ0
  //!   z(t) = c z0 + (s/n) ż0
  //!   ẋ(t) = 3n s x0 + c ẋ0 + 2s ẏ0
  //!   ẏ(t) = −6n(1 − c) x0 − 2s ẋ0 + (4c − 3) ẏ0
  //!   ż(t) = −n s z0 + c ż0
  //! The secular terms 6(s − θ) and −3θ/n are the along-track drift of a chaser on a lower or
  //! higher orbit. 1 − c and θ − s are evaluated without cancellation (detail::cw_series).
  TranslationMatrix transition(double t_s) const noexcept {
    const double n = mean_motion_radps;
    const double th = n * t_s;
    const double s = std::sin(th), c = std::cos(th);
    const double omc = detail::cw_series::one_minus_cos(th);
    const double tms = detail::cw_series::theta_minus_sin(th);
    const double inv_n = 1.0 / n;
    TranslationMatrix p = TranslationMatrix::Zero();
    // x
    p(0, 0) = 1.0 + 3.0 * omc;  // 4 − 3c
    p(0, 3) = s * inv_n;
    p(0, 4) = 2.0 * omc * inv_n;
    // y
    p(1, 0) = -6.0 * tms;  // 6(s − θ)
    p(1, 1) = 1.0;
    p(1, 3) = -2.0 * omc * inv_n;
    p(1, 4) = (4.0 * s - 3.0 * th) * inv_n;
    // z
    p(2, 2) = c;
    p(2, 5) = s * inv_n;
    // ẋ
    p(3, 0) = 3.0 * n * s;
    p(3, 3) = c;
    p(3, 4) = 2.0 * s;
    // ẏ
    p(4, 0) = -6.0 * n * omc;
    p(4, 3) = -2.0 * s;
    p(4, 4) = 1.0 - 4.0 * omc;  // 4c − 3
    // ż
    p(5, 2) = -n * s;
    p(5, 5) = c;
    return p;
  }

  //! Upper bound on |natural_acceleration_mps2(r, v)| for |r| <= range_m, |v| <= speed_mps:
  //! 3n² range + 2n speed, m/s². It is the triangle inequality on the tidal-plus-centrifugal
  //! part diag(3n², 0, −n²) r (spectral norm 3n²) and the Coriolis part (norm 2n |v_xy|), and
  //! it is attained (r along x, v along y), so it is the least such bound.
  double natural_acceleration_bound_mps2(double range_m, double speed_mps) const noexcept {
    const double n = mean_motion_radps;
    return 3.0 * n * n * std::fabs(range_m) + 2.0 * n * std::fabs(speed_mps);
  }

  // ---- optional members read by the guidance (dynamics/traits.hpp) ----------------------------

  //! Γ(t), the integral of the velocity columns of Φ from 0 to t: x(t) = Φ(t) x0 + Γ(t) a for
  //! a constant target-frame acceleration a (exact). With θ = n t, s = sin θ, c = cos θ
  //! (columns a_x, a_y, a_z):
  //!   x : (1 − c)/n²,         2(θ − s)/n²,                 0
  //!   y : −2(θ − s)/n²,       (4(1 − c) − 3θ²/2)/n²,       0
  //!   z : 0,                  0,                           (1 − c)/n²
  //!   ẋ : s/n,                2(1 − c)/n,                  0
  //!   ẏ : −2(1 − c)/n,        (4s − 3θ)/n,                 0
  //!   ż : 0,                  0,                           s/n
  //! 4(1 − c) − 3θ²/2 is evaluated as θ²/2 − 4(θ²/2 − (1 − c)) to keep its digits for small θ.
  Eigen::Matrix<double, 6, 3> forcing_matrix(double t_s) const noexcept {
    const double n = mean_motion_radps;
    const double th = n * t_s;
    const double s = std::sin(th);
    const double omc = detail::cw_series::one_minus_cos(th);
    const double tms = detail::cw_series::theta_minus_sin(th);
    const double hc = detail::cw_series::half_theta2_minus_one_minus_cos(th);
    const double in = 1.0 / n, in2 = in * in;
    Eigen::Matrix<double, 6, 3> g = Eigen::Matrix<double, 6, 3>::Zero();
    g(0, 0) = omc * in2;
    g(0, 1) = 2.0 * tms * in2;
    g(1, 0) = -2.0 * tms * in2;
    g(1, 1) = (0.5 * th * th - 4.0 * hc) * in2;
    g(2, 2) = omc * in2;
    g(3, 0) = s * in;
    g(3, 1) = 2.0 * omc * in;
    g(4, 0) = -2.0 * omc * in;
    g(4, 1) = (4.0 * s - 3.0 * th) * in;
    g(5, 2) = s * in;
    return g;
  }

  //! Bound on the gravity-gradient torque, N m: |3n² r̂ × J r̂| <= 3n² (λmax − λmin)/2 (the
  //! cross product only sees J − ((λmax + λmin)/2) I); 0 when `gravity_gradient` is off.
  double natural_torque_bound_Nm(double inertia_spread_kgm2) const noexcept {
    const double n = mean_motion_radps;
    return gravity_gradient ? 1.5 * n * n * std::fabs(inertia_spread_kgm2) : 0.0;
  }

  //! An admissible delta-v lower bound (m/s) for any transfer from x to x_goal, whatever its
  //! duration. Free drift keeps three quantities constant that thrust changes at a bounded rate
  //! (from HCW 1-3, a = the thrust acceleration in T):
  //!   x_c = 4x + 2ẏ/n          (radial offset of the drift centre)  x_c' = (2/n) a_y
  //!   p   = (3x + 2ẏ/n, ẋ/n)   (in-plane ellipse, turns at n)    |p|' <= (2/n) |a_xy|
  //!   A_z = sqrt(n² z² + ż²)  (out-of-plane amplitude × n)      A_z' <= |a_z|
  //! so the in-plane and out-of-plane delta-v are at least D_xy = (n/2) max(|Δx_c|, |Δ|p||) and
  //! D_z = |ΔA_z|, and by Minkowski's inequality the total is at least sqrt(D_xy² + D_z²).
  //! As n -> 0 it tends to sqrt(ẋ²/4 + ẏ² + ż²), below the free-space |Δv| (the price of
  //! allowing arbitrarily long drifts).
  double delta_v_lower_bound_mps(const TranslationState& x,
                                 const TranslationState& x_goal) const noexcept {
    double xc, p, az, gxc, gp, gaz;
    drift_invariants(x, xc, p, az);
    drift_invariants(x_goal, gxc, gp, gaz);
    const double dxy = 0.5 * mean_motion_radps * std::fmax(std::fabs(gxc - xc), std::fabs(gp - p));
    const double dz = gaz - az;
    return std::sqrt(dxy * dxy + dz * dz);
  }
  //! The drift invariants of delta_v_lower_bound_mps(): x_c (m), |p| (m), A_z (m/s).
  void drift_invariants(const TranslationState& x, double& xc, double& p, double& az) const noexcept {
    const double n = mean_motion_radps;
    const double rx = x[0], rz = x[2];
    const double vx = x[3], vy = x[4], vz = x[5];
    xc = 4.0 * rx + 2.0 * vy / n;
    const double p1 = 3.0 * rx + 2.0 * vy / n, p2 = vx / n;
    p = std::sqrt(p1 * p1 + p2 * p2);
    az = std::sqrt(n * n * rz * rz + vz * vz);
  }
};

static_assert(check_dynamics<Hcw>::value, "Hcw meets the dynamics interface");

}  // namespace sbmpo::spacecraft
