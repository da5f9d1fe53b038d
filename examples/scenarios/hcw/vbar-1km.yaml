# A V-bar approach from 1 km behind the target (-y, along-track), under HCW at 400 km. The chaser
# starts at rest in the LVLH frame T (x radial out, y along-track, z orbit normal): on the V-bar a
# body at rest stays at rest, so only the approach itself costs delta-v. It ends held 20 m short of
# the target, at rest and aligned with T, at the standard tolerance.
name: vbar-1km
start:
  position: [0.0, -1000.0, 0.0]           # m, T: 1 km behind on the V-bar
  attitude_euler_deg: [90.0, 0.0, 0.0]    # body +x along +y of T (facing the target)
goal:
  position: [0.0, -20.0, 0.0]             # hold point 20 m behind the target
  attitude_euler_deg: [90.0, 0.0, 0.0]
dynamics:
  model: hcw
  orbit_altitude_km: 400.0
planner:
  objective: min_fuel
