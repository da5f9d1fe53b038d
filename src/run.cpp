//! @file run.cpp
//! run_plan(): a Scenario into sbmpo::Planner with the spacecraft model, heuristics and goal of
//! include/sbmpo/spacecraft/.
//!
//! FOR THE LEAD: the obstacle checker below (AnalyticObstacles) is an interim stand-in until
//! include/sbmpo/spacecraft/fcl_environment.hpp and mesh_io.hpp land; swap it for the FCL
//! environment (or the whole body for the rendezvous.hpp facade) here and nowhere else. It is
//! conservative: the chaser is its bounding sphere (half its box diagonal) plus clearance_m, a
//! mesh is its axis-aligned bounding box (in the mesh frame), and an edge is checked at points
//! along the cubic Hermite curve through its end states, at most half that radius apart.

#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sbmpo/planner.hpp"
#include "sbmpo/rng.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/costs.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/heuristics.hpp"
#include "sbmpo/spacecraft/model.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::cli {

namespace {

namespace sc = sbmpo::spacecraft;

//! Vertex bounding box of an OBJ or STL (ASCII or binary) file, in the file's units. Returns
//! false when no vertex could be read. Interim: mesh_io.hpp will own mesh reading.
bool mesh_bounds(const std::string& path, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  lo->setConstant(std::numeric_limits<double>::infinity());
  hi->setConstant(-std::numeric_limits<double>::infinity());
  bool any = false;
  auto add = [&](const Eigen::Vector3d& p) {
    if (!p.allFinite()) return;
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
    any = true;
  };
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool stl = lower.size() > 4 && lower.compare(lower.size() - 4, 4, ".stl") == 0;
  if (stl && data.size() >= 84 && data.compare(0, 5, "solid") != 0) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (84 + static_cast<std::size_t>(n) * 50 > data.size()) return false;
    for (std::uint32_t t = 0; t < n; ++t)
      for (int v = 0; v < 3; ++v) {
        float f[3];
        std::memcpy(f, data.data() + 84 + t * 50 + 12 + v * 12, 12);
        add(Eigen::Vector3d(f[0], f[1], f[2]));
      }
    return any;
  }
  std::istringstream ls(data);
  std::string line;
  while (std::getline(ls, line)) {
    std::istringstream w(line);
    std::string tag;
    w >> tag;
    if (tag == "v" || tag == "vertex") {
      Eigen::Vector3d p;
      if (w >> p[0] >> p[1] >> p[2]) add(p);
    }
  }
  return any;
}

//! Interim obstacle environment (see the file comment). Meets the Checker interface of
//! sc::SpacecraftModel; holds its data by pointer so the model stays cheap to copy.
struct AnalyticObstacles {
  struct Data {
    std::vector<Obstacle> shapes;  //!< spheres, boxes, cylinders (meshes as boxes)
    double radius_m = 0.0;         //!< chaser bounding sphere + clearance
    double brake_mps2 = 0.0;       //!< eq. (10) deceleration: the smallest per-axis bound
    bool imminent = true;
  };
  const Data* d = nullptr;

  bool point_free(const Eigen::Vector3d& p) const noexcept {
    for (const Obstacle& o : d->shapes)
      if (signed_distance(o, p) <= d->radius_m) return false;
    return true;
  }
  bool state_valid(const sc::State& x) const noexcept {
    return point_free(x.segment<3>(sc::kPos));
  }
  bool edge_valid(const sc::State& from, const sc::State& to, double dt_s) const noexcept {
    const Eigen::Vector3d p0 = from.segment<3>(sc::kPos), p1 = to.segment<3>(sc::kPos);
    const Eigen::Vector3d m0 = dt_s * from.segment<3>(sc::kVel), m1 = dt_s * to.segment<3>(sc::kVel);
    const double reach = (p1 - p0).norm() + 0.25 * (m0.norm() + m1.norm());
    const int n = std::min(1000, 1 + static_cast<int>(std::ceil(reach / (0.5 * d->radius_m))));
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n, s2 = s * s, s3 = s2 * s;
      const Eigen::Vector3d p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                                (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
      if (!point_free(p)) return false;
    }
    if (!d->imminent) return true;
    // Eq. (10): the speed toward each obstacle must allow stopping before it, v <= sqrt(2 a d).
    const Eigen::Vector3d v = to.segment<3>(sc::kVel);
    for (const Obstacle& o : d->shapes) {
      const double free_m = signed_distance(o, p1) - d->radius_m;
      const double h = 1e-6;
      Eigen::Vector3d g;
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[i] = h;
        g[i] = signed_distance(o, p1 + e) - signed_distance(o, p1 - e);
      }
      const double gn = g.norm();
      if (!(gn > 0.0)) continue;
      const double toward = -v.dot(g) / gn;
      if (toward > 0.0 && toward * toward > 2.0 * d->brake_mps2 * std::max(free_m, 0.0))
        return false;
    }
    return true;
  }
};

