#pragma once
//! @file rendezvous_problem.hpp
//! The 6-DOF rendezvous problems the benchmarks plan, and how sbmpo plans them. This is the one
//! place where the bench programs touch the spacecraft headers (the RendezvousPlanner facade and
//! ObstacleField), so a change there is absorbed here.
//!
//! The scenarios mirror examples/scenarios/paper-uncluttered.yaml and paper-cluttered.yaml
//! (the same start, goal, tolerances, spheres and planner settings), written out here so the
//! benchmarks need no YAML parser:
//!   (a) section IV start (-101.0, -87.5, -111.2) m at rest, yaw/pitch/roll (-45, -25, 0) deg,
//!       goal at the origin at rest and aligned; no obstacles; minimum path length.
//!   (b) the same with the 7 spheres of sc::paper_clutter(seed) (layout 1 is
//!       paper-cluttered.yaml); minimum time.
//! Goal tolerances: the CLI's defaults, 1 m, 0.05 m/s, 5 deg, 0.5 deg/s. Planner: the library's
//! defaults (RendezvousSettings{}), which the CLI uses too. Obstacles: ObstacleField with the
//! CLI's 0.5 m clearance margin and eq. (10) on (both the CLI's defaults).
//!
//! OMPL gets exactly this model (same RK4 step) and this checker; see compare.cpp.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sbmpo/rng.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace bench {

namespace sc = sbmpo::spacecraft;

struct Sphere {
  Eigen::Vector3d centre_m;  //!< target frame
  double radius_m;
};

using Env = sc::ObstacleField;
using Model = sc::SpacecraftModel<Env>;

struct Rendezvous {
  std::string name;
  sc::SpacecraftParams vehicle;  //!< Table 2
  sc::State start;
  sc::GoalRegion goal;
  std::vector<Sphere> spheres;
  sc::RendezvousSettings settings;
  double clearance_m = 0.5;
  bool imminent_collision = true;
};

constexpr double kDeg = 3.14159265358979323846 / 180.0;

//! Start state of section IV, or the same direction and attitude at `distance_m` from the goal.
inline sc::State paper_start(double distance_m = 0.0) {
  sc::State x = sc::paper_start_state();
  if (distance_m > 0.0) {
    const Eigen::Vector3d r = x.segment<3>(sc::kPos);
    x.segment<3>(sc::kPos) = r * (distance_m / r.norm());
  }
  return x;
}

//! The CLI's default goal: the origin, at rest, aligned, within 1 m, 0.05 m/s, 5 deg, 0.5 deg/s.
inline sc::GoalRegion paper_goal() { return sc::paper_goal(sc::standard_tolerance()); }

//! Docking grade: 0.1 m, 0.01 m/s, 1 deg, 0.01 deg/s.
inline sc::GoalRegion docking_goal() { return sc::paper_goal(sc::docking_tolerance()); }

//! The library's (and the CLI's) default planner settings with the given objective.
inline sc::RendezvousSettings paper_settings(sc::Objective objective) {
  sc::RendezvousSettings s;
  s.objective = objective;
  return s;
}

//! Clutter layout `seed` of the paper's case (b) (sc::paper_clutter; seed 1 is
//! examples/scenarios/paper-cluttered.yaml).
inline std::vector<Sphere> paper_spheres(std::uint64_t seed = 1) {
  std::vector<Sphere> out;
  for (const auto& b : sc::paper_clutter(seed)) out.push_back({b.center_m, b.radius_m});
  return out;
}

//! `count` spheres in the corridor from `from` to `to` (the scaling sweep): centres at 10-90 %
//! of the way, within `lateral_m` of the line, radius in [r_min, r_max]; a draw is rejected when
//! its surface comes within 6 m of either end. Deterministic for a given seed.
inline std::vector<Sphere> corridor_spheres(int count, std::uint64_t seed, const Eigen::Vector3d& from,
                                            const Eigen::Vector3d& to, double lateral_m = 15.0,
                                            double r_min = 1.5, double r_max = 4.0) {
  std::vector<Sphere> out;
  sbmpo::Rng rng(seed);
  const Eigen::Vector3d axis = (to - from).normalized();
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  const double len = (to - from).norm();
  for (int guard = 0; static_cast<int>(out.size()) < count && guard < 100000; ++guard) {
    const double t = 0.1 + 0.8 * rng.uniform01();
    const double ang = 6.283185307179586 * rng.uniform01();
    const double rad = lateral_m * std::sqrt(rng.uniform01());
    const double r = r_min + (r_max - r_min) * rng.uniform01();
    const Eigen::Vector3d c = from + t * len * axis + rad * (std::cos(ang) * u + std::sin(ang) * w);
    if ((c - from).norm() < r + 6.0 || (c - to).norm() < r + 6.0) continue;
    out.push_back({c, r});
  }
  return out;
}

inline Rendezvous scenario_a() {
  Rendezvous s;
  s.name = "a_uncluttered_min_distance";
  s.start = paper_start();
  s.goal = paper_goal();
  s.settings = paper_settings(sc::Objective::MinDistance);
  return s;
}

