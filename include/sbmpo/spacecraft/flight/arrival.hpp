#pragma once
//! @file arrival.hpp
//! Where a docking flight ends: the docking port's capture envelope (approach_capture.hpp) when
//! the problem has one, else the goal region. Arriving there is contact with the docking
//! mechanism, which takes over: the closed loop (closed_loop.hpp) ends a run at the first truth
//! state inside it, and the supervisor (supervisor.hpp) ends a certification's prediction there
//! (certified), so a chaser slightly ahead of its plan near the port is not predicted to fly on
//! through the port into the target. Off (the default) for a rendezvous that is not a docking:
//! runs and predictions go on to the plan's end. Eigen only, noexcept, no allocation.

#include "sbmpo/spacecraft/constraints/approach_capture.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

struct ArrivalRegion {
  bool enabled = false;
  CaptureRegion capture{};  //!< used when capture.enabled
  GoalRegion goal{};        //!< used otherwise
  //! The final approach is COMMITTED within this distance of the port (the goal's position), m
  //! (0: never): there a plan that fails certification is flown on while its prediction keeps
  //! clear of the obstacles (the contact checker's: no margin) up to the port's plane (no
  //! keep-out zone: an estimate a centimetre
  //! outside the corridor in the last metre is inside the keep-out sphere) rather than abandoned for a fallback,
  //! because every fallback breaks a rule itself there: a retreat burn exhausts at the port, a
  //! sideways one leaves the corridor, and coasting cannot stop (guidance.hpp).
  double commit_range_m = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  //!< the port's unit axis, T (out of the port)

  bool contains(const State& x) const noexcept {
    if (!enabled || !x.allFinite()) return false;
    return capture.enabled ? capture.contains(x) : goal.contains(x);
  }
  //! Within kMechanismReach_m of the port, the centre has reached the port's plane (within the
  //! goal's position tolerance of it, or beyond): contact with the mechanism. Where a committed
  //! approach's hazard prediction ends (guidance.hpp) and a run ends (closed_loop.hpp).
  static constexpr double kMechanismReach_m = 1.0;
  bool at_port_plane(const State& x) const noexcept {
    if (!enabled || !x.allFinite() || !(axis.norm() > 0.0)) return false;
    const Eigen::Vector3d rel = x.segment<3>(kPos) - goal.position_m;
    return rel.norm() <= kMechanismReach_m && rel.dot(axis) <= goal.tolerance.position_m;
  }
  bool committed(const State& x) const noexcept {
    return enabled && commit_range_m > 0.0 && x.allFinite() &&
           (x.segment<3>(kPos) - goal.position_m).norm() <= commit_range_m;
  }
};

//! The arrival region of a docking problem (`docking` true: it has a port), off otherwise;
//! `commit_range_m` as in ArrivalRegion (a docking's plume range is the natural one).
inline ArrivalRegion make_arrival_region(bool docking, const CaptureRegion& capture, const GoalRegion& goal,
                                         double commit_range_m = 0.0,
                                         const Eigen::Vector3d& port_axis = Eigen::Vector3d::Zero()) noexcept {
  ArrivalRegion a;
  a.axis = port_axis;
  a.enabled = docking;
  a.capture = capture;
  a.goal = goal;
  a.commit_range_m = docking ? commit_range_m : 0.0;
  return a;
}

}  // namespace sbmpo::spacecraft
