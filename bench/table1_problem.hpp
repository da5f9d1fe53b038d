#pragma once
//! @file table1_problem.hpp
//! The Table 1 unicycle problem as the benchmarks plan it with sbmpo: the scenario of
//! sbmpo/models/unicycle.hpp (Table1Scenario) and the planner settings of
//! examples/unicycle_table1.cpp. Shared by bench_core, compare and scaling so that every program
//! plans exactly the same problem.

#include <cstdint>
#include <memory>

#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"

namespace bench {

using UnicycleSampler = sbmpo::UniformBoxSampler<sbmpo::models::Unicycle::Control>;
using UnicyclePlanner =
    sbmpo::Planner<sbmpo::models::Unicycle::State, sbmpo::models::Unicycle::Control,
                   sbmpo::models::Unicycle, sbmpo::models::PlanarDistanceHeuristic,
                   sbmpo::models::PlanarDiscGoal, sbmpo::models::PlanarPathLength, UnicycleSampler>;

//! Planner parameters of the scenario (Table1Scenario::params), with the seed given.
inline sbmpo::Params table1_params(std::uint64_t seed) {
  return sbmpo::models::Table1Scenario{}.params(seed);
}

//! A planner for Table1Scenario; heap-allocated because it owns its (large) node pool.
inline std::unique_ptr<UnicyclePlanner> make_table1_planner(const sbmpo::models::Table1Scenario& sc,
                                                            std::uint64_t seed) {
  using sbmpo::models::Unicycle;
  return std::make_unique<UnicyclePlanner>(
      sc.model,
      sbmpo::models::PlanarDistanceHeuristic{sc.goal.goal_x_m, sc.goal.goal_y_m,
                                             sc.goal.goal_radius_m},
      sbmpo::models::PlanarPathLength{},
      UnicycleSampler(Unicycle::Control(0.0, -sc.w_max_radps),
                      Unicycle::Control(sc.v_max_mps, sc.w_max_radps)),
      table1_params(seed));
}

}  // namespace bench
