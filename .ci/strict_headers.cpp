// CI (-Werror step): the library's headers instantiated the way flight code uses them, compiled
// with g++ and clang++ at -O2 and every warning an error, clang++ with -Wsign-conversion too.
// Not part of the CMake build: .ci/run compiles it directly.
#include "sbmpo/sbmpo.hpp"
#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"
#include "sbmpo/spacecraft/replanner.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
using Env = sbmpo::AllOf<sc::ObstacleField, sc::ApproachConstraints>;

int main() {
  sc::RendezvousPlanner<Env> p;
  sc::RendezvousSettings s;
  s.max_iterations = 200;
  if (p.configure(sc::SpacecraftParams{}, sc::paper_goal(), Env{}, s) != sbmpo::Status::Ok) return 1;
  const auto& r = p.plan(sc::paper_start_state());
  sc::Replanner<Env> rp(p);
  (void)rp.replan(sc::paper_start_state(), 0.0, 0.01);
  using DI = sbmpo::models::DoubleIntegrator<3>;
  using Goal = sbmpo::ComponentToleranceGoal<DI::State>;
  sbmpo::Planner<DI::State, DI::Control, DI, sbmpo::models::DoubleIntegratorMinTime<3>, Goal> q;
  Goal g;
  g.require(0, 0.0, 0.1);
  q.set_goal(g);
  (void)q.plan(DI::State::Zero());
  return r.solved() ? 0 : 0;
}
