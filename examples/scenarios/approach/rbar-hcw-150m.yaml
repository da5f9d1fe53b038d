# R-bar docking approach under HCW at 400 km: the chaser starts 150 m below the target on the
# R-bar (-x, toward the Earth) and docks at a port on the target's -x face along the port axis.
name: approach-rbar-hcw-150m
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
  cone: {half_angle_deg: 10.0, range_m: 30.0}
  closing_speed: {per_m: 0.01, floor_mps: 0.03}
  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 20.0}
  plume: {range_m: 20.0, half_angle_deg: 30.0}
  passive_safety: {horizon_s: 1800.0}
