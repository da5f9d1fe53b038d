# Section IV of Francis et al. (AIAA GNC 2013) with 7 random spheres, minimum-time heuristic.
# The paper reports a 179.23 m path found in 2.233 s.
#
# The spheres were drawn once with Python's random.Random(2013) and written here: for each,
# a fraction t ~ U(0.1, 0.9) along the straight line start -> goal, a radius r ~ U(4, 9) m, and
# a centre offset from the line by U(0.3, 0.9) r in a random direction perpendicular to it, so
# every sphere cuts the straight line (it matters) but leaves the other side free; a draw was
# rejected when it came within 3 m of an earlier sphere (no sphere blocks another's gap).
name: paper-cluttered
start:
  position: [-101.0, -87.5, -111.2]
  attitude_euler_deg: [-45.0, -25.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
  tolerance: {position: 2.0, velocity: 0.1, attitude_deg: 10.0, angular_velocity_deg_s: 1.0}
obstacles:
  - sphere: {center: [-58.92, -46.31, -62.20], radius: 4.26}
  - sphere: {center: [-32.47, -24.90, -31.22], radius: 5.94}
  - sphere: {center: [-45.66, -44.65, -47.52], radius: 6.83}
  - sphere: {center: [-83.04, -74.53, -98.46], radius: 5.97}
  - sphere: {center: [-13.29, -15.25, -19.91], radius: 8.38}
  - sphere: {center: [-69.59, -58.18, -77.40], radius: 5.49}
  - sphere: {center: [-75.82, -64.48, -87.03], radius: 4.19}
planner:
  objective: min_time
  step_s: 4.0
  heuristic_weight: 10.0
  max_nodes: 1000000
  grid: {position_m: 2.0, velocity_mps: 0.1, attitude_deg: 20.0, angular_velocity_deg_s: 2.0}
