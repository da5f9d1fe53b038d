# tests/python: paper-cluttered-closed-loop.yaml reduced to 6 runs. Its replans have a work budget
# (replan_budget_expansions, the default), so the runs are deterministic; replan_budget_s (20 s,
# unused with a work budget) is high so that a wall-clock budget would not cut them short either.
#
name: cl6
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
  runs: 6                               # Monte Carlo runs
  seed: 1                                 # run k has the seed run_seed(1, k) (runs.csv lists it)
  replan_every_s: 30.0                    # replanning period along the flown trajectory, s
  replan_budget_s: 20.0                   # wall-clock budget of one replan, s
  dispersions:                            # 1-sigma, Gaussian, independent per axis
    start_position_m: 1.0
    start_velocity_mps: 0.005
    start_attitude_deg: 1.0
    start_angular_velocity_deg_s: 0.05
    navigation_position_m: 0.05           # estimate error at each replan
    navigation_velocity_mps: 0.0005
    navigation_attitude_deg: 0.1
    navigation_angular_velocity_deg_s: 0.005
    thrust_scale: 0.02                    # per run and per axis: the applied thrust is (1 + e) u
    thrust_misalignment_deg: 0.5          # per run: a fixed small rotation of the thrust vector
    torque_scale: 0.02
