# The closed-loop campaign of paper-cluttered-hcw-closed-loop.yaml (scenario (b) under HCW at
# 400 km, the same start, goal, dispersions and closed_loop settings) on clutter layout 6 of
# sbmpo::spacecraft::paper_clutter(seed) (include/sbmpo/spacecraft/scenarios.hpp; the shipped
# example is layout 1): 7 spheres, centre on the start-goal line at t ~ U(0.15, 0.85), pushed off
# it by U(0, 10) m, radius U(4, 12) m; printed to 3 decimals (tests/flight/test_layouts.cpp
# checks them against paper_clutter(6)).
name: paper-cluttered-hcw-closed-loop-layout-6
start:
  position: [-101.0, -87.5, -111.2]       # m, target frame
  attitude_euler_deg: [-45.0, -25.0, 0.0] # yaw, pitch, roll (intrinsic Z-Y-X)
goal:
  position: [0.0, 0.0, 0.0]               # at rest and aligned (the defaults)
obstacles:
  - sphere: {center: [-32.941, -19.536, -39.798], radius: 5.133}
  - sphere: {center: [-72.868, -62.551, -79.747], radius: 10.483}
  - sphere: {center: [-21.022, -20.838, -12.597], radius: 6.190}
  - sphere: {center: [-34.746, -20.810, -34.177], radius: 5.445}
  - sphere: {center: [-16.442, -15.382, -19.571], radius: 5.006}
  - sphere: {center: [-24.543, -19.487, -25.467], radius: 4.668}
  - sphere: {center: [-14.734, -9.134, -20.803], radius: 4.648}
dynamics:
  model: hcw
  orbit_altitude_km: 400
planner:
  objective: min_time                     # every other setting is the documented default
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
