#pragma once
//! @file environment.hpp
//! The environment sbmpo-plan plans in, built in ONE place (`build_environment`), and the
//! load-time checks that need it: a start or goal inside obstacle i, a start that eq. (10)
//! already condemns, and a start that breaks a docking-approach rule. The environment is the
//! FCL-free ObstacleField composed with the approach rules (sbmpo::AllOf<ObstacleField,
//! ApproachConstraints>; without an `approach` block the second part accepts everything); only
//! the marked lines name them, nothing else in src/ does.

#include <string>

#include "sbmpo/constraints.hpp"
#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"  // (1) the environment's headers
#include "sbmpo/spacecraft/constraints/approach_inputs.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"        // (1)
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::app {

using Environment = sbmpo::AllOf<spacecraft::ObstacleField, spacecraft::ApproachConstraints>;  // (1)

//! Fill `env` with the obstacles, chaser box, clearance and eq. (10) switch of `problem`, and its
//! approach rules (approach_constraints.hpp).
inline spacecraft::ProblemError build_environment(const spacecraft::Problem& problem, Environment& env) {
  env.get<1>() = spacecraft::make_approach_constraints(problem);  // (2) the environment's builders
  return spacecraft::make_obstacle_field(problem, env.get<0>());   // (2)
}

//! What each approach rule's YAML key is, for the start-state error.
inline const char* approach_rule_key(spacecraft::ApproachRule r) noexcept {
  switch (r) {
    case spacecraft::ApproachRule::Cone: return "approach.cone";
    case spacecraft::ApproachRule::ClosingSpeed: return "approach.closing_speed";
    case spacecraft::ApproachRule::KeepOut: return "approach.keep_out_sphere";
    case spacecraft::ApproachRule::Plume: return "approach.plume";
    case spacecraft::ApproachRule::PassiveSafety: return "approach.passive_safety";
    case spacecraft::ApproachRule::InvalidRules:
    case spacecraft::ApproachRule::None: break;
  }
  return "approach";
}

//! The start against the approach rules, with their definitions' limits (no planner margin):
//! a rule the start itself breaks cannot be planned from. Throws io::ScenarioError naming it.
inline void check_start_approach(const io::LoadedScenario& s) {
  namespace sc = spacecraft;
  const sc::Problem& p = s.problem;
  if (!p.approach.enabled) return;
  sc::ApproachCheckOptions exact;
  exact.cone_margin_rad = exact.speed_margin_mps = exact.distance_margin_m = exact.plume_margin_rad = 0.0;
  const sc::ApproachConstraints a = sc::make_approach_constraints(p, exact);
  if (const char* bad = a.invalid_rule())  // the library's bounds (limits.hpp), beyond the reader's
    throw io::ScenarioError(s.file, std::string("approach.") + bad,
                            "outside what the library accepts (passive_safety.horizon_s at most " +
                                io::detail::yaml::num(sc::limits::kMaxPassiveSafetyHorizon_s) + " s)");
  const sc::ApproachRule r = a.first_violation(p.start);
  if (r == sc::ApproachRule::None) return;
  const Eigen::Vector3d pos = p.start.segment<3>(sc::kPos), vel = p.start.segment<3>(sc::kVel);
  namespace y = io::detail::yaml;
  std::string why;
  switch (r) {
    case sc::ApproachRule::Cone:
      why = "the start is within cone.range_m of the port but outside the cone (by " +
            y::num(-a.cone_margin_rad(pos) * 180.0 / 3.14159265358979323846) + " deg)";
      break;
    case sc::ApproachRule::ClosingSpeed:
      why = "the start closes on the port faster than the closing-speed limit (by " +
            y::num(-a.closing_speed_margin_mps(pos, vel)) + " m/s)";
      break;
    case sc::ApproachRule::KeepOut:
      why = "the start is inside the keep-out sphere outside the corridor (by " + y::num(-a.keep_out_margin_m(pos)) +
            " m)";
      break;
    case sc::ApproachRule::PassiveSafety:
      why = "free drift from the start enters the keep-out sphere within horizon_s (by " +
            y::num(-a.passive_safety_margin_m(pos, vel)) + " m)";
      break;
    default: why = "the start breaks the rule"; break;
  }
  throw io::ScenarioError(s.file, approach_rule_key(r), why);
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
  if (const sc::ProblemError e = sc::check_approach_inputs(p))  // approach inputs that cannot work
    throw io::ScenarioError(s.file, e.field, e.message);
  for (std::size_t i = 0; i < p.obstacles.size(); ++i) {
    const std::string name = "obstacles[" + std::to_string(i) + "]." + p.obstacles[i].kind_name();
    one.obstacles[0] = p.obstacles[i];
    sc::ObstacleField env;
    if (const sc::ProblemError e = sc::make_obstacle_field(one, env))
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
                                  clearance + " m) of it" +
                                  (p.approach.enabled && !p.obstacles[i].target_body
                                       ? std::string("; if it is the target's body the chaser docks to, flag it `target: true`")
                                       : std::string()));
    if (p.planner.imminent_collision && env.doomed(p.start))
      throw io::ScenarioError(s.file, "start.velocity",
                              "the start moves toward obstacle " + name +
                                  " faster than the eq. (10) stopping speed sqrt(2 a d): an imminent collision");
  }
  check_start_approach(s);
}

}  // namespace sbmpo::app
