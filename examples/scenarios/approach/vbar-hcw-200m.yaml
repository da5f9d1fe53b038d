# V-bar docking approach under HCW at 400 km: the chaser holds 200 m behind the target on the
# V-bar (-y, along-track) and docks at a port on the target's -y face, arriving along the port
# axis at the 0.02 m/s contact velocity. Every approach rule is on (README, "Docking approach").
name: approach-vbar-hcw-200m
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
  cone: {half_angle_deg: 10.0, range_m: 30.0}
  closing_speed: {per_m: 0.01, floor_mps: 0.03}
  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 20.0}
  plume: {range_m: 20.0, half_angle_deg: 30.0}
  passive_safety: {horizon_s: 1800.0}
