#pragma once
//! @file free_space.hpp
//! The paper's dynamics (eq. 2 of Francis et al.): the target frame T is inertial, so nothing
//! acts on the chaser but its own thrust and torque. Meets the policy interface of dynamics.hpp.

#include <Eigen/Core>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"

namespace sbmpo::spacecraft {

struct FreeSpace {
  static constexpr const char* kName = "free_space";
  static constexpr bool kRotatingFrame = false;

  const char* validate() const noexcept { return nullptr; }
  Eigen::Vector3d frame_rate_T_radps() const noexcept { return Eigen::Vector3d::Zero(); }
  Eigen::Vector3d natural_acceleration_mps2(const Eigen::Vector3d&,
                                            const Eigen::Vector3d&) const noexcept {
    return Eigen::Vector3d::Zero();
  }
  Eigen::Vector3d natural_torque_Nm(const Eigen::Vector3d&, const Eigen::Vector4d&,
                                    const Eigen::Matrix3d&) const noexcept {
    return Eigen::Vector3d::Zero();
  }
  //! Straight-line drift: r(t) = r + t v, v(t) = v.
  TranslationMatrix transition(double t_s) const noexcept {
    TranslationMatrix phi = TranslationMatrix::Identity();
    phi.topRightCorner<3, 3>().diagonal().setConstant(t_s);
    return phi;
  }
  double natural_acceleration_bound_mps2(double, double) const noexcept { return 0.0; }

  // ---- optional members read by the guidance (dynamics/traits.hpp) ----------------------------

  //! Γ(t) = [t²/2 I; t I]: a constant acceleration a over t adds (a t²/2, a t) exactly.
  Eigen::Matrix<double, 6, 3> forcing_matrix(double t_s) const noexcept {
    Eigen::Matrix<double, 6, 3> g = Eigen::Matrix<double, 6, 3>::Zero();
    g.topRows<3>().diagonal().setConstant(0.5 * t_s * t_s);
    g.bottomRows<3>().diagonal().setConstant(t_s);
    return g;
  }
  double natural_torque_bound_Nm(double) const noexcept { return 0.0; }
  //! |v_goal − v|: only thrust changes v, so ∫|u|/m dt >= |∫ R(q) u / m dt| = |Δv|.
  double delta_v_lower_bound_mps(const TranslationState& x,
                                 const TranslationState& x_goal) const noexcept {
    const Eigen::Vector3d v = x.tail<3>(), vg = x_goal.tail<3>();
    return (vg - v).norm();
  }
};

static_assert(check_dynamics<FreeSpace>::value, "FreeSpace meets the dynamics interface");

}  // namespace sbmpo::spacecraft
