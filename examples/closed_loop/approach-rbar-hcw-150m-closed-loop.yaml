# Closed-loop Monte Carlo campaign of the R-bar approach from 150 m (examples/scenarios/approach/rbar-hcw-150m.yaml),
# with the closed_loop block and dispersions of paper-cluttered-hcw-closed-loop.yaml.
# Changed from the open-loop scenario: the cone's apex lies 0.6 m behind the port and a run docks
# inside the capture envelope (approach.capture); success asks for that and every approach rule
# kept on the executed truth.
# R-bar docking approach under HCW at 400 km: the chaser starts 150 m below the target on the
# R-bar (-x, toward the Earth) and docks at a port on the target's -x face along the port axis.
name: approach-rbar-hcw-150m-closed-loop
dynamics: {model: hcw, orbit_altitude_km: 400}
start:
  position: [-150.0, 0.0, 0.0]
goal:
  position: [-2.0, 0.0, 0.0]
  velocity: [0.02, 0.0, 0.0]
  tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 2.0, angular_velocity_deg_s: 0.5}
obstacles:
  # the target's body: its -x face is 0.1 m from the docked chaser's box
  - box: {center: [0.0, 0.0, 0.0], size: [2.8, 3.0, 3.0], target: true}
approach:
  port: {position: [-2.0, 0.0, 0.0], axis: [-1.0, 0.0, 0.0]}
  cone: {half_angle_deg: 10.0, range_m: 30.0, apex_offset_m: 0.6}   # 0.106 m wide at the port
  closing_speed: {per_m: 0.01, floor_mps: 0.03}
  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 20.0}
  plume: {range_m: 20.0, half_angle_deg: 30.0}
  passive_safety: {horizon_s: 1800.0}
  # the docking mechanism: a run docks when it reaches the port inside this envelope
  capture: {lateral_m: 0.1, angle_deg: 5.0, closing_speed_min_mps: 0.005, closing_speed_max_mps: 0.04}
closed_loop:                              # sbmpo-plan THIS.yaml --closed-loop --out DIR
  runs: 100                               # Monte Carlo runs
  seed: 1                                 # run k has the seed run_seed(1, k) (runs.csv lists it)
  replan_every_s: 30.0                    # replanning period along the flown trajectory, s
  replan_budget_expansions: 80            # work budget of one replan (no clock: reproducible)
  replan_budget_s: 0.05                   # wall-clock budget, s, flown when the work budget is 0
  control_rate_hz: 1.0                    # tracking control between replans
  thrust_reserve: 0.1                     # replans plan with 90 % of the thrust: feedback authority
  abort_horizon_s: 600                    # fallbacks (coast, avoidance burn) verified clear this long
  certify_clearance_fraction: 0.5         # certify keeping half of planner.clearance_m
  approach_margin: 0.2                    # plans keep 20 % inside every approach rule (dispersion headroom)
  dispersions:                            # 1-sigma, Gaussian, independent per axis
    start_position_m: 1.0
    start_velocity_mps: 0.005
    start_attitude_deg: 1.0
    start_angular_velocity_deg_s: 0.05
    navigation_position_m: 0.05           # estimate error, drawn at every control step
    navigation_velocity_mps: 0.0005
    navigation_attitude_deg: 0.1
    navigation_angular_velocity_deg_s: 0.005
    thrust_scale: 0.02                    # per run and per axis: the applied thrust is (1 + e) u
    thrust_misalignment_deg: 0.5          # per run: a fixed small rotation of the thrust vector
    torque_scale: 0.02
