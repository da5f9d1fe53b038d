#pragma once
//! @file orbit.hpp
//! Earth-orbit building blocks of the two-body truth (two_body.hpp): the gravity field (point
//! mass plus the J2 zonal term), classical orbit elements to an inertial state, the target's
//! LVLH frame T and its angular velocity, and the rotation-matrix-to-quaternion conversion.
//!
//! Frames. I: Earth-centred inertial (its z axis the Earth's rotation axis, so that J2 is
//! symmetric about it; x toward the node reference direction). T: the target's LVLH frame,
//!   x̂ = r/|r| (radial, away from the Earth), ẑ = h/|h| with h = r × v (orbit normal),
//!   ŷ = ẑ × x̂ (along-track, the direction of motion on a circular orbit),
//! the same axes as hcw.hpp. R_IT = [x̂ ŷ ẑ] maps T components to I components.
//!
//! Constants (facts, as hcw.hpp and problem.hpp use them): mu = 398600.4418 km³/s² and
//! R_E = 6378.137 km (WGS-84 / EGM-96), J2 = 1.08262668e-3 (EGM-96, unnormalised C20 = -J2).
//! Units SI (m, m/s, rad). Everything is fixed-size, noexcept and allocation-free.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"

namespace sbmpo::spacecraft::sim {

inline constexpr double kEarthMu_m3ps2 = Hcw::kEarthMuKm3ps2 * 1e9;   //!< 3.986004418e14 m³/s²
inline constexpr double kEarthRadius_m = Hcw::kEarthRadiusKm * 1e3;   //!< 6 378 137 m
inline constexpr double kEarthJ2 = 1.08262668e-3;                     //!< dimensionless
inline constexpr double kPi = 3.14159265358979323846;

//! The gravity field: point mass, plus J2 when `j2`. acceleration_mps2(r) in I, m/s²:
//!   a = −mu r / |r|³ − (3/2) J2 mu R_E² / |r|⁵ · (x (1 − 5 z²/|r|²), y (1 − 5 z²/|r|²), z (3 − 5 z²/|r|²)),
//! the gradient of U = −mu/|r| · (1 − J2 (R_E/|r|)² P2(z/|r|)), P2(s) = (3 s² − 1)/2.
struct Gravity {
  double mu_m3ps2 = kEarthMu_m3ps2;
  double radius_m = kEarthRadius_m;
  double j2 = 0.0;  //!< 0: point mass; kEarthJ2 for the Earth's oblateness

  Eigen::Vector3d acceleration_mps2(const Eigen::Vector3d& r) const noexcept {
    const double r2 = r.squaredNorm();
    const double rn = std::sqrt(r2);
    const double inv_r3 = 1.0 / (r2 * rn);
    Eigen::Vector3d a = (-mu_m3ps2 * inv_r3) * r;
    if (j2 != 0.0) {
      const double k = -1.5 * j2 * mu_m3ps2 * radius_m * radius_m * inv_r3 / r2;
      const double s = 5.0 * r[2] * r[2] / r2;
      a += k * Eigen::Vector3d(r[0] * (1.0 - s), r[1] * (1.0 - s), r[2] * (3.0 - s));
    }
    return a;
  }
  //! Potential energy per unit mass, J/kg (the U above): energy() of a free body is conserved.
  double potential_Jpkg(const Eigen::Vector3d& r) const noexcept {
    const double rn = r.norm();
    const double s = r[2] / rn;
    const double p2 = 0.5 * (3.0 * s * s - 1.0);
    return -mu_m3ps2 / rn * (1.0 - j2 * (radius_m / rn) * (radius_m / rn) * p2);
  }
};

//! Classical (osculating) orbit elements of the target at the epoch t = 0. The defaults are a
//! circular orbit inclined 51.6 deg (the ISS's) with the node on the I x axis and the target
//! on it; semi_major_axis_m = 0 means "from the scenario's mean motion" (for_mean_motion()).
struct OrbitElements {
  double semi_major_axis_m = 0.0;                   //!< a, m (perigee a (1 − e) > R_E)
  double eccentricity = 0.0;                        //!< e, in [0, 0.9]
  double inclination_rad = 51.6 * kPi / 180.0;      //!< i, [0, pi]
  double raan_rad = 0.0;                            //!< right ascension of the ascending node
  double arg_perigee_rad = 0.0;                     //!< argument of perigee
  double true_anomaly_rad = 0.0;                    //!< the target's true anomaly at t = 0

