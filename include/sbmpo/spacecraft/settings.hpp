#pragma once
//! @file settings.hpp
//! What the rendezvous planner minimises and every setting it takes, with its default. Units in
//! the names. The defaults are the tuning measured in bench/RESULTS.md; the YAML `planner:`
//! block names each field as it is named here.

#include <cstdint>
#include <limits>

#include "sbmpo/spacecraft/dynamics/model.hpp"

namespace sbmpo::spacecraft {

//! What the planner minimises; chooses the heuristic, the cost and the connection profile.
enum class Objective {
  MinTime,      //!< elapsed time, s (MinTimeHeuristic)
  MinDistance,  //!< path length, m (MinDistanceHeuristic)
  MinFuel,      //!< delta-v, m/s (sum |u| dt / m)
};

enum class SamplerKind {
  Uniform,         //!< seeded uniform random over the thrust and torque boxes
  Halton,          //!< low-discrepancy, shifted per vertex
  CornersUniform,  //!< the bang-bang corners of the thrust box (torque 0 or a torque corner), then uniform
};

//! Every planner setting, with its default. Units in the names. The defaults are the tuning
//! measured in bench/RESULTS.md (scenario (b): 20 seeded clutter layouts).
struct RendezvousSettings {
  Objective objective = Objective::MinTime;
  double step_s = 5.0;               //!< each sampled edge holds one control this long, s
  int samples_per_expansion = 24;    //!< controls sampled per expanded vertex
  SamplerKind sampler = SamplerKind::CornersUniform;
  int corner_samples = 8;            //!< CornersUniform: how many of the samples are corners
  std::uint64_t seed = 1;
  double grid_position_m = 2.0;      //!< implicit-grid cell size of r (each axis), m
  double grid_velocity_mps = 0.05;   //!< of v, m/s (about a_max x step: one step moves one cell)
  double grid_quaternion = 0.2;      //!< of each quaternion component (dimensionless; ~23 deg)
  double grid_angular_velocity_radps = 0.05;  //!< of omega, rad/s
  int max_iterations = 200000;
  int max_nodes = 300000;
  double time_budget_s = 0.0;        //!< wall clock; 0 = none
  double heuristic_weight = 1.0;     //!< f = g + w h (w > 1: weighted A*, documented as such)
  //! Heuristic acceleration bounds of the body aligned with the target frame (tighter, but only
  //! near-optimistic when the body rotates; see MinTimeOptions / MinDistanceOptions).
  bool heuristic_assume_aligned = false;
  bool synchronize_axes = true;      //!< min-time connection: straight, time-synchronised axes
  bool goal_check_on_generation = true;
  bool analytic_connection = true;   //!< try RendezvousConnector on selected vertices
  int connect_every = 1;             //!< ... on every N-th expansion
  int connect_patience = 0;          //!< expansions spent looking for a cheaper connection
  double connect_max_distance_m = std::numeric_limits<double>::infinity();
  double cruise_speed_mps = 0.0;     //!< straight-line connections: cruise cap (0 = none)
  ModelOptions model{};              //!< RK4 sub-steps and guards
  // ---- constraints around the obstacles ----
  double clearance_m = 0.5;          //!< margin kept around every obstacle, m
  //! Eq. (10): reject sampled vertices that approach their nearest obstacle faster than
  //! sqrt(2 a d), with a the deceleration every attitude can command.
  bool imminent_collision = true;
};

}  // namespace sbmpo::spacecraft
