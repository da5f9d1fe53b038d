#pragma once
//! @file time_regularized.hpp
//! A small price on time added to the path-length and fuel objectives.
//!
//! Minimum path length and minimum fuel leave rotating and waiting free: at the goal position
//! and at rest, every attitude and every rate costs the same, so an A* search ranks the whole
//! (huge) set of such states equally and the attitude part of the goal is never aimed for, and
//! the fuel-optimal answer is to drift forever. Adding `per_s` × elapsed time to the cost, and
//! `per_s` × an admissible time-to-go bound to the heuristic, keeps the sum admissible and makes
//! the problem well posed: among paths of (nearly) equal length the quicker one wins, and
//! converging the attitude sooner is preferred. The optimum moves by at most `per_s` × the
//! duration in the objective's units (e.g. 0.01 m/s × 240 s = 2.4 m on a 174 m path at most;
//! in practice far less, since the shortest paths are also quick). per_s = 0 is the plain
//! objective.

#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! cost = base cost + per_s × dt.
template <class Cost>
struct TimeRegularizedCost {
  Cost base{};
  double per_s = 0.0;
  double operator()(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    return base(from, u, to, dt_s) + per_s * dt_s;
  }
};

//! h = base heuristic + per_s × time bound (MinTimeHeuristic, attitude by the admissible
//! geodesic bound, so the sum stays admissible for TimeRegularizedCost).
template <class Heuristic>
struct TimeRegularizedHeuristic {
  Heuristic base{};
  MinTimeHeuristic time{};
  double per_s = 0.0;
  double operator()(const State& x) const noexcept {
    const double b = base(x);
    return per_s > 0.0 ? b + per_s * time(x) : b;
  }
};

}  // namespace sbmpo::spacecraft