  //! The semi-major axis whose two-body mean motion is n: a = (mu / n²)^(1/3).
  static double semi_major_axis_for_mean_motion_m(double n_radps, double mu = kEarthMu_m3ps2) noexcept {
    return std::cbrt(mu / (n_radps * n_radps));
  }
  //! nullptr, or the YAML key (under closed_loop.truth) of the first bad element.
  const char* validate(double radius_m = kEarthRadius_m) const noexcept {
    if (!(eccentricity >= 0.0 && eccentricity <= 0.9)) return "closed_loop.truth.eccentricity";
    if (!std::isfinite(semi_major_axis_m) || !(semi_major_axis_m * (1.0 - eccentricity) > radius_m) ||
        semi_major_axis_m > 1e9)
      return "closed_loop.truth.semi_major_axis_m";
    if (!(inclination_rad >= 0.0 && inclination_rad <= kPi)) return "closed_loop.truth.inclination_deg";
    if (!std::isfinite(raan_rad) || std::fabs(raan_rad) > 100.0) return "closed_loop.truth.raan_deg";
    if (!std::isfinite(arg_perigee_rad) || std::fabs(arg_perigee_rad) > 100.0)
      return "closed_loop.truth.arg_perigee_deg";
    if (!std::isfinite(true_anomaly_rad) || std::fabs(true_anomaly_rad) > 100.0)
      return "closed_loop.truth.true_anomaly_deg";
    return nullptr;
  }
};

//! An inertial position and velocity (m, m/s, frame I).
struct InertialState {
  Eigen::Vector3d r_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();
};

//! The state of the elements: in the perifocal frame r = p/(1 + e cos nu) (cos nu, sin nu, 0),
//! v = sqrt(mu/p) (−sin nu, e + cos nu, 0), p = a (1 − e²), turned into I by
//! Rz(RAAN) Rx(i) Rz(argp).
inline InertialState state_from_elements(const OrbitElements& el, double mu = kEarthMu_m3ps2) noexcept {
  const double e = el.eccentricity, nu = el.true_anomaly_rad;
  const double p = el.semi_major_axis_m * (1.0 - e * e);
  const double rn = p / (1.0 + e * std::cos(nu));
  const double vk = std::sqrt(mu / p);
  const Eigen::Vector3d r_pf(rn * std::cos(nu), rn * std::sin(nu), 0.0);
  const Eigen::Vector3d v_pf(-vk * std::sin(nu), vk * (e + std::cos(nu)), 0.0);
  const double cO = std::cos(el.raan_rad), sO = std::sin(el.raan_rad);
  const double ci = std::cos(el.inclination_rad), si = std::sin(el.inclination_rad);
  const double cw = std::cos(el.arg_perigee_rad), sw = std::sin(el.arg_perigee_rad);
  Eigen::Matrix3d q;  // Rz(RAAN) Rx(i) Rz(argp)
  q << cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si,  //
      sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si,  //
      sw * si, cw * si, ci;
  return {q * r_pf, q * v_pf};
}

//! Right ascension of the ascending node (rad, in (−pi, pi]) of the osculating orbit of (r, v):
//! the direction of ẑ_I × h. Undefined (0 returned) for an equatorial orbit.
inline double raan_rad(const InertialState& s) noexcept {
  const Eigen::Vector3d h = s.r_m.cross(s.v_mps);
  return std::atan2(h[0], -h[1]);
}

//! The LVLH frame T of a body at (r, v) whose acceleration is `a` (all in I).
struct LvlhFrame {
  Eigen::Matrix3d r_it = Eigen::Matrix3d::Identity();  //!< columns x̂, ŷ, ẑ in I: v_I = r_it v_T
  //! Angular velocity of T relative to I, in T, rad/s:
  //!   omega = (|r| (a · ẑ) / |h|, 0, |h| / |r|²),
  //! from dx̂/dt = omega × x̂ (x̂ turns in the orbit plane at |h|/|r|²) and dẑ/dt = omega × ẑ
  //! with dh/dt = r × a (a force out of the plane turns the plane about x̂). For two-body motion
  //! a is radial, a · ẑ = 0, and this is (0, 0, |h|/|r|²); on a circular orbit (0, 0, n), the
  //! frame rate c of hcw.hpp.
  Eigen::Vector3d omega_T_radps = Eigen::Vector3d::Zero();
};

inline LvlhFrame lvlh_frame(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Eigen::Vector3d& a) noexcept {
  LvlhFrame f;
  const Eigen::Vector3d h = r.cross(v);
  const double hn = h.norm(), rn = r.norm();
  const Eigen::Vector3d xh = r / rn, zh = h / hn;
  const Eigen::Vector3d yh = zh.cross(xh);
  f.r_it.col(0) = xh;
  f.r_it.col(1) = yh;
  f.r_it.col(2) = zh;
  f.omega_T_radps = Eigen::Vector3d(rn * a.dot(zh) / hn, 0.0, hn / (rn * rn));
  return f;
}

//! The unit quaternion (scalar first, q_w >= 0) of a rotation matrix (Shepperd's method: the
//! largest of the four squared components is taken from the diagonal, the others from the
//! off-diagonal sums and differences, so no component is found as a small difference).
inline Quat quat_from_rotation_matrix(const Eigen::Matrix3d& m) noexcept {
  const double tr = m.trace();
  Quat q;
  if (tr >= m(0, 0) && tr >= m(1, 1) && tr >= m(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + tr));
    q << 0.25 * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s;
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + m(0, 0) - m(1, 1) - m(2, 2)));
    q << (m(2, 1) - m(1, 2)) / s, 0.25 * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s;
  } else if (m(1, 1) >= m(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 - m(0, 0) + m(1, 1) - m(2, 2)));
    q << (m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, 0.25 * s, (m(1, 2) + m(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 - m(0, 0) - m(1, 1) + m(2, 2)));
    q << (m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, 0.25 * s;
  }
  q = quat_normalized(q);
  if (q[0] < 0.0) q = -q;
  return q;
}

}  // namespace sbmpo::spacecraft::sim
