// Uses the installed sbmpo::fcl target: plans around one sphere with the box spacecraft.
#include <cstdio>

#include "sbmpo/spacecraft/constraints/fcl_environment.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

int main() {
  using namespace sbmpo::spacecraft;
  FclEnvironment env;
  if (!env.add_sphere(Eigen::Vector3d(-10.0, 0.0, 0.0), 3.0).empty()) return 1;
  State start = State::Zero();
  start[kPos] = -25.0;
  start[kQuat] = 1.0;
  RendezvousPlanner<FclEnvironment> planner;
  if (planner.configure(SpacecraftParams{}, GoalRegion{}, env, RendezvousSettings{}) !=
      sbmpo::Status::Ok)
    return 1;
  const auto& r = planner.plan(start);
  std::printf("sbmpo::fcl consumer: %s, %.1f s, %lld nodes\n", sbmpo::to_string(r.status), r.cost,
              static_cast<long long>(r.nodes));
  return r.solved() ? 0 : 1;
}
