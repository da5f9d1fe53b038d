#pragma once
//! @file plan_view.hpp
//! A plan as guidance flies it: pointers into buffers someone else owns (a Replanner's adopted
//! plan, or a planner's Result), and where its own clock's t = 0 lies on the flight clock.
//! The reference at a time is the plan's state at its segment's start integrated with the
//! segment's control by the planner's model: the path the plan itself describes.

#include <algorithm>

#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

struct PlanView {
  const State* states = nullptr;      //!< segments + 1 states
  const Control* controls = nullptr;  //!< segments controls (body frame), each held over its segment
  const double* times_s = nullptr;    //!< segments + 1 times on the plan's clock (times_s[0] = 0)
  int segments = 0;
  double offset_s = 0.0;              //!< flight time of the plan's t = 0

  //! Flight time at which the plan ends.
  double end_s() const noexcept { return segments > 0 ? offset_s + times_s[segments] : offset_s; }
  //! Flight time at which segment i ends.
  double segment_end_s(int i) const noexcept { return offset_s + times_s[i + 1]; }
  //! The segment under way at flight time t_s (0 before the plan, the last one after it).
  int segment_at(double t_s) const noexcept {
    if (segments <= 0) return 0;
    const double t = t_s - offset_s + 1e-9;
    const double* it = std::upper_bound(times_s, times_s + segments + 1, t);
    const int i = static_cast<int>(it - times_s) - 1;
    return std::clamp(i, 0, segments - 1);
  }
  //! The reference state at flight time t_s within segment i (Model: SpacecraftModel's step).
  template <class Model>
  State reference_at(const Model& model, int i, double t_s) const noexcept {
    const double tau = t_s - (offset_s + times_s[i]);
    if (!(tau > 1e-9)) return states[i];
    if (tau >= times_s[i + 1] - times_s[i] - 1e-9) return states[i + 1];
    return model.step(states[i], controls[i], tau);
  }
};

//! The view of a planner's Result (vectors states, controls, times_s) that starts at offset_s.
template <class ResultT>
PlanView plan_view(const ResultT& r, double offset_s) noexcept {
  PlanView v;
  v.segments = static_cast<int>(std::min(r.controls.size(), r.times_s.empty() ? 0 : r.times_s.size() - 1));
  if (r.states.size() < static_cast<std::size_t>(v.segments) + 1) v.segments = 0;
  v.states = r.states.data();
  v.controls = r.controls.data();
  v.times_s = r.times_s.data();
  v.offset_s = offset_s;
  return v;
}

//! The view of a Replanner's adopted plan.
template <class ReplannerT>
PlanView adopted_plan_view(const ReplannerT& rp) noexcept {
  PlanView v;
  const auto& t = rp.times_s();
  v.segments = static_cast<int>(std::min(rp.controls().size(), t.empty() ? 0 : t.size() - 1));
  v.states = rp.states().data();
  v.controls = rp.controls().data();
  v.times_s = t.data();
  v.offset_s = rp.plan_time_offset_s();
  return v;
}

}  // namespace sbmpo::spacecraft