//! Bang-bang corners of the control box, one random corner per sample (seeded).
class RandomCornerSampler {
 public:
  RandomCornerSampler(const sc::Control& lo, const sc::Control& hi) : lo_(lo), hi_(hi) {}
  void reset(std::uint64_t seed) noexcept { rng_.reseed(seed); }
  void operator()(const sc::State&, std::uint32_t, int, int, sc::Control& out) noexcept {
    for (int i = 0; i < 6; ++i) out[i] = rng_.uniform01() < 0.5 ? lo_[i] : hi_[i];
  }

 private:
  sc::Control lo_, hi_;
  sbmpo::Rng rng_{1};
};

//! h = 0: uniform-cost search (min_fuel has no heuristic yet, see spacecraft/costs.hpp).
struct ZeroHeuristic {
  double operator()(const sc::State&) const noexcept { return 0.0; }
};

sc::SpacecraftParams to_params(const SpacecraftSpec& s) {
  sc::SpacecraftParams p;
  p.mass_kg = s.mass_kg;
  p.inertia_kgm2 = s.inertia_kgm2;
  p.size_m = s.size_m;
  p.max_thrust_N = s.max_thrust_N;
  p.max_torque_Nm = s.max_torque_Nm;
  return p;
}

sbmpo::Params to_planner_params(const PlannerSettings& ps) {
  sbmpo::Params p;
  p.step_s = ps.step_s;
  p.samples_per_expansion = ps.samples_per_expansion;
  p.seed = ps.seed;
  p.max_iterations = ps.max_iterations;
  p.max_nodes = ps.max_nodes;
  p.time_budget_s = ps.time_budget_s;
  p.heuristic_weight = ps.heuristic_weight;
  p.goal_check_on_generation = ps.goal_check_on_generation;
  int slot = 0;
  for (int i = 0; i < 3; ++i) p.grid(slot++, sc::kPos + i, ps.grid_position_m);
  for (int i = 0; i < 3; ++i) p.grid(slot++, sc::kVel + i, ps.grid_velocity_mps);
  // A rotation by theta moves the quaternion components by about theta / 2.
  for (int i = 0; i < 4; ++i) p.grid(slot++, sc::kQuat + i, 0.5 * ps.grid_attitude_rad);
  for (int i = 0; i < 3; ++i) p.grid(slot++, sc::kOmega + i, ps.grid_angular_velocity_radps);
  return p;
}

struct Context {
  const Scenario* s;
  sc::SpacecraftParams params;
  AnalyticObstacles::Data env;
  sc::GoalRegion goal;
  sc::State start;
  sc::Control lo, hi;
  const ProgressFn* progress;
};

void progress_trampoline(const sbmpo::Progress& p, void* user) {
  const ProgressFn* fn = static_cast<const ProgressFn*>(user);
  if (fn != nullptr && *fn)
    (*fn)(ProgressInfo{p.iterations, p.nodes, p.best_heuristic, p.elapsed_s});
}

template <class Heuristic, class Cost, class Sampler>
PlanOutcome plan_with(const Context& c, Heuristic h, Cost cost, Sampler sampler) {
  using Model = sc::SpacecraftModel<AnalyticObstacles>;
  Model model(c.params, AnalyticObstacles{&c.env});
  using P = sbmpo::Planner<sc::State, sc::Control, Model, Heuristic, sc::GoalRegion, Cost, Sampler>;
  auto planner = std::make_unique<P>(model, h, cost, sampler, to_planner_params(c.s->planner));
  PlanOutcome out;
  if (planner->invalid_parameter() != nullptr) {
    out.status = "invalid_parameters";
    out.invalid_input = true;
    out.error_key_path = "planner";
    out.error_message = std::string("the planner rejects parameter '") +
                        planner->invalid_parameter() + "'";
    return out;
  }
  if (c.progress != nullptr && *c.progress)
    planner->set_progress_callback(&progress_trampoline, const_cast<ProgressFn*>(c.progress), 256);
  const auto& r = planner->plan(c.start, c.goal);
  out.status = sbmpo::to_string(r.status);
  out.solved = r.solved();
  out.cost = r.cost;
  out.iterations = r.iterations;
  out.nodes = r.nodes;
  out.planning_time_s = r.planning_time_s;
  if (r.status == sbmpo::Status::InvalidStart) {
    out.invalid_input = true;
    out.error_key_path = "start";
    out.error_message =
        "the planner rejects the start state: it is within the chaser's bounding sphere plus "
        "clearance_m (" + std::to_string(c.env.radius_m) + " m) of an obstacle";
    return out;
  }
  if (r.status == sbmpo::Status::InvalidParameters) {
    out.invalid_input = true;
    out.error_key_path = "planner";
    out.error_message = std::string("the planner rejects parameter '") +
                        (r.invalid_parameter ? r.invalid_parameter : "?") + "'";
    return out;
  }
  out.trajectory.times_s = r.times_s;
  out.trajectory.states.assign(r.states.begin(), r.states.end());
  out.trajectory.controls.assign(r.controls.begin(), r.controls.end());
  return out;
}