inline Rendezvous scenario_b(std::uint64_t layout = 1) {
  Rendezvous s;
  s.name = "b_cluttered_min_time";
  s.start = paper_start();
  s.goal = paper_goal();
  s.spheres = paper_spheres(layout);
  s.settings = paper_settings(sc::Objective::MinTime);
  return s;
}

//! The obstacle checker of scenario `s` (a handle: copies share the obstacles).
inline Env environment_for(const Rendezvous& s) {
  std::vector<sc::Obstacle> obstacles;
  obstacles.resize(s.spheres.size());
  for (std::size_t i = 0; i < s.spheres.size(); ++i)
    obstacles[i].shape.emplace<sc::obstacles::Sphere>(sc::obstacles::Sphere{s.spheres[i].centre_m, s.spheres[i].radius_m});
  sc::ObstacleFieldOptions o;
  o.spacecraft = s.vehicle;
  o.clearance_margin_m = s.clearance_m;
  o.imminent_collision = s.imminent_collision;
  Env env;
  (void)env.build(obstacles, o);
  return env;
}

//! The model sbmpo plans with, for other planners to propagate with.
inline Model model_for(const Rendezvous& s) {
  return Model(s.vehicle, environment_for(s), s.settings.model);
}

//! Control box of Table 2: body thrust (N) then torque (N m).
inline void control_box(const sc::SpacecraftParams& p, sc::Control& lo, sc::Control& hi) {
  hi.segment<3>(sc::kThrust) = p.max_thrust_N;
  hi.segment<3>(sc::kTorque) = p.max_torque_Nm;
  lo = -hi;
}

//! What one sbmpo run reports.
struct SbmpoRun {
  bool solved = false;
  const char* status = "";
  double time_s = 0.0;
  double cost = 0.0;           //!< m (MinDistance) or s (MinTime)
  double path_length_m = 0.0;  //!< sum of chords
  double duration_s = 0.0;
  std::int64_t nodes = 0, iterations = 0;
  int connected_segments = 0;
  sc::GoalErrors errors;
};

//! A configured facade for scenario `s` (allocation happens here, not in plan()).
class SbmpoRendezvous {
 public:
  explicit SbmpoRendezvous(const Rendezvous& s) : s_(s) {
    planner_ = std::make_unique<sc::RendezvousPlanner<Env>>();
    ok_ = planner_->configure(s.vehicle, s.goal, environment_for(s), s.settings) ==
          sbmpo::Status::Ok;
    set_hints();
  }
  //! The spheres as the sampler's detour hints, inflated for the chaser and the margin.
  void set_hints() {
    std::vector<sc::GuidanceHint> hints;
    const double inflate = 0.5 * s_.vehicle.size_m.norm() + s_.clearance_m;
    for (const Sphere& b : s_.spheres) hints.push_back({b.centre_m, b.radius_m + inflate});
    planner_->set_obstacle_hints(hints);
    std::vector<sc::Obstacle> obstacles(s_.spheres.size());  // the obstacle-aware heuristic's (if on)
    for (std::size_t i = 0; i < s_.spheres.size(); ++i)
      obstacles[i].shape = sc::obstacles::Sphere{s_.spheres[i].centre_m, s_.spheres[i].radius_m};
    planner_->set_bound_obstacles(obstacles, s_.clearance_m, false);
  }
  //! The obstacle bound's figures of the last plan (nullptr when off).
  const sc::ObstacleBoundStats* bound_stats() const noexcept { return planner_->obstacle_bound_stats(); }
  bool ok() const noexcept { return ok_; }
  const char* invalid_parameter() const noexcept { return planner_->invalid_parameter(); }
  //! Re-configure with another seed / sample count / budget (allocates).
  bool reconfigure(const sc::RendezvousSettings& st) {
    s_.settings = st;
    ok_ = planner_->configure(s_.vehicle, s_.goal, environment_for(s_), st) == sbmpo::Status::Ok;
    set_hints();
    return ok_;
  }
  SbmpoRun plan() {
    const auto& r = planner_->plan(s_.start);
    last_ = &r;
    SbmpoRun out;
    out.solved = r.solved();
    out.status = sbmpo::to_string(r.status);
    out.time_s = r.planning_time_s;
    out.cost = r.cost;
    out.nodes = r.nodes;
    out.iterations = r.iterations;
    out.connected_segments = r.connected_segments;
    const sc::TrajectoryMetrics m = planner_->metrics(r);
    out.path_length_m = m.path_length_m;
    out.duration_s = m.duration_s;
    out.errors = m.final_errors;
    return out;
  }
  const Rendezvous& scenario() const noexcept { return s_; }
  const sc::RendezvousPlanner<Env>::ResultType& last() const noexcept { return *last_; }

 private:
  Rendezvous s_;
  std::unique_ptr<sc::RendezvousPlanner<Env>> planner_;
  const sc::RendezvousPlanner<Env>::ResultType* last_ = nullptr;
  bool ok_ = false;
};

}  // namespace bench
