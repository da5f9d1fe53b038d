#pragma once
//! @file min_fuel_heuristic.hpp
//! The minimum-fuel (delta-v) estimate (heuristics.hpp lists every heuristic).

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sbmpo/spacecraft/dynamics/dynamics.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Delta-v lower bound (m/s) for the minimum-fuel objective, DeltaVL2Cost (`Norm` = L2) or
//! DeltaVL1Cost (`Norm` = L1): the policy's delta_v_lower_bound_mps() (dynamics/traits.hpp),
//! an admissible bound on the delta-v of any transfer to the goal, whatever its duration.
//!
//! Free space: |v_goal − v|. The velocity changes only by thrust, v' = R(q)u/m, so
//! ∫|u|₂/m dt >= |∫R(q)u/m dt| = |v_goal − v| (admissible and consistent for L2). For L1,
//! |u|₁ >= |u|₂ for every u, so the same number bounds the L1 cost. It is also the tight bound
//! for L1: the reaction wheels turn the body for free, so the optimal L1 manoeuvre slews first
//! and burns along a single body axis, where |u|₁ = |u|₂. (A bound that used |R(q)ᵀ Δv|₁ at the
//! current attitude would overestimate, by up to √3.)
//!
//! Hcw: the natural motion changes v for free (a chaser on a 2:1 relative ellipse passes its
//! along-track tips at half its radial-crossing speed), and with no bound on the flight time
//! |v_goal − v| is not admissible (by an unbounded ratio, on long drifts). Hcw's bound rests on
//! the three drift invariants that free drift keeps constant and thrust changes at a bounded
//! rate (Hcw::delta_v_lower_bound_mps()); admissible and consistent for any flight time.
template <class Dynamics = FreeSpace, DeltaVNorm Norm = DeltaVNorm::L2>
class BasicMinFuelHeuristic {
  static_assert(check_dynamics<Dynamics>::value, "Dynamics interface check (dynamics.hpp)");
  static_assert(require_delta_v_lower_bound<Dynamics>::value, "delta-v lower bound (traits.hpp)");

 public:
  using DynamicsType = Dynamics;
  static constexpr DeltaVNorm kNorm = Norm;

  BasicMinFuelHeuristic() : BasicMinFuelHeuristic(GoalRegion{}.state()) {}
  explicit BasicMinFuelHeuristic(const State& goal, const Dynamics& dynamics = Dynamics{}) noexcept
      : goal_(goal.template head<6>()), dynamics_(dynamics) {}
  explicit BasicMinFuelHeuristic(const GoalRegion& goal, const Dynamics& dynamics = Dynamics{}) noexcept
      : BasicMinFuelHeuristic(goal.state(), dynamics) {}

  //! Heuristic interface, m/s.
  double operator()(const State& x) const noexcept {
    return dynamics_.delta_v_lower_bound_mps(x.template head<6>(), goal_);
  }

  const Dynamics& dynamics() const noexcept { return dynamics_; }

 private:
  TranslationState goal_;
  Dynamics dynamics_;
};

//! Free-space minimum-fuel heuristics, one per fuel cost (the same value: see above).
using MinFuelL2Heuristic = BasicMinFuelHeuristic<FreeSpace, DeltaVNorm::L2>;
using MinFuelL1Heuristic = BasicMinFuelHeuristic<FreeSpace, DeltaVNorm::L1>;

}  // namespace sbmpo::spacecraft
