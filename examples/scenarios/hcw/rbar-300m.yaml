# An R-bar approach from 300 m below the target (-x, toward the Earth), under HCW at 400 km. Below
# the target a chaser at rest in T does not stay there: the 3 n^2 x tidal term pulls it away
# (about 1.2e-3 m/s^2 at 300 m, 12 % of the paper's thrust acceleration) and the Coriolis term
# turns that into along-track drift, so the plan must hold against the natural motion. It ends at a
# hold point 20 m below the target, at rest and aligned with T.
name: rbar-300m
start:
  position: [-300.0, 0.0, 0.0]            # m, T: 300 m below on the R-bar
goal:
  position: [-20.0, 0.0, 0.0]
dynamics:
  model: hcw
  orbit_altitude_km: 400.0
planner:
  objective: min_time
