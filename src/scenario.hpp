#pragma once
//! @file scenario.hpp
//! The sbmpo-plan scenario: a YAML file parsed and validated into a plain `Scenario`.
//!
//! Everything is SI inside a Scenario (m, m/s, rad, rad/s, kg, N, N m), whatever unit the YAML
//! key names (`attitude_euler_deg`, `angular_velocity_deg_s`, ... are converted on reading).
//! Frames follow include/sbmpo/spacecraft/state.hpp: positions and velocities in the target
//! frame T, angular velocities in the body frame B, quaternions rotate body vectors into T.
//!
//! Every error is a `ScenarioError` carrying the file, the key path (`obstacles[3].sphere.radius`)
//! and a message; `ScenarioError::what()` is the single stderr line `FILE: KEYPATH: MESSAGE`
//! (`FILE:LINE:COL: MESSAGE` for YAML syntax errors).

#include <Eigen/Core>

#include "sbmpo/spacecraft/rendezvous.hpp"
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sbmpo::cli {

//! A scenario that cannot be planned: file, key path and message, formatted on one line.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key_path, std::string message, int line = 0,
                int column = 0);
  const std::string& file() const noexcept { return file_; }
  const std::string& key_path() const noexcept { return key_path_; }
  const std::string& message() const noexcept { return message_; }
  int line() const noexcept { return line_; }      //!< 1-based; 0 when not a syntax error
  int column() const noexcept { return column_; }  //!< 1-based; 0 when not a syntax error

 private:
  std::string file_, key_path_, message_;
  int line_, column_;
};

//! The library's enums (sbmpo/spacecraft/rendezvous.hpp), named as the YAML names them.
using Objective = spacecraft::Objective;
using SamplerKind = spacecraft::SamplerKind;

const char* to_string(Objective o) noexcept;
const char* to_string(SamplerKind s) noexcept;

//! The spacecraft (chaser), defaults = the paper's Table 2.
struct SpacecraftSpec {
  double mass_kg = 100.0;
  Eigen::Matrix3d inertia_kgm2 = Eigen::Vector3d(16.67, 16.67, 16.67).asDiagonal();
  Eigen::Vector3d size_m{1.0, 1.0, 1.0};             //!< box edge lengths, body axes
  Eigen::Vector3d max_thrust_N{1.0, 1.0, 1.0};       //!< |u_i| <= max_thrust_N[i], body axes
  Eigen::Vector3d max_torque_Nm{0.055, 0.055, 0.055};//!< |tau_i| <= max_torque_Nm[i], body axes
};

//! A full 6-DOF state as the user gave it (SI, see the file comment).
struct StateSpec {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();        //!< r_T
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();      //!< v_T
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();//!< body -> target, unit
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  //!< omega_B
  //! The 13-vector of state.hpp: r, v, q (w, x, y, z), omega.
  Eigen::Matrix<double, 13, 1> vector() const;
};

//! Half-widths of the goal region around `Scenario::goal`.
struct GoalTolerance {
  double position_m = spacecraft::standard_tolerance().position_m;
  double velocity_mps = spacecraft::standard_tolerance().velocity_mps;
  double attitude_rad = spacecraft::standard_tolerance().attitude_rad;
  double angular_velocity_radps = spacecraft::standard_tolerance().angular_velocity_radps;
};

//! One obstacle. Which fields matter depends on `kind`.
struct Obstacle {
  enum class Kind { Sphere, Box, Cylinder, Mesh };
  Kind kind = Kind::Sphere;
  std::string key_path;                    //!< e.g. "obstacles[3].sphere", for messages
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  //!< centre (mesh: its origin), target frame
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  //!< obstacle -> target frame
  double radius_m = 0.0;                   //!< sphere, cylinder
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  //!< box edge lengths, obstacle axes
  double length_m = 0.0;                   //!< cylinder, along its local z axis
  std::string mesh_file;                   //!< mesh: path as written in the YAML
  std::string mesh_path;                   //!< mesh: resolved against the scenario's directory
  double scale = 1.0;                      //!< mesh: uniform scale applied before the pose
};

const char* to_string(Obstacle::Kind k) noexcept;

//! The defaults the CLI adds to the library's (spacecraft::RendezvousSettings{} holds the rest).
struct PlannerDefaults {
  static constexpr double time_budget_s = 60.0;   //!< wall clock; 0 = none (the library: none)
  //! eq. (10): reject sampled vertices that approach an obstacle faster than sqrt(2 a d).
  static constexpr bool imminent_collision = true;
  static constexpr double clearance_m = 0.5;      //!< margin kept around every obstacle, m
};

//! The `planner:` block: the library's RendezvousSettings (everything the planner itself takes,
//! with the library's defaults) plus what the CLI sets up around it, the obstacle environment's
//! clearance and eq. (10) switch. The only default that differs is the wall-clock budget.
struct PlannerSettings : spacecraft::RendezvousSettings {
  PlannerSettings() { time_budget_s = PlannerDefaults::time_budget_s; }
  bool imminent_collision = PlannerDefaults::imminent_collision;
  double clearance_m = PlannerDefaults::clearance_m;
};

struct Scenario {
  std::string file;       //!< the scenario file as given on the command line
  std::string directory;  //!< its directory; relative mesh paths are resolved against it
  std::string name;       //!< `name:`, or the file's stem
  SpacecraftSpec spacecraft;
  StateSpec start;
  StateSpec goal;
  GoalTolerance tolerance;
  std::vector<Obstacle> obstacles;
  PlannerSettings planner;
};

//! Optional hook for checks the parser cannot do analytically: return true when a spacecraft
//! box of edge lengths `size_m` at `position_m` (attitude ignored: pass the worst case) collides
//! with the mesh obstacle `o` inflated by `clearance_m`. The lead wires the FCL test here.
using MeshCollisionHook = std::function<bool(const Obstacle& o, const Eigen::Vector3d& position_m,
                                             const Eigen::Vector3d& size_m, double clearance_m)>;

struct ParseOptions {
  MeshCollisionHook mesh_collides;  //!< empty: start/goal against meshes are not checked
};

//! Read, parse and validate a scenario file. Throws ScenarioError on every problem (and only
//! ScenarioError). The checks are listed in the README and in scenario.cpp.
Scenario load_scenario(const std::string& path, const ParseOptions& options = {});

//! The same from YAML text; `file` names it in messages and `directory` resolves mesh paths.
Scenario parse_scenario(const std::string& yaml_text, const std::string& file,
                        const std::string& directory, const ParseOptions& options = {});

//! Levenshtein distance, exposed for tests.
std::size_t edit_distance(const std::string& a, const std::string& b);

//! Quaternion from yaw, pitch, roll [rad], intrinsic Z-Y-X: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond quaternion_from_euler_zyx(double yaw_rad, double pitch_rad, double roll_rad);

//! Signed distance [m] from point `p` (target frame) to the surface of a sphere, box or cylinder
//! obstacle: negative inside. Meshes are not handled here (returns +infinity).
double signed_distance(const Obstacle& o, const Eigen::Vector3d& p);

}  // namespace sbmpo::cli
