// A downstream tool on sbmpo::io: a YAML scenario into spacecraft::Problem, planned with the
// facade (no obstacles here), the summary written as JSON. Proves the exported target carries
// yaml-cpp and nlohmann-json.
#include <iostream>

#include "sbmpo/io/io.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

int main() {
  namespace io = sbmpo::io;
  namespace sc = sbmpo::spacecraft;
  const io::LoadedScenario s = io::parse_scenario(
      "name: consumer\nstart: {position: [-20, 10, 5]}\ngoal: {position: [0, 0, 0]}\n"
      "dynamics: {model: hcw, orbit_altitude_km: 400}\nplanner: {max_nodes: 20000}\n",
      "consumer.yaml", ".");
  sc::RendezvousPlanner<> planner;
  if (const sc::ProblemError e = planner.configure(s.problem, sc::NoObstacles{})) {
    std::cerr << e.field << ": " << e.message << "\n";
    return 1;
  }
  const auto& r = planner.plan();
  io::PlanSummary sum;
  sum.name = s.problem.name;
  sum.status = sbmpo::to_string(r.status);
  sum.solved = r.solved();
  sum.dynamics = s.problem.dynamics;
  sum.metrics = planner.metrics(r);
  std::cout << io::json_text(io::summary_json(sum));
  return r.solved() ? 0 : 1;
}
