// Uses the installed header-only core: plans a 1-D double-integrator rest-to-rest move.
#include <cstdio>

#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/sbmpo.hpp"

int main() {
  using DI = sbmpo::models::DoubleIntegrator<1>;
  sbmpo::Params p;
  p.step_s = 0.5;
  p.samples_per_expansion = 3;
  p.grid(0, 0, 0.05).grid(1, 1, 0.05);
  sbmpo::models::DoubleIntegratorMinTime<1> h;
  h.goal << 2.0, 0.0;
  sbmpo::ComponentToleranceGoal<DI::State> goal;
  goal.require(0, 2.0, 0.05).require(1, 0.0, 0.05);
  sbmpo::FixedSetSampler<DI::Control> corners(
      sbmpo::box_corners(DI::Control(-1.0), DI::Control(1.0), true));
  sbmpo::Planner<DI::State, DI::Control, DI, sbmpo::models::DoubleIntegratorMinTime<1>,
                 sbmpo::ComponentToleranceGoal<DI::State>, sbmpo::ElapsedTimeCost,
                 sbmpo::FixedSetSampler<DI::Control>>
      planner(DI{}, h, {}, corners, p);
  const auto& r = planner.plan(DI::State(0.0, 0.0), goal);
  std::printf("sbmpo %s: %s, %.2f s\n", sbmpo::version_string, sbmpo::to_string(r.status), r.cost);
  return r.solved() ? 0 : 1;
}
