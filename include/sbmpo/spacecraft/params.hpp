#pragma once
//! @file params.hpp
//! Physical parameters of the chaser spacecraft. The defaults are Table 2 of Francis et al.
//! (AIAA GNC 2013): a 1 m cube of 100 kg, J = diag(16.67, 16.67, 16.67) kg m², six thrusters
//! giving ±1 N along each body axis and three reaction wheels giving ±0.055 N m.
//!
//! The thrust and torque limits are boxes in the body frame: |u_i| <= max_thrust_N[i] and
//! |tau_i| <= max_torque_Nm[i]. The model does not clip controls; the sampler keeps them inside
//! these boxes, and the heuristics derive their acceleration bounds from them.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace sbmpo::spacecraft {

struct SpacecraftParams {
  double mass_kg = 100.0;  //!< chaser mass, kg (constant: propellant use is not modelled)
  //! Inertia about the centre of mass in body axes, kg m². Full 3x3: symmetric positive definite.
  Eigen::Matrix3d inertia_kgm2 = Eigen::Vector3d(16.67, 16.67, 16.67).asDiagonal();
  Eigen::Vector3d size_m{1.0, 1.0, 1.0};           //!< box edge lengths along body x, y, z, m
  Eigen::Vector3d max_thrust_N{1.0, 1.0, 1.0};     //!< thrust bound per body axis, N
  Eigen::Vector3d max_torque_Nm{0.055, 0.055, 0.055};  //!< torque bound per body axis, N m

  //! nullptr when every field is usable, otherwise the name of the first bad field. The inertia
  //! must be finite, symmetric (to 1e-9 relative) and positive definite, and its principal
  //! moments must satisfy the triangle inequality of a physical rigid body (to 1e-9 relative).
  const char* validate() const noexcept {
    if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) return "mass_kg";
    if (!inertia_kgm2.allFinite()) return "inertia_kgm2";
    const double scale = inertia_kgm2.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return "inertia_kgm2";
    if ((inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
      return "inertia_kgm2";
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia_kgm2, Eigen::EigenvaluesOnly);
    if (eig.info() != Eigen::Success) return "inertia_kgm2";  // the decomposition did not converge
    const Eigen::Vector3d l = eig.eigenvalues();  // ascending
    if (!l.allFinite()) return "inertia_kgm2";
    if (!(l[0] > 0.0)) return "inertia_kgm2";
    if (l[2] > (l[0] + l[1]) * (1.0 + 1e-9)) return "inertia_kgm2";
    for (int i = 0; i < 3; ++i) {
      if (!(size_m[i] > 0.0) || !std::isfinite(size_m[i])) return "size_m";
      if (!(max_thrust_N[i] > 0.0) || !std::isfinite(max_thrust_N[i])) return "max_thrust_N";
      if (!(max_torque_Nm[i] > 0.0) || !std::isfinite(max_torque_Nm[i])) return "max_torque_Nm";
    }
    return nullptr;
  }
};

}  // namespace sbmpo::spacecraft
