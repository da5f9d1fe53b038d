# Section IV of Francis et al. (AIAA GNC 2013), no obstacles, minimum-distance heuristic.
# The paper reports a 174.02 m path found in 0.483 s. Here with docking-grade tolerances
# (those of SCPToolbox's rendezvous example: 0.1 m, 0.01 m/s, 1 deg, 0.01 deg/s).
name: paper-uncluttered-docking
spacecraft:                          # Table 2
  mass: 100.0
  inertia: [16.67, 16.67, 16.67]
  size: [1.0, 1.0, 1.0]
  max_thrust: [1.0, 1.0, 1.0]
  max_torque: [0.055, 0.055, 0.055]
start:
  position: [-101.0, -87.5, -111.2]
  velocity: [0.0, 0.0, 0.0]
  attitude_euler_deg: [-45.0, -25.0, 0.0]   # yaw, pitch, roll (Z-Y-X)
  angular_velocity_deg_s: [0.0, 0.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
  velocity: [0.0, 0.0, 0.0]
  attitude_euler_deg: [0.0, 0.0, 0.0]
  angular_velocity_deg_s: [0.0, 0.0, 0.0]
  tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 1.0, angular_velocity_deg_s: 0.01}
planner:
  objective: min_distance               # every other setting is the documented default
