#pragma once
//! @file obstacle_aware_heuristic.hpp
//! A heuristic that knows where the obstacles are: the maximum of a base heuristic (any of
//! heuristics.hpp / directional_time.hpp, obstacle-blind and exact for the vehicle) and the
//! bound that the geometric path length L(x) of obstacle_bound.hpp implies, as Hybrid A* does.
//! A wrapper template: the generic core and the base heuristics are unchanged.
//!
//! From L to the objective's units (s0 = |v|, sg = |v_goal|, A = |u_max|₂ / m):
//!  - time: the chaser flies at least L along its path, and its speed changes no faster than its
//!    acceleration, d|v|/dt <= |dv/dt| <= A (free space). The least time of a 1-D speed profile
//!    s(t) >= 0, |s'| <= A, from s0 to sg over an arc of at least L is min_time_along_path_s():
//!    accelerate to s_p, brake, s_p² = A D + (s0² + sg²)/2, T = (2 s_p - s0 - sg)/A, with
//!    D = max(L, |s0² - sg²| / 2A) (a shorter arc cannot change the speed that much). It is the
//!    same 1-D bound that the free-space heuristic uses along the straight line, with the
//!    obstacle-aware length. Under a rotating frame (HCW) A is widened by the natural
//!    acceleration the chaser can meet within that time (detail::NaturalReach, as the base
//!    heuristics do): with g(t) the time under the bound widened over [0, t], T* >= min(t, g(t))
//!    for every t, and g(t0) at the free-space time t0 is the value used.
//!  - distance (TimeRegularizedHeuristic over a path-length base): the arc flown is at least L,
//!    so h = max(base distance, L) + per_s × max(base time, T(L)): each part bounds its own part
//!    of the cost (arc + per_s × time).
//!  - fuel (TimeRegularizedHeuristic over a delta-v base, cost Δv + w T): a length alone gives no
//!    delta-v bound (the chaser may coast), but with the time price it does. In free space
//!    Δv = ∫|a| dt >= the total variation of |v| >= (s_max - s0) + (s_max - sg), and T >= L / s_max,
//!    so Δv + w T >= min over s_max >= max(s0, sg) of 2 s_max - s0 - sg + w L / s_max:
//!    2 sqrt(2 w L) - s0 - sg when s* = sqrt(w L / 2) >= max(s0, sg), else
//!    2 m - s0 - sg + w L / m with m = max(s0, sg) (min_fuel_time_price_bound()). h is the max of
//!    that and base delta-v + w × max(base time, T(L)). Under a rotating frame the natural
//!    acceleration changes |v| for free, so there only the time part is used (the delta-v part
//!    is left to the base heuristic's drift invariants).
//! Where the field knows nothing (L = 0: no obstacle bound, outside its region), h is the base's.
//!
//! The wrapper's prepare(start) (called by the planner at the start of each plan(), inside its
//! timed part) computes the field if the goal or the region changed: allocation-free.

#include <cmath>
#include <memory>
#include <type_traits>

#include <Eigen/Core>

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_bound.hpp"
#include "sbmpo/spacecraft/guidance/time_regularized.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Least time (s) to fly an arc of at least `length_m` from speed `s0_mps` to `sg_mps` with the
//! speed changing no faster than `accel_mps2` (file comment). 0 if accel is not positive.
inline double min_time_along_path_s(double length_m, double s0_mps, double sg_mps, double accel_mps2) noexcept {
  if (!(accel_mps2 > 0.0) || !(length_m >= 0.0)) return 0.0;
  const double a = accel_mps2;
  const double d = std::fmax(length_m, std::fabs(s0_mps * s0_mps - sg_mps * sg_mps) / (2.0 * a));
  const double sp = std::sqrt(a * d + 0.5 * (s0_mps * s0_mps + sg_mps * sg_mps));
  const double t = (2.0 * sp - s0_mps - sg_mps) / a;
  return t > 0.0 ? t : 0.0;
}

//! Lower bound on Δv + w T (m/s) for an arc of at least `length_m` in free space, from speed s0
//! to sg, with the time price `w_mps2` ((m/s) per s) (file comment).
inline double min_fuel_time_price_bound(double length_m, double s0_mps, double sg_mps, double w_mps2) noexcept {
  const double m = std::fmax(s0_mps, sg_mps);
  if (!(w_mps2 > 0.0) || !(length_m > 0.0)) return std::fabs(s0_mps - sg_mps);
  const double wl = w_mps2 * length_m;
  const double s_star = std::sqrt(0.5 * wl);
  if (s_star >= m) return 2.0 * std::sqrt(2.0 * wl) - s0_mps - sg_mps;
  return 2.0 * m - s0_mps - sg_mps + wl / m;
}

