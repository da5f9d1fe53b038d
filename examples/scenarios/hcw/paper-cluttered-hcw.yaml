# Paper scenario (b) (layout 1 of paper_clutter) under HCW at 400 km.
#
# Section IV of Francis et al. (AIAA GNC 2013) with 7 random spheres, minimum-time heuristic.
# The paper reports a 179.23 m path found in 2.233 s; it does not give its spheres.
#
# These are layout 1 of sbmpo::spacecraft::paper_clutter(seed) (include/sbmpo/spacecraft/
# scenarios.hpp), the rule the benchmarks use for their 20 seeded layouts: centre on the
# start-goal line at t ~ U(0.15, 0.85), pushed off it by U(0, 10) m, radius U(4, 12) m.
name: paper-cluttered-hcw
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
  model: hcw                # Hill-Clohessy-Wiltshire: T is the target's LVLH frame
  orbit_altitude_km: 400.0  # circular orbit, n = 0.001131 rad/s (mu = 398600.4418 km^3/s^2)
planner:
  objective: min_time                     # every other setting is the documented default
