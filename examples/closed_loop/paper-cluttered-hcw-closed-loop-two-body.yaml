# The shipped HCW campaign of paper (b) (examples/scenarios/paper-cluttered-hcw-closed-loop.yaml:
# the same start, goal, 7 spheres, planner and dispersions), flown in a truth that is not the
# planner's model (issue 21): the planner still plans under Hill-Clohessy-Wiltshire, and the runs
# fly in
#  - two-body motion with the Earth's J2 (both bodies integrated in an Earth-centred inertial
#    frame, the target on a circular 400 km orbit at 51.6 deg, spacecraft/sim/two_body.hpp),
#  - six on-off body-axis thrusters, pulse-width modulated over each 1 s control period, with a
#    0.01 N s minimum impulse bit (10 ms at 1 N; below it the demand is rounded and the
#    difference carried, spacecraft/sim/thrusters.hpp),
#  - Gauss-Markov navigation errors (60 s correlation time) plus a constant bias per run, of the
#    shipped sigmas (spacecraft/sim/navigation.hpp).
# bench/RESULTS.md, "Closed loop against the truth", has its figures and commands.
name: paper-cluttered-hcw-closed-loop-two-body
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
  truth: {model: two_body, j2: true, eccentricity: 0.0}   # the world the runs fly in
  thrusters: {min_impulse_Ns: 0.01, policy: round}        # on-off, PWM; 0 = throttle
  dispersions:                            # 1-sigma, Gaussian, independent per axis
    start_position_m: 1.0
    start_velocity_mps: 0.005
    start_attitude_deg: 1.0
    start_angular_velocity_deg_s: 0.05
    navigation_position_m: 0.05           # estimate error, drawn at every control step
    navigation_velocity_mps: 0.0005
    navigation_attitude_deg: 0.1
    navigation_angular_velocity_deg_s: 0.005
    navigation_correlation_s: 60.0        # Gauss-Markov: the error persists (0 = white)
    navigation_bias: true                 # plus a constant bias per run, of the same sigmas
    thrust_scale: 0.02                    # per run and per axis: the applied thrust is (1 + e) u
    thrust_misalignment_deg: 0.5          # per run: a fixed small rotation of the thrust vector
    torque_scale: 0.02
