#pragma once
//! @file metrics.hpp
//! Figures of merit of a planned trajectory, whatever the objective: what the summaries and the
//! benchmarks report.

#include <cmath>
#include <cstddef>
#include <vector>

#include "sbmpo/result.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

struct TrajectoryMetrics {
  double path_length_m = 0.0;     //!< sum of chord lengths between consecutive states
  double duration_s = 0.0;
  double delta_v_mps = 0.0;       //!< sum |u|₂ dt / m: the L2 delta-v (one gimballed engine)
  double delta_v_l1_mps = 0.0;    //!< sum (|u_x| + |u_y| + |u_z|) dt / m: the six thrusters' propellant
  GoalErrors final_errors{};
};

//! Metrics of the trajectory (states[i] at times_s[i], controls[i] held until times_s[i+1]).
inline TrajectoryMetrics measure(const std::vector<State>& states,
                                 const std::vector<Control>& controls,
                                 const std::vector<double>& times_s, const SpacecraftParams& p,
                                 const GoalRegion& goal) noexcept {
  TrajectoryMetrics m;
  for (std::size_t i = 0; i + 1 < states.size() && i < controls.size(); ++i) {
    m.path_length_m += (states[i + 1].segment<3>(kPos) - states[i].segment<3>(kPos)).norm();
    const double dt = times_s[i + 1] - times_s[i];
    const Eigen::Vector3d u = controls[i].segment<3>(kThrust);
    m.delta_v_mps += u.norm() * dt / p.mass_kg;
    m.delta_v_l1_mps += u.cwiseAbs().sum() * dt / p.mass_kg;
  }
  if (!times_s.empty()) m.duration_s = times_s.back() - times_s.front();
  if (!states.empty()) m.final_errors = goal.errors(states.back());
  return m;
}

inline TrajectoryMetrics measure(const Result<State, Control>& r, const SpacecraftParams& p,
                                 const GoalRegion& goal) noexcept {
  return measure(r.states, r.controls, r.times_s, p, goal);
}

}  // namespace sbmpo::spacecraft
