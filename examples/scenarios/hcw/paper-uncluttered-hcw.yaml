# Paper scenario (a) under HCW at 400 km: the same start, goal and tolerances, now relative to
# the target's LVLH frame (x radial out, y along-track, z orbit normal), which rotates once per
# 92.6 min. Plans made in free space miss this goal by tens of metres when flown in orbit.
#
# Section IV of Francis et al. (AIAA GNC 2013), no obstacles, minimum-distance heuristic.
# The paper reports a 174.02 m path found in 0.483 s.
name: paper-uncluttered-hcw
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
dynamics:
  model: hcw                # Hill-Clohessy-Wiltshire: T is the target's LVLH frame
  orbit_altitude_km: 400.0  # circular orbit, n = 0.001131 rad/s (mu = 398600.4418 km^3/s^2)
planner:
  objective: min_distance               # every other setting is the documented default
