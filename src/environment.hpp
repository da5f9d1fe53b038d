#pragma once
//! @file environment.hpp
//! The obstacle environment sbmpo-plan plans in, built in ONE place (`build_environment`), and
//! the load-time checks that need it: a start or goal inside obstacle i, and a start that eq. (10)
//! already condemns. The environment is the FCL-free ObstacleField; only the two marked lines
//! name it (the alias and the make_* call), nothing else in src/ does.

#include <string>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"  // (1) the environment's header
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::app {

using Environment = spacecraft::ObstacleField;  // (1) the environment type

//! Fill `env` with the obstacles, chaser box, clearance and eq. (10) switch of `problem`.
inline spacecraft::ProblemError build_environment(const spacecraft::Problem& problem, Environment& env) {
  return spacecraft::make_obstacle_field(problem, env);  // (2) the environment's builder
}

//! The start and goal against each obstacle in turn, through the environment's own state check
//! (the chaser's box at its attitude, inflated by planner.clearance_m), so the message can name
//! the obstacle: one single-obstacle environment per obstacle, built only here at load time.
//! With planner.imminent_collision the start is also checked against eq. (10) (a start moving
//! toward obstacle i faster than it can stop). Throws io::ScenarioError.
inline void check_endpoints(const io::LoadedScenario& s) {
  namespace sc = spacecraft;
  const sc::Problem& p = s.problem;
  sc::Problem one = p;  // spacecraft, planner settings; obstacles replaced one at a time
  one.obstacles.resize(1);
  const std::string clearance = io::detail::yaml::num(p.planner.clearance_m);
  for (std::size_t i = 0; i < p.obstacles.size(); ++i) {
    const std::string name = "obstacles[" + std::to_string(i) + "]." + p.obstacles[i].kind_name();
    one.obstacles[0] = p.obstacles[i];
    Environment env;
    if (const sc::ProblemError e = build_environment(one, env))
      throw io::ScenarioError(s.file, e.field, e.message);
    if (!env.state_valid(p.start))
      throw io::ScenarioError(s.file, "start.position",
                              "the start is inside obstacle " + name +
                                  ": the chaser's box at the start attitude is within clearance_m (" +
                                  clearance + " m) of it");
    if (!env.state_valid(p.goal.state()))
      throw io::ScenarioError(s.file, "goal.position",
                              "the goal is inside obstacle " + name +
                                  ": the chaser's box at the goal attitude is within clearance_m (" +
                                  clearance + " m) of it");
    if (p.planner.imminent_collision && env.doomed(p.start))
      throw io::ScenarioError(s.file, "start.velocity",
                              "the start moves toward obstacle " + name +
                                  " faster than the eq. (10) stopping speed sqrt(2 a d): an imminent collision");
  }
}

}  // namespace sbmpo::app
