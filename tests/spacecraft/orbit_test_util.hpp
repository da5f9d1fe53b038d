// Shared by the orbit tests (test_cw_closed_form.cpp, test_orbit_closed_forms.cpp): Hcw under
// another type name, with the members dynamics.hpp requires and none of the optional ones of
// dynamics/traits.hpp, so the generic (quadrature, non-closed-form) paths can be checked
// against Hcw's closed forms.
#pragma once

#include <Eigen/Core>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"

namespace otu {

struct WrappedHcw {
  static constexpr const char* kName = "wrapped_hcw";
  static constexpr bool kRotatingFrame = true;
  sbmpo::spacecraft::Hcw h;
  const char* validate() const noexcept { return h.validate(); }
  Eigen::Vector3d frame_rate_T_radps() const noexcept { return h.frame_rate_T_radps(); }
  Eigen::Vector3d natural_acceleration_mps2(const Eigen::Vector3d& r,
                                            const Eigen::Vector3d& v) const noexcept {
    return h.natural_acceleration_mps2(r, v);
  }
  Eigen::Vector3d natural_torque_Nm(const Eigen::Vector3d& r, const Eigen::Vector4d& q,
                                    const Eigen::Matrix3d& j) const noexcept {
    return h.natural_torque_Nm(r, q, j);
  }
  sbmpo::spacecraft::TranslationMatrix transition(double t) const noexcept { return h.transition(t); }
  double natural_acceleration_bound_mps2(double r, double v) const noexcept {
    return h.natural_acceleration_bound_mps2(r, v);
  }
};
static_assert(sbmpo::spacecraft::check_dynamics<WrappedHcw>::value, "WrappedHcw is a policy");

}  // namespace otu
