// Plans the paper's section IV rendezvous without obstacles, minimum distance and minimum time,
// and prints the figures of merit beside the paper's.
#include <cstdio>

#include "sbmpo/spacecraft/rendezvous.hpp"

using namespace sbmpo::spacecraft;

static void run(Objective obj, const char* name, const GoalRegion::Tolerance& tolerance) {
  const GoalRegion goal = paper_goal(tolerance);
  const double d = 3.14159265358979323846 / 180.0;
  RendezvousSettings s;
  s.objective = obj;
  RendezvousPlanner<> planner;
  if (planner.configure(SpacecraftParams{}, goal, NoObstacles{}, s) != sbmpo::Status::Ok) {
    std::printf("%s: invalid settings: %s\n", name, planner.invalid_parameter());
    return;
  }
  planner.plan(paper_start_state());  // warm-up
  const auto& r = planner.plan(paper_start_state());
  const TrajectoryMetrics m = planner.metrics(r);
  std::printf("%-34s %-9s path %8.3f m  duration %7.2f s  dv %.4f m/s  plan %.3f ms  iters %lld nodes %lld\n"
              "%34s final errors: %.2e m  %.2e m/s  %.3f deg  %.2e deg/s  (%d connected segments)\n",
              name, sbmpo::to_string(r.status), m.path_length_m, m.duration_s, m.delta_v_mps,
              r.planning_time_s * 1e3, static_cast<long long>(r.iterations), static_cast<long long>(r.nodes), "",
              m.final_errors.position_m, m.final_errors.velocity_mps, m.final_errors.attitude_rad / d,
              m.final_errors.angular_velocity_radps / d, r.connected_segments);
}

int main() {
  std::printf("paper, uncluttered min distance: 174.02 m in 483 ms\n");
  run(Objective::MinDistance, "(a) min distance, default tolerance", standard_tolerance());
  run(Objective::MinDistance, "(a) min distance, docking grade", docking_tolerance());
  run(Objective::MinTime, "min time, default tolerance", standard_tolerance());
  run(Objective::MinTime, "min time, docking grade", docking_tolerance());
  run(Objective::MinFuel, "min fuel, docking grade", docking_tolerance());
  return 0;
}