template <class Heuristic, class Cost>
PlanOutcome plan_with_sampler(const Context& c, Heuristic h, Cost cost) {
  const PlannerSettings& ps = c.s->planner;
  switch (ps.sampler) {
    case SamplerKind::Uniform:
      return plan_with(c, h, cost, sbmpo::UniformBoxSampler<sc::Control>(c.lo, c.hi));
    case SamplerKind::Halton:
      return plan_with(c, h, cost, sbmpo::HaltonSampler<sc::Control>(c.lo, c.hi));
    case SamplerKind::CornersUniform:
      return plan_with(c, h, cost,
                       sbmpo::CompositeSampler<RandomCornerSampler,
                                               sbmpo::UniformBoxSampler<sc::Control>>(
                           RandomCornerSampler(c.lo, c.hi),
                           sbmpo::UniformBoxSampler<sc::Control>(c.lo, c.hi), ps.corner_samples));
  }
  return {};
}

Context make_context(const Scenario& s, const ProgressFn* progress) {
  Context c;
  c.s = &s;
  c.progress = progress;
  c.params = to_params(s.spacecraft);
  c.env.radius_m = 0.5 * s.spacecraft.size_m.norm() + s.planner.clearance_m;
  c.env.brake_mps2 = (s.spacecraft.max_thrust_N / s.spacecraft.mass_kg).minCoeff();
  c.env.imminent = s.planner.imminent_collision;
  for (const Obstacle& o : s.obstacles) {
    if (o.kind != Obstacle::Kind::Mesh) {
      c.env.shapes.push_back(o);
      continue;
    }
    Eigen::Vector3d lo, hi;
    if (!mesh_bounds(o.mesh_path, &lo, &hi)) continue;  // the parser checked readability
    Obstacle box = o;
    box.kind = Obstacle::Kind::Box;
    box.size_m = (hi - lo).cwiseMax(1e-9) * o.scale;
    box.center_m = o.center_m + o.attitude * (0.5 * (lo + hi) * o.scale);
    c.env.shapes.push_back(box);
  }
  c.goal.position_m = s.goal.position_m;
  c.goal.velocity_mps = s.goal.velocity_mps;
  c.goal.attitude = sc::Quat(s.goal.attitude.w(), s.goal.attitude.x(), s.goal.attitude.y(),
                             s.goal.attitude.z());
  c.goal.angular_velocity_radps = s.goal.angular_velocity_radps;
  c.goal.tolerance.position_m = s.tolerance.position_m;
  c.goal.tolerance.velocity_mps = s.tolerance.velocity_mps;
  c.goal.tolerance.attitude_rad = s.tolerance.attitude_rad;
  c.goal.tolerance.angular_velocity_radps = s.tolerance.angular_velocity_radps;
  c.start = s.start.vector();
  c.hi << s.spacecraft.max_thrust_N, s.spacecraft.max_torque_Nm;
  c.lo = -c.hi;
  return c;
}

}  // namespace

PlanOutcome run_plan(const Scenario& s, const ProgressFn& progress) {
  const Context c = make_context(s, &progress);
  switch (s.planner.objective) {
    case Objective::MinTime:
      return plan_with_sampler(c, sc::MinTimeHeuristic(c.params, c.goal), sc::ElapsedTimeCost{});
    case Objective::MinDistance:
      return plan_with_sampler(c, sc::MinDistanceHeuristic(c.params, c.goal), sc::PathLengthCost{});
    case Objective::MinFuel:
      return plan_with_sampler(c, ZeroHeuristic{}, sc::DeltaVCost(s.spacecraft.mass_kg));
  }
  return {};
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
