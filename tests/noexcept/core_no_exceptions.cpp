// Built with -fno-exceptions: proves the header-only core compiles and plans without exception
// support, as flight software builds it. Exit code 0 when both plans succeed.
#include <cstdio>

#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "this translation unit must be compiled with -fno-exceptions"
#endif

int main() {
  using namespace sbmpo;
  using DI = models::DoubleIntegrator<3>;
  Params p;
  p.step_s = 0.5;
  p.samples_per_expansion = 10;
  p.max_nodes = 50000;
  p.heuristic_weight = 1.2;
  for (int i = 0; i < 6; ++i) p.grid(i, i, 0.25);
  models::DoubleIntegratorMinTime<3> h;
  h.goal.setZero();
  ComponentToleranceGoal<DI::State> goal;
  for (int i = 0; i < 3; ++i) goal.require(i, 0.0, 0.3).require(3 + i, 0.0, 0.3);
  Planner<DI::State, DI::Control, DI, models::DoubleIntegratorMinTime<3>, ComponentToleranceGoal<DI::State>>
      planner(DI{}, h, {}, UniformBoxSampler<DI::Control>(DI::Control::Constant(-1), DI::Control::Constant(1)), p);
  DI::State s;
  s << 4, -3, 2, 0, 0, 0;
  const bool di_ok = planner.plan(s, goal).solved();

  const models::Table1Scenario sc;
  Params q;
  q.step_s = sc.step_s;
  q.samples_per_expansion = 10;
  q.max_nodes = 100000;
  q.grid(0, 0, 0.1).grid(1, 1, 0.1).grid(2, 2, 0.2);
  using U = models::Unicycle;
  Planner<U::State, U::Control, U, models::PlanarDistanceHeuristic, models::PlanarDiscGoal,
          models::PlanarPathLength>
      up(sc.model, {sc.goal.goal_x_m, sc.goal.goal_y_m, sc.goal.goal_radius_m}, {},
         UniformBoxSampler<U::Control>(U::Control(0, -1.2), U::Control(1, 1.2)), q);
  const bool uni_ok = up.plan(sc.start, sc.goal).solved();
  std::printf("no-exceptions build: double integrator %s, unicycle %s\n", di_ok ? "solved" : "FAILED",
              uni_ok ? "solved" : "FAILED");
  return di_ok && uni_ok ? 0 : 1;
}
