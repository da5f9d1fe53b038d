# Fly-around under HCW at 400 km: the chaser starts 120 m ahead of the target on the +V-bar and
# docks at a port on the far (-y) face, so it must go around the keep-out sphere first.
name: approach-flyaround-hcw
dynamics: {model: hcw, orbit_altitude_km: 400}
start:
  position: [0.0, 120.0, 0.0]
goal:
  position: [0.0, -2.0, 0.0]
  velocity: [0.0, 0.02, 0.0]
  tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 2.0, angular_velocity_deg_s: 0.5}
obstacles:
  - box: {center: [0.0, 0.0, 0.0], size: [3.0, 2.8, 3.0], target: true}
approach:
  port: {position: [0.0, -2.0, 0.0], axis: [0.0, -1.0, 0.0]}
  cone: {half_angle_deg: 10.0, range_m: 30.0}
  closing_speed: {per_m: 0.01, floor_mps: 0.03}
  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 20.0}
  plume: {range_m: 20.0, half_angle_deg: 30.0}
  passive_safety: {horizon_s: 1800.0}
