// Plans the 2-D kinematic-robot scenario of the paper's Table 1 (our own start, goal and
// obstacles: see sbmpo/models/unicycle.hpp) and prints the path length and planning time.
#include <cstdio>

#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"

int main() {
  using namespace sbmpo;
  using namespace sbmpo::models;
  const Table1Scenario sc;
  const Params p = sc.params();
  using Sampler = UniformBoxSampler<Unicycle::Control>;
  Planner<Unicycle::State, Unicycle::Control, Unicycle, PlanarDistanceHeuristic, PlanarDiscGoal,
          PlanarPathLength, Sampler>
      planner(sc.model, PlanarDistanceHeuristic{sc.goal.goal_x_m, sc.goal.goal_y_m, sc.goal.goal_radius_m},
              PlanarPathLength{},
              Sampler(Unicycle::Control(0.0, -sc.w_max_radps), Unicycle::Control(sc.v_max_mps, sc.w_max_radps)),
              p);
  planner.plan(sc.start, sc.goal);  // warm-up: first-touch of the preallocated pools
  const auto& r = planner.plan(sc.start, sc.goal);
  std::printf("status: %s\npath length: %.3f m (straight line 7.43 m; paper's Table 1: 7.39 m)\n"
              "planning time: %.3f ms (paper: 1.9 ms)\niterations: %lld  nodes: %lld\n",
              to_string(r.status), r.cost, r.planning_time_s * 1e3,
              static_cast<long long>(r.iterations), static_cast<long long>(r.nodes));
  return r.solved() ? 0 : 1;
}
