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
  MinFuel,      //!< delta-v, m/s (sum |u| dt / m): a single gimballed engine (L2)
  //! propellant delta-v, m/s (sum (|u_x| + |u_y| + |u_z|) dt / m): six body-axis thrusters
  //! (L1; DeltaVL1Cost, guidance/costs.hpp)
  MinPropellant,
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
  int samples_per_expansion = 12;    //!< controls sampled per expanded vertex (guided ones included)
  SamplerKind sampler = SamplerKind::CornersUniform;
  int corner_samples = 4;            //!< CornersUniform: how many of the samples are corners
  //! Goal-directed samples per expansion: the heuristic's own optimal control (guidance/
  //! samplers.hpp), taken out of samples_per_expansion. 0 samples as the paper does.
  int guided_samples = 10;
  //! Goal-directed samples beyond the second aim beside the goal, offset across the line by
  //! this fraction of the distance (detours; guidance/samplers.hpp).
  double aim_offset = 0.3;
  //! Step schedule: each edge lasts clamp(step_fraction × time to go, min_step_s, step_s);
  //! step_fraction = 0 gives every edge step_s (the paper's fixed step).
  double min_step_s = 5.0;
  double step_fraction = 0.0;
  //! Implicit grid coarsening with distance: a state d metres from the goal is keyed on cells
  //! 2^L times the sizes below, L = floor(log2(d / grid_coarsening_m)) (clamped to
  //! [0, max_grid_level]). 0: one resolution everywhere.
  double grid_coarsening_m = 0.0;
  int max_grid_level = 6;
  std::uint64_t seed = 1;
  double grid_position_m = 2.0;      //!< implicit-grid cell size of r (each axis), m
  double grid_velocity_mps = 0.05;   //!< of v, m/s (about a_max x step: one step moves one cell)
  double grid_quaternion = 0.2;      //!< of each quaternion component (dimensionless; ~23 deg)
  double grid_angular_velocity_radps = 0.05;  //!< of omega, rad/s
  int max_iterations = 200000;
  int max_nodes = 300000;
  //! Wall clock for the whole plan, s (0 = none). The default keeps every plan bounded.
  double time_budget_s = 10.0;
  double heuristic_weight = 2.0;     //!< f = g + w h for the first solution (w > 1: weighted A*)
  double final_weight = 1.0;         //!< anytime: the weight falls toward this after each improvement
  //! Anytime: expansions spent improving after the first solution (0: return the first).
  int improve_iterations = 2000;
  //! Anytime: stop improving once the cost is within this fraction of h(start), a lower bound
  //! (0: improve for improve_iterations). 1 %: an incumbent that close is kept as it is.
  double improve_gap = 0.01;
  //! Anytime: improve until time_budget_s instead (results then depend on the machine's speed).
  bool improve_until_time_budget = false;
  //! Anytime: restart the search after each improvement (restarting weighted A*) instead of
  //! re-keying the open list (anytime repairing A*).
  bool restart_on_improvement = true;
  //! Heuristic acceleration bounds of the body aligned with the target frame (tighter, but only
  //! near-optimistic when the body rotates; see MinTimeOptions / MinDistanceOptions).
  bool heuristic_assume_aligned = false;
  //! Under HCW, widen the minimum-time bound by the natural acceleration at the state itself
  //! (true: tight, a measured overestimate, see directional_time.hpp) or by its worst case over
  //! all the chaser could reach in the time (false: admissible, and much weaker).
  bool heuristic_local_widening = true;
  //! Price on time added to the path-length objective, m per s (guidance/time_regularized.hpp):
  //! makes rotating and waiting cost something, so the attitude goal is aimed for.
  double distance_time_weight_mps = 0.01;
  //! The same for the fuel objective, (m/s) per s: without it the fuel optimum drifts forever.
  double fuel_time_weight_mps2 = 1e-4;
  bool synchronize_axes = true;      //!< min-time connection: straight, time-synchronised axes
  //! Also accept a generated, not yet selected, vertex in the goal. false (A*): only selected
  //! vertices end the search, which keeps the solution optimal over the sampled graph for an
  //! admissible heuristic and w = 1; true finds one sooner, possibly costlier.
  bool goal_check_on_generation = false;
  bool analytic_connection = true;   //!< try RendezvousConnector on selected vertices
  int connect_every = 4;             //!< ... on every N-th expansion (the root first)
  double connect_max_distance_m = std::numeric_limits<double>::infinity();
  double cruise_speed_mps = 0.0;     //!< straight-line connections: cruise cap (0 = none)
  ModelOptions model{};              //!< RK4 sub-steps and guards
  // ---- constraints around the obstacles ----
  double clearance_m = 0.5;          //!< margin kept around every obstacle, m
  //! Eq. (10): reject sampled vertices that approach their nearest obstacle faster than
  //! sqrt(2 a d), with a the deceleration every attitude can command.
  bool imminent_collision = true;
  // ---- the obstacle-aware heuristic (guidance/obstacle_aware_heuristic.hpp, issue 23) ----
  //! The heuristic becomes max(the objective's own, the bound from the shortest collision-free
  //! path around the obstacles, computed on a grid at the start of each plan), and the detour
  //! samples follow that path; false: exactly the objective's own heuristic and samples. Only
  //! large obstacles build a grid (obstacle_bound.hpp): without one, plans are as with false.
  bool obstacle_bound = true;
  double obstacle_bound_cell_m = 0.0;     //!< that grid's cell, m (0: automatic; else >= 0.05)
  int obstacle_bound_max_cells = 262144;  //!< cap on its cells (about 14 bytes each), 8 to 2^26
};

}  // namespace sbmpo::spacecraft
