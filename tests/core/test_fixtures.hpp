#pragma once
// A shared 3-axis double-integrator planning problem for the core tests.
#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/sbmpo.hpp"

namespace fixtures {

using DI3 = sbmpo::models::DoubleIntegrator<3>;
using Goal3 = sbmpo::ComponentToleranceGoal<DI3::State>;
using H3 = sbmpo::models::DoubleIntegratorMinTime<3>;

template <class Sampler = sbmpo::UniformBoxSampler<DI3::Control>>
using Planner3 = sbmpo::Planner<DI3::State, DI3::Control, DI3, H3, Goal3, sbmpo::ElapsedTimeCost, Sampler>;

inline sbmpo::Params di3_params() {
  sbmpo::Params p;
  p.step_s = 0.5;
  p.samples_per_expansion = 10;
  p.max_nodes = 100000;
  p.max_iterations = 20000;
  p.heuristic_weight = 1.2;
  for (int i = 0; i < 6; ++i) p.grid(i, i, 0.25);
  return p;
}
inline Goal3 di3_goal() {
  Goal3 g;
  for (int i = 0; i < 3; ++i) g.require(i, 0.0, 0.3).require(3 + i, 0.0, 0.3);
  return g;
}
inline DI3::State di3_start() {
  DI3::State s;
  s << 5.0, -3.0, 2.0, 0.0, 0.4, 0.0;
  return s;
}
inline sbmpo::UniformBoxSampler<DI3::Control> di3_sampler() {
  return {DI3::Control::Constant(-1.0), DI3::Control::Constant(1.0)};
}
inline H3 di3_heuristic() {
  H3 h;
  h.goal.setZero();
  return h;
}

}  // namespace fixtures
