// Built with -fno-exceptions: proves the header-only core, and the spacecraft facade with the
// obstacle field, compile and plan without exception support, as flight software builds them.
// Exit code 0 when every plan succeeds.
#include <cstdio>

#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/sbmpo.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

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

  // The spacecraft facade with the obstacle field, one obstacle of every kind.
  namespace ssc = sbmpo::spacecraft;
  ssc::Problem pr;
  pr.start = ssc::paper_start_state();
  pr.goal = ssc::paper_goal(ssc::standard_tolerance());
  auto cube = std::make_shared<ssc::TriangleMesh>();
  for (int i = 0; i < 8; ++i) cube->vertices.emplace_back((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
  cube->triangles = {{0u, 1u, 3u}, {0u, 3u, 2u}, {4u, 5u, 7u}, {4u, 7u, 6u}};
  const Eigen::Vector3d mid = 0.5 * pr.start.segment<3>(ssc::kPos);
  pr.obstacles.resize(4);
  pr.obstacles[0].shape = ssc::obstacles::Sphere{mid, 4.0};
  pr.obstacles[1].shape = ssc::obstacles::Box{mid + Eigen::Vector3d(0, 15, 0), Eigen::Vector3d(3, 3, 3), Eigen::Vector4d(1, 0, 0, 0)};
  pr.obstacles[2].shape = ssc::obstacles::Cylinder{mid + Eigen::Vector3d(0, -15, 0), 2.0, 4.0, Eigen::Vector4d(1, 0, 0, 0)};
  ssc::obstacles::Mesh m;
  m.triangles = cube;
  m.position_m = mid + Eigen::Vector3d(0, 0, 15);
  pr.obstacles[3].shape = m;
  ssc::ObstacleField field;
  const bool field_ok = !ssc::make_obstacle_field(pr, field);
  ssc::RendezvousPlanner<ssc::ObstacleField> rp;
  const bool sc_ok = field_ok && !rp.configure(pr, field) && rp.plan().solved();
  std::printf("no-exceptions build: double integrator %s, unicycle %s, rendezvous with obstacles %s\n",
              di_ok ? "solved" : "FAILED", uni_ok ? "solved" : "FAILED", sc_ok ? "solved" : "FAILED");
  return di_ok && uni_ok && sc_ok ? 0 : 1;
}
