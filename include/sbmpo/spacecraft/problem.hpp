#pragma once
//! @file problem.hpp
//! One rendezvous problem, whole: the chaser, its start, the goal, the dynamics, the obstacles,
//! the approach rules and the planner settings. It is the one value type that travels from the
//! YAML reader (io/) to the planner facade (rendezvous.hpp) and on to the output writers.
//!
//! Units are SI in every field (m, m/s, rad, rad/s, kg, N, N m), whatever unit a YAML key names.
//! Frames (state.hpp): positions and velocities in the target frame T, quaternions body (or
//! obstacle) to T, scalar first, angular velocities in the body frame.
//!
//! `validate()` names the first offending field by its path as the YAML writes it, e.g.
//! `spacecraft.mass`, `goal.tolerance.position`, `obstacles[2].radius`, `planner.step_s`.
//! Building a Problem allocates (strings, vectors); planning it does not.

#include <cmath>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/constraints/approach.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/kinds.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Which relative-motion model the problem is flown in (dynamics/).
struct DynamicsChoice {
  enum class Model {
    FreeSpace,  //!< inertial target frame (the paper's), dynamics/free_space.hpp
    Hcw,        //!< Hill-Clohessy-Wiltshire, circular orbit, dynamics/hcw.hpp
  } model = Model::FreeSpace;
  double mean_motion_radps = 0.0;  //!< Hcw: the target's orbital rate n, rad/s (> 0)
  bool gravity_gradient = false;   //!< Hcw: apply the gravity-gradient torque

  const char* validate() const noexcept {
    if (model == Model::Hcw) {
      if (!limits::mean_motion_ok(mean_motion_radps)) return "mean_motion_rad_s";  // limits.hpp
    }
    return nullptr;
  }
};

//! Earth's gravitational parameter, km^3/s^2, and equatorial radius, km (WGS-84 / EGM-96).
inline constexpr double kEarthMuKm3ps2 = 398600.4418;
inline constexpr double kEarthRadiusKm = 6378.137;

//! Mean motion (rad/s) of a circular Earth orbit at `altitude_km` above the equatorial radius.
inline double mean_motion_for_altitude_radps(double altitude_km) noexcept {
  const double a = kEarthRadiusKm + altitude_km;
  return std::sqrt(kEarthMuKm3ps2 / (a * a * a));
}

//! Every obstacle kind a Problem can hold: one file per kind in constraints/obstacles/, listed in
//! obstacles/kinds.hpp (Sphere, Box, Cylinder, Mesh, in that order).
using ObstacleShape = obstacles::SpecVariant<obstacles::Kinds>::type;

//! One obstacle: its shape, and whether it is part of the target's body (checked without the
//! clearance margin while the chaser is inside the approach corridor, so that it can dock).
struct Obstacle {
  ObstacleShape shape;
  bool target_body = false;

  const char* kind_name() const noexcept {
    return std::visit([](const auto& s) noexcept { return std::decay_t<decltype(s)>::kName; },
                      shape);
  }
};

//! A sphere that contains the obstacle (target frame): centre and radius, m.
struct BoundingSphere {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
inline BoundingSphere bounding_sphere(const ObstacleShape& shape) noexcept {
  struct Visit {
    BoundingSphere operator()(const obstacles::Sphere& o) const noexcept { return {o.center_m, o.radius_m}; }
    BoundingSphere operator()(const obstacles::Box& o) const noexcept { return {o.center_m, 0.5 * o.size_m.norm()}; }
    BoundingSphere operator()(const obstacles::Cylinder& o) const noexcept {
      return {o.center_m, std::hypot(o.radius_m, 0.5 * o.length_m)};
    }
    BoundingSphere operator()(const obstacles::Mesh& o) const noexcept {
      double r = 0.0;
      if (o.triangles)
        for (const Eigen::Vector3d& v : o.triangles->vertices) r = std::fmax(r, v.norm());
      return {o.position_m, o.scale * r};  // about the mesh origin: any attitude
    }
  };
  return std::visit(Visit{}, shape);
}

//! What validate() reports: empty field when the problem is usable.
struct ProblemError {
  std::string field;    //!< YAML path of the offending field, e.g. "obstacles[2].radius"
  std::string message;  //!< what is wrong with it
  explicit operator bool() const noexcept { return !field.empty(); }
};

struct Problem {
  std::string name;                   //!< for summaries and messages
  SpacecraftParams spacecraft;        //!< the chaser; defaults: the paper's Table 2
  State start = State::Zero();        //!< r, v, q (body to T), omega (body)
  GoalRegion goal;                    //!< goal state and tolerances
  DynamicsChoice dynamics;
  std::vector<Obstacle> obstacles;
  ApproachRules approach;
  RendezvousSettings planner;

