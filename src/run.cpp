//! @file run.cpp
//! run_plan(): a Scenario into the rendezvous facade (include/sbmpo/spacecraft/rendezvous.hpp)
//! with the obstacle field (include/sbmpo/spacecraft/constraints/obstacle_field.hpp). This is
//! the only place where the CLI touches the planner.

#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sbmpo/io/mesh_io.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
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

//! The library's form of one obstacle (a mesh is loaded here); "" on success, else the reason.
std::string to_obstacle(const Obstacle& o, sc::Obstacle& out) {
  const sc::Quat q = to_quat(o.attitude);
  switch (o.kind) {
    case Obstacle::Kind::Sphere: out.shape = sc::obstacles::Sphere{o.center_m, o.radius_m}; return {};
    case Obstacle::Kind::Box: out.shape = sc::obstacles::Box{o.center_m, o.size_m, q}; return {};
    case Obstacle::Kind::Cylinder:
      out.shape = sc::obstacles::Cylinder{o.center_m, o.radius_m, o.length_m, q};
      return {};
    case Obstacle::Kind::Mesh: {
      auto triangles = std::make_shared<sc::TriangleMesh>();
      std::string err = sc::load_mesh(o.mesh_path, *triangles);
      if (!err.empty()) return err;
      sc::obstacles::Mesh m;
      m.file = o.mesh_file;
      m.triangles = std::move(triangles);
      m.position_m = o.center_m;
      m.attitude = q;
      m.scale = o.scale;
      out.shape = std::move(m);
      return {};
    }
  }
  return "unknown obstacle kind";
}

//! Build the obstacle field of a scenario's obstacles. False on failure, with the reason in `err`
//! and the offending key path in `key`.
bool build_field(const std::vector<Obstacle>& obstacles, const sc::ObstacleFieldOptions& options,
                 sc::ObstacleField& field, std::string& key, std::string& err) {
  std::vector<sc::Obstacle> list(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    err = to_obstacle(obstacles[i], list[i]);
    if (!err.empty()) {
      key = obstacles[i].key_path;
      return false;
    }
  }
  const sc::ProblemError e = field.build(list, options);
  key = e.field;
  err = e.message;
  return !e;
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
    sc::ObstacleFieldOptions fo;
    fo.spacecraft.size_m = Eigen::Vector3d::Constant(size_m.norm());
    fo.clearance_margin_m = clearance_m;
    sc::ObstacleField field;
    std::string key, err;
    if (!build_field({o}, fo, field, key, err)) return false;  // unreadable meshes are reported elsewhere
    sc::State x = sc::State::Zero();
    x.segment<3>(sc::kPos) = position_m;
    x[sc::kQuat] = 1.0;
    return !field.state_valid(x);
  };
  return opt;
}

PlanOutcome run_plan(const Scenario& s, const ProgressFn& progress) {
  const sc::SpacecraftParams craft = to_params(s.spacecraft);
  sc::ObstacleFieldOptions fo;
  fo.spacecraft = craft;
  fo.clearance_margin_m = s.planner.clearance_m;
  fo.imminent_collision = s.planner.imminent_collision;
  sc::ObstacleField env;
  std::string key, err;
  if (!build_field(s.obstacles, fo, env, key, err)) return invalid(key, err);
  auto planner = std::make_unique<sc::RendezvousPlanner<sc::ObstacleField>>();
  if (planner->configure(craft, to_goal(s), std::move(env), s.planner) !=
      sbmpo::Status::Solved) {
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
