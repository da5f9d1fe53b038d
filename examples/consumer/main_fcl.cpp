// Uses the installed sbmpo::fcl target: plans around one sphere with the box spacecraft through
// the obstacle field (core), then checks every state of the plan with FCL (fcl_reference.hpp).
#include <cstdio>

#include "sbmpo/spacecraft/constraints/fcl_reference.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

int main() {
  using namespace sbmpo::spacecraft;
  const std::vector<Obstacle> obstacles = {{obstacles::Sphere{Eigen::Vector3d(-10.0, 0.0, 0.0), 3.0}, false}};
  ObstacleField field;
  if (field.build(obstacles, ObstacleFieldOptions{})) return 1;
  State start = State::Zero();
  start[kPos] = -25.0;
  start[kQuat] = 1.0;
  RendezvousPlanner<ObstacleField> planner;
  if (planner.configure(SpacecraftParams{}, GoalRegion{}, field, RendezvousSettings{}) !=
      sbmpo::Status::Ok)
    return 1;
  const auto& r = planner.plan(start);
  const fcl_reference::FclObstacle ref = fcl_reference::make(obstacles[0].shape);
  int contacts = 0;
  for (const State& x : r.states) {
    const geometry::Pose pose{x.segment<3>(kPos),
                              Eigen::Quaterniond(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]).toRotationMatrix()};
    contacts += fcl_reference::collide(ref, SpacecraftParams{}.size_m, pose) ? 1 : 0;
  }
  std::printf("sbmpo::fcl consumer: %s, %.1f s, %lld nodes, %d states in contact (FCL)\n",
              sbmpo::to_string(r.status), r.cost, static_cast<long long>(r.nodes), contacts);
  return r.solved() && contacts == 0 ? 0 : 1;
}