  Problem() { start[kQuat] = 1.0; }

  //! The first unusable field, or an empty ProblemError. Checks ranges and finiteness of every
  //! field; whether the start lies inside an obstacle is the planner's to say (InvalidStart).
  ProblemError validate() const;
};

namespace detail::problem {

inline ProblemError bad(std::string field, std::string message) {
  return ProblemError{std::move(field), std::move(message)};
}

inline bool finite_positive(double v) noexcept { return v > 0.0 && std::isfinite(v); }

//! The start and goal states: finite, a unit quaternion, and speeds a chaser can have.
inline ProblemError check_state(const std::string& where, const State& x) {
  if (!x.segment<3>(kPos).allFinite()) return bad(where + ".position", "must be finite");
  if (!x.segment<3>(kVel).allFinite()) return bad(where + ".velocity", "must be finite");
  if (!x.segment<4>(kQuat).allFinite() || std::fabs(x.segment<4>(kQuat).norm() - 1.0) > 1e-9)
    return bad(where + ".attitude", "must be a unit quaternion");
  if (!x.segment<3>(kOmega).allFinite()) return bad(where + ".angular_velocity", "must be finite");
  // Beyond these the double-precision model loses every digit that matters: refuse them.
  if (x.segment<3>(kPos).cwiseAbs().maxCoeff() > 1e8)
    return bad(where + ".position", "is farther than 1e8 m from the target");
  if (x.segment<3>(kVel).norm() > 1e4)
    return bad(where + ".velocity", "is faster than 1e4 m/s relative to the target");
  if (x.segment<3>(kOmega).norm() > 10.0)
    return bad(where + ".angular_velocity", "is faster than 10 rad/s");
  return {};
}

}  // namespace detail::problem

inline ProblemError Problem::validate() const {
  using detail::problem::bad;
  using detail::problem::finite_positive;
  if (const char* f = spacecraft.validate()) {
    const std::string field = f;
    const std::string key = field == "mass_kg"         ? "mass"
                            : field == "inertia_kgm2"  ? "inertia"
                            : field == "size_m"        ? "size"
                            : field == "max_thrust_N"  ? "max_thrust"
                            : field == "max_torque_Nm" ? "max_torque"
                                                       : field;
    return bad("spacecraft." + key, "is not usable (see the spacecraft limits in the README)");
  }
  // Extremes that are finite but leave no usable precision.
  if (spacecraft.mass_kg < 1e-6 || spacecraft.mass_kg > 1e9)
    return bad("spacecraft.mass", "must be between 1e-6 and 1e9 kg");
  if (spacecraft.inertia_kgm2.cwiseAbs().maxCoeff() > 1e12 ||
      spacecraft.inertia_kgm2.diagonal().minCoeff() < 1e-9)
    return bad("spacecraft.inertia", "principal moments must be between 1e-9 and 1e12 kg m^2");
  if (spacecraft.size_m.maxCoeff() > 1e4 || spacecraft.size_m.minCoeff() < 1e-4)
    return bad("spacecraft.size", "edges must be between 1e-4 and 1e4 m");
  if (ProblemError e = detail::problem::check_state("start", start)) return e;
  if (ProblemError e = detail::problem::check_state("goal", goal.state())) return e;
  const auto& tol = goal.tolerance;
  if (!finite_positive(tol.position_m)) return bad("goal.tolerance.position", "must be positive");
  if (!finite_positive(tol.velocity_mps)) return bad("goal.tolerance.velocity", "must be positive");
  if (!finite_positive(tol.attitude_rad) || tol.attitude_rad > 3.14159265358979323846)
    return bad("goal.tolerance.attitude_deg", "must be in (0, 180] deg");
  if (!finite_positive(tol.angular_velocity_radps))
    return bad("goal.tolerance.angular_velocity_deg_s", "must be positive");
  if (const char* f = dynamics.validate())
    return bad(std::string("dynamics.") + f, "must be an orbital rate in [1e-6, 0.01] rad/s");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const char* f = std::visit([](const auto& s) noexcept { return s.validate(); }, o.shape);
    if (f != nullptr)
      return bad("obstacles[" + std::to_string(i) + "]." + o.kind_name() + "." + f,
                 "is not usable");
  }
  if (const char* f = approach.validate()) return bad(std::string("approach.") + f, "is not usable");
  const RendezvousSettings& s = planner;
  if (!finite_positive(s.step_s) || s.step_s > 1e4)
    return bad("planner.step_s", "must be in (0, 1e4] s");
  if (s.samples_per_expansion < 1 || s.samples_per_expansion > 4096)
    return bad("planner.samples_per_expansion", "must be between 1 and 4096");
  if (s.corner_samples < 0) return bad("planner.corner_samples", "must be >= 0");
  if (s.max_iterations < 1) return bad("planner.max_iterations", "must be >= 1");
  if (s.max_nodes < 2) return bad("planner.max_nodes", "must be >= 2");
  if (!(s.time_budget_s >= 0.0) || !std::isfinite(s.time_budget_s))
    return bad("planner.time_budget_s", "must be >= 0 (0: no budget)");
  if (!(s.heuristic_weight >= 0.0) || !std::isfinite(s.heuristic_weight) || s.heuristic_weight > 1e3)
    return bad("planner.heuristic_weight", "must be in [0, 1000]");
  // Grid cells: a denormal or tiny cell makes every state its own cell (no pruning at all).
  if (!(s.grid_position_m >= 1e-6) || !std::isfinite(s.grid_position_m))
    return bad("planner.grid.position_m", "must be >= 1e-6 m");
  if (!(s.grid_velocity_mps >= 1e-9) || !std::isfinite(s.grid_velocity_mps))
    return bad("planner.grid.velocity_mps", "must be >= 1e-9 m/s");
  if (!(s.grid_quaternion >= 1e-9) || !std::isfinite(s.grid_quaternion))
    return bad("planner.grid.attitude_deg", "must be >= 1e-7 deg");
  if (!(s.grid_angular_velocity_radps >= 1e-9) || !std::isfinite(s.grid_angular_velocity_radps))
    return bad("planner.grid.angular_velocity_deg_s", "must be >= 6e-8 deg/s");
  if (s.connect_every < 0) return bad("planner.connect_every", "must be >= 0");
  if (s.improve_iterations < 0) return bad("planner.improve_iterations", "must be >= 0");
  if (!(s.improve_gap >= 0.0) || !std::isfinite(s.improve_gap)) return bad("planner.improve_gap", "must be finite and >= 0");
  if (!(s.final_weight >= 0.0) || !std::isfinite(s.final_weight) || s.final_weight > 1e3)
    return bad("planner.final_weight", "must be in [0, 1000]");
  if (!(s.clearance_m >= 0.0) || !std::isfinite(s.clearance_m))
    return bad("planner.clearance_m", "must be >= 0 m");
  if (s.model.substeps < 1 || s.model.substeps > 4096)
    return bad("planner.substeps", "must be between 1 and 4096");
  return {};
}

}  // namespace sbmpo::spacecraft
