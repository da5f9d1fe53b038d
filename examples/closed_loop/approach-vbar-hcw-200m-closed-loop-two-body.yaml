# The shipped V-bar docking campaign (approach-vbar-hcw-200m-closed-loop.yaml: the same scenario,
# rules, capture envelope and dispersions), flown in a truth that is not the planner's model
# (issue 21): the planner plans under HCW, and the runs fly in
#  - two-body motion with the Earth's J2 (spacecraft/sim/two_body.hpp, circular 400 km orbit),
#  - six on-off body-axis thrusters with a 0.01 N s minimum impulse bit (sim/thrusters.hpp),
#  - Gauss-Markov navigation errors (60 s correlation) plus a constant bias per run, of the
#    shipped sigmas, range-scaled as a relative sensor's: full at and beyond 30 m from the
#    target, proportional to the range inside it, down to a tenth (sim/navigation.hpp).
# bench/RESULTS.md, "Docking in the two-body truth", has its figures and commands.
name: approach-vbar-hcw-200m-closed-loop-two-body
dynamics: {model: hcw, orbit_altitude_km: 400}
start:
  position: [0.0, -200.0, 0.0]
goal:
  position: [0.0, -2.0, 0.0]
  velocity: [0.0, 0.02, 0.0]
  tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 2.0, angular_velocity_deg_s: 0.5}
obstacles:
  # the target's body: a 3 x 2.8 x 3 m box; its -y face is 0.1 m from the docked chaser's box
  - box: {center: [0.0, 0.0, 0.0], size: [3.0, 2.8, 3.0], target: true}
approach:
  port: {position: [0.0, -2.0, 0.0], axis: [0.0, -1.0, 0.0]}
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
  truth: {model: two_body, j2: true, eccentricity: 0.0}   # the world the runs fly in
  thrusters: {min_impulse_Ns: 0.01, policy: round}        # on-off, PWM; 0 = throttle
  dispersions:                            # 1-sigma, Gaussian, independent per axis
    start_position_m: 1.0
    start_velocity_mps: 0.005
    start_attitude_deg: 1.0
    start_angular_velocity_deg_s: 0.05
    navigation_correlation_s: 60.0        # Gauss-Markov correlation time of the navigation error
    navigation_bias: true                 # plus a constant bias per run, of the same sigmas
    navigation_range_reference_m: 30.0    # errors scale with the range inside 30 m (floor 0.1)
    navigation_position_m: 0.05           # estimate error at and beyond 30 m
    navigation_velocity_mps: 0.0005
    navigation_attitude_deg: 0.1
    navigation_angular_velocity_deg_s: 0.005
    thrust_scale: 0.02                    # per run and per axis: the applied thrust is (1 + e) u
    thrust_misalignment_deg: 0.5          # per run: a fixed small rotation of the thrust vector
    torque_scale: 0.02
