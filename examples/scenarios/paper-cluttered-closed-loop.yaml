# Closed-loop Monte Carlo campaign on the paper's scenario (b) (paper-cluttered.yaml, the same
# spheres), with the dispersions of issue 13.
# Section IV of Francis et al. (AIAA GNC 2013) with 7 random spheres, minimum-time heuristic.
# The paper reports a 179.23 m path found in 2.233 s; it does not give its spheres.
#
# These are layout 1 of sbmpo::spacecraft::paper_clutter(seed) (include/sbmpo/spacecraft/
# scenarios.hpp), the rule the benchmarks use for their 20 seeded layouts: centre on the
# start-goal line at t ~ U(0.15, 0.85), pushed off it by U(0, 10) m, radius U(4, 12) m.
name: paper-cluttered-closed-loop
start:
  position: [-101.0, -87.5, -111.2]       # m, target frame
  attitude_euler_deg: [-45.0, -25.0, 0.0] # yaw, pitch, roll (intrinsic Z-Y-X)
goal:
  position: [0.0, 0.0, 0.0]               # at rest and aligned (the defaults)
obstacles:
  - sphere: {center: [-31.979, -33.857, -41.601], radius: 7.131}
  - sphere: {center: [-37.707, -30.954, -39.775], radius: 7.049}
  - sphere: {center: [-26.739, -16.511, -28.764], radius: 11.658}
  - sphere: {center: [-14.457, -19.689, -24.934], radius: 11.124}
  - sphere: {center: [-83.921, -66.470, -87.185], radius: 4.510}
  - sphere: {center: [-49.066, -47.548, -60.909], radius: 6.798}
  - sphere: {center: [-56.866, -51.398, -61.980], radius: 10.835}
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
