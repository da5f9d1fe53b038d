#pragma once
//! @file costs.hpp
//! Generic edge costs that need nothing of the state. Model-specific costs (path length, fuel)
//! live beside their models.

namespace sbmpo {

//! Cost = elapsed time in seconds (minimum-time planning).
struct ElapsedTimeCost {
  template <class State, class Control>
  double operator()(const State&, const Control&, const State&, double dt_s) const noexcept {
    return dt_s;
  }
};

}  // namespace sbmpo