namespace detail::obstacle_aware {
template <class H>
struct time_regularized : std::false_type {};
template <class B, class T>
struct time_regularized<TimeRegularizedHeuristic<B, T>> : std::true_type {};
template <class H>
struct min_fuel : std::false_type {};
template <class D, DeltaVNorm N>
struct min_fuel<BasicMinFuelHeuristic<D, N>> : std::true_type {};
template <class H>
struct base_of {
  using type = void;
};
template <class B, class T>
struct base_of<TimeRegularizedHeuristic<B, T>> {
  using type = B;
};
}  // namespace detail::obstacle_aware

//! max(base heuristic, the obstacle bound in the objective's units) (file comment). `Base` is a
//! minimum-time heuristic (s), or TimeRegularizedHeuristic over a path-length (m) or delta-v
//! (m/s) base. Without a bound (nullptr, or a bound with no field) it is exactly `Base`.
template <class Base, class Dynamics = FreeSpace>
class ObstacleAwareHeuristic {
  using Inner = typename detail::obstacle_aware::base_of<Base>::type;
  static constexpr bool kRegularized = detail::obstacle_aware::time_regularized<Base>::value;
  static constexpr bool kFuel = kRegularized && detail::obstacle_aware::min_fuel<Inner>::value;

 public:
  using BaseType = Base;

  ObstacleAwareHeuristic() = default;
  ObstacleAwareHeuristic(Base base, std::shared_ptr<ObstacleBound> bound, const SpacecraftParams& p,
                         const GoalRegion& goal, const Dynamics& dynamics = Dynamics{}) noexcept
      : base_(std::move(base)), bound_(std::move(bound)), dynamics_(dynamics), reach_(dynamics) {
    accel_mps2_ = p.max_thrust_N.norm() / p.mass_kg;
    goal_speed_mps_ = goal.velocity_mps.norm();
  }

  //! Heuristic interface, in the base's units.
  double operator()(const State& x) const noexcept {
    if (!bound_ || !bound_->ready()) return base_(x);
    const double L = bound_->path_length_m(x.segment<3>(kPos));
    if (!(L > 0.0)) return base_(x);
    const double s0 = x.segment<3>(kVel).norm();
    if constexpr (!kRegularized) {
      return std::fmax(base_(x), time_s(x, L, s0));
    } else {
      const double b = base_.base(x);
      const double per_s = base_.per_s;
      if constexpr (kFuel) {
        const double t = per_s > 0.0 ? std::fmax(base_.time(x), time_s(x, L, s0)) : 0.0;
        const double h = b + per_s * t;
        if constexpr (Dynamics::kRotatingFrame) {
          return h;
        } else {
          return std::fmax(h, min_fuel_time_price_bound(L, s0, goal_speed_mps_, per_s));
        }
      } else {
        const double d = std::fmax(b, L);
        return per_s > 0.0 ? d + per_s * std::fmax(base_.time(x), time_s(x, L, s0)) : d;
      }
    }
  }

  //! Called by the planner before each plan (concepts.hpp): the field for this start.
  void prepare(const State& start) noexcept {
    if (bound_) bound_->prepare(start.segment<3>(kPos));
  }
  //! A new goal (no allocation): the goal speed here, the field's goal (computed again at the
  //! next prepare()). The base heuristic is replaced through base().
  void set_goal_region(const GoalRegion& goal) noexcept {
    goal_speed_mps_ = goal.velocity_mps.norm();
    if (bound_) bound_->set_goal(goal.position_m);
  }

  Base& base() noexcept { return base_; }
  const Base& base() const noexcept { return base_; }
  const std::shared_ptr<ObstacleBound>& bound() const noexcept { return bound_; }

  //! The time bound from a path length (s), widened under a rotating frame (file comment).
  double time_s(const State& x, double L, double s0) const noexcept {
    const double t0 = min_time_along_path_s(L, s0, goal_speed_mps_, accel_mps2_);
    if constexpr (!Dynamics::kRotatingFrame) {
      return t0;
    } else {
      if (!reach_.valid) return 0.0;
      double range, speed;
      reach_.over_time(x.segment<3>(kPos).norm(), s0, accel_mps2_, t0, range, speed);
      const double a = accel_mps2_ + dynamics_.natural_acceleration_bound_mps2(range, speed);
      return min_time_along_path_s(L, s0, goal_speed_mps_, a);
    }
  }

 private:
  Base base_{};
  std::shared_ptr<ObstacleBound> bound_;
  Dynamics dynamics_{};
  detail::NaturalReach reach_{};
  double accel_mps2_ = 0.0;
  double goal_speed_mps_ = 0.0;
};

}  // namespace sbmpo::spacecraft
