//! @file run.cpp
//! run_plan(): a Scenario into the rendezvous facade (include/sbmpo/spacecraft/rendezvous.hpp)
//! with the FCL obstacle environment (include/sbmpo/spacecraft/constraints/fcl_environment.hpp). This is
//! the only place where the CLI touches the planner.

#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sbmpo/spacecraft/constraints/fcl_environment.hpp"
#include "sbmpo/spacecraft/constraints/imminent_collision.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sbmpo::cli {

namespace {

namespace sc = sbmpo::spacecraft;

sc::SpacecraftParams to_params(const SpacecraftSpec& s) {
  sc::SpacecraftParams p;
  p.mass_kg = s.mass_kg;
  p.inertia_kgm2 = s.inertia_kgm2;
  p.size_m = s.size_m;
  p.max_thrust_N = s.max_thrust_N;
  p.max_torque_Nm = s.max_torque_Nm;
  return p;
}

sc::Quat to_quat(const Eigen::Quaterniond& q) { return sc::Quat(q.w(), q.x(), q.y(), q.z()); }

sc::GoalRegion to_goal(const Scenario& s) {
  sc::GoalRegion g;
  g.position_m = s.goal.position_m;
  g.velocity_mps = s.goal.velocity_mps;
  g.attitude = to_quat(s.goal.attitude);
  g.angular_velocity_radps = s.goal.angular_velocity_radps;
  g.tolerance.position_m = s.tolerance.position_m;
  g.tolerance.velocity_mps = s.tolerance.velocity_mps;
  g.tolerance.attitude_rad = s.tolerance.attitude_rad;
  g.tolerance.angular_velocity_radps = s.tolerance.angular_velocity_radps;
  return g;
}

//! Add one obstacle; returns the environment's reason on failure ("" on success).
std::string add_obstacle(sc::FclEnvironment& env, const Obstacle& o) {
  switch (o.kind) {
    case Obstacle::Kind::Sphere: return env.add_sphere(o.center_m, o.radius_m);
    case Obstacle::Kind::Box: return env.add_box(o.center_m, o.size_m, o.attitude);
    case Obstacle::Kind::Cylinder:
      return env.add_cylinder(o.center_m, o.radius_m, o.length_m, o.attitude);
    case Obstacle::Kind::Mesh:
      return env.add_mesh(o.mesh_path, o.center_m, o.attitude, o.scale);
  }
  return "unknown obstacle kind";
}

void progress_trampoline(const sbmpo::Progress& p, void* user) {
  const ProgressFn* fn = static_cast<const ProgressFn*>(user);
  if (fn != nullptr && *fn)
    (*fn)(ProgressInfo{p.iterations, p.nodes, p.best_heuristic, p.elapsed_s});
}

PlanOutcome invalid(const std::string& key, const std::string& msg) {
  PlanOutcome out;
  out.status = "invalid_input";
  out.invalid_input = true;
  out.error_key_path = key;
  out.error_message = msg;
  return out;
}

}  // namespace

ParseOptions parse_options() {
  ParseOptions opt;
  // Start/goal against a mesh: the chaser at any attitude fits in a cube whose edge is its box
  // diagonal, so that cube at `position_m` is the worst case.
  opt.mesh_collides = [](const Obstacle& o, const Eigen::Vector3d& position_m,
                         const Eigen::Vector3d& size_m, double clearance_m) {
    sc::FclEnvironment env;
    sc::FclEnvironmentOptions eo;
    eo.spacecraft_size_m = Eigen::Vector3d::Constant(size_m.norm());
    eo.clearance_margin_m = clearance_m;
    if (!env.set_options(eo).empty()) return false;
    if (!add_obstacle(env, o).empty()) return false;  // unreadable meshes are reported elsewhere
    sc::State x = sc::State::Zero();
    x.segment<3>(sc::kPos) = position_m;
    x[sc::kQuat] = 1.0;
    return !env.state_valid(x);
  };
  return opt;
}

PlanOutcome run_plan(const Scenario& s, const ProgressFn& progress) {
  const sc::SpacecraftParams craft = to_params(s.spacecraft);
  sc::FclEnvironment env;
  sc::FclEnvironmentOptions eo;
  eo.spacecraft_size_m = s.spacecraft.size_m;
  eo.clearance_margin_m = s.planner.clearance_m;
  eo.imminent_collision_decel_mps2 =
      s.planner.imminent_collision ? sc::conservative_decel_mps2(craft.max_thrust_N, craft.mass_kg) : 0.0;
  std::string err = env.set_options(eo);
  if (!err.empty()) return invalid("planner", err);
  for (const Obstacle& o : s.obstacles) {
    err = add_obstacle(env, o);
    if (!err.empty()) return invalid(o.key_path, err);
  }
  auto planner = std::make_unique<sc::RendezvousPlanner<sc::FclEnvironment>>();
  if (planner->configure(craft, to_goal(s), std::move(env), s.planner) !=
      sbmpo::Status::Ok) {
    const char* bad = planner->invalid_parameter();
    return invalid("planner", std::string("the planner rejects parameter '") + (bad ? bad : "?") + "'");
  }
  if (progress) planner->set_progress_callback(&progress_trampoline, const_cast<ProgressFn*>(&progress), 256);
  const auto& r = planner->plan(s.start.vector());
  PlanOutcome out;
  out.status = sbmpo::to_string(r.status);
  out.solved = r.solved();
  out.cost = r.cost;
  out.iterations = r.iterations;
  out.nodes = r.nodes;
  out.planning_time_s = r.planning_time_s;
  if (r.status == sbmpo::Status::InvalidStart) {
    return invalid("start", "the start state is not valid: the chaser's box at the start attitude is "
                            "within clearance_m (" + std::to_string(s.planner.clearance_m) +
                            " m) of an obstacle");
  }
  if (r.status == sbmpo::Status::InvalidParameters) {
    return invalid("planner", std::string("the planner rejects parameter '") +
                                  (r.invalid_parameter ? r.invalid_parameter : "?") + "'");
  }
  out.trajectory.times_s = r.times_s;
  out.trajectory.states.assign(r.states.begin(), r.states.end());
  out.trajectory.controls.assign(r.controls.begin(), r.controls.end());
  return out;
}

void replay_deviation(const Scenario& s, const Trajectory& t, double* max_position_m,
                      double* max_velocity_mps) {
  const sc::SpacecraftModel<> model(to_params(s.spacecraft));
  double dp = 0.0, dv = 0.0;
  if (!t.states.empty()) {
    sc::State x = t.states.front();
    for (std::size_t i = 0; i + 1 < t.states.size() && i < t.controls.size(); ++i) {
      x = model.step(x, t.controls[i], t.times_s[i + 1] - t.times_s[i]);
      dp = std::max(dp, (x.segment<3>(sc::kPos) - t.states[i + 1].segment<3>(sc::kPos)).norm());
      dv = std::max(dv, (x.segment<3>(sc::kVel) - t.states[i + 1].segment<3>(sc::kVel)).norm());
    }
  }
  if (max_position_m) *max_position_m = dp;
  if (max_velocity_mps) *max_velocity_mps = dv;
}

}  // namespace sbmpo::cli
