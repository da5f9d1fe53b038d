# Docking approach to a box-shaped target: the target body (a 4 x 3 x 3 m box) sits just
# beyond the docking point at the origin, so the chaser must come in from the -x side and stop
# 2.5 m in front of the target's face, aligned with it.
name: docking-box-target
start:
  position: [-40.0, 15.0, -10.0]
  attitude_euler_deg: [20.0, 0.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
  tolerance: {position: 0.5, velocity: 0.05, attitude_deg: 5.0, angular_velocity_deg_s: 0.5}
obstacles:
  - box: {center: [4.5, 0.0, 0.0], size: [4.0, 3.0, 3.0]}
  # a solar panel of the target, sticking out toward the approach side
  - box: {center: [4.5, 6.0, 0.0], size: [0.2, 8.0, 2.0], attitude_euler_deg: [0.0, 0.0, 0.0]}
planner:
  objective: min_time
  clearance_m: 0.3
