# A station-like target of boxes and cylinders under HCW at 400 km: a core module (box), a
# docking node (cylinder along y) with the port at its -y end, two modules along x and a
# truss with two solar arrays along z. The chaser docks at the node's port from 180 m on the
# -V-bar, offset 30 m radially.
name: approach-station-hcw
dynamics: {model: hcw, orbit_altitude_km: 400}
start:
  position: [30.0, -180.0, 0.0]
goal:
  position: [0.0, -8.6, 0.0]
  velocity: [0.0, 0.02, 0.0]
  tolerance: {position: 0.1, velocity: 0.01, attitude_deg: 2.0, angular_velocity_deg_s: 0.5}
obstacles:
  - box: {center: [0.0, 0.0, 0.0], size: [4.0, 6.0, 4.0], target: true}                 # core
  - cylinder: {center: [0.0, -5.5, 0.0], radius: 1.2, length: 5.0, attitude_euler_deg: [0.0, 0.0, 90.0], target: true}  # node along y, -y end at y = -8
  - cylinder: {center: [6.0, 0.0, 0.0], radius: 2.0, length: 8.0, attitude_euler_deg: [0.0, 90.0, 0.0], target: true}   # module along x
  - cylinder: {center: [-6.0, 0.0, 0.0], radius: 2.0, length: 8.0, attitude_euler_deg: [0.0, 90.0, 0.0], target: true}  # module along x
  - box: {center: [0.0, 0.0, 9.0], size: [1.0, 1.0, 14.0], target: true}                 # truss
  - box: {center: [0.0, 0.0, 14.0], size: [16.0, 0.2, 4.0], target: true}               # solar array
  - box: {center: [0.0, 0.0, -9.0], size: [16.0, 0.2, 4.0], target: true}               # solar array
approach:
  port: {position: [0.0, -8.6, 0.0], axis: [0.0, -1.0, 0.0]}
  cone: {half_angle_deg: 10.0, range_m: 30.0}
  closing_speed: {per_m: 0.01, floor_mps: 0.03}
  keep_out_sphere: {center: [0.0, 0.0, 0.0], radius_m: 25.0}
  plume: {range_m: 20.0, half_angle_deg: 30.0}
  passive_safety: {horizon_s: 1800.0}
