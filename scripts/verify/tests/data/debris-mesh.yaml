# A debris field of meshes between the chaser and the docking point: three rocks (one OBJ at
# different poses and scales) and a broken solar-panel fragment (STL). The meshes are under
# meshes/ (paths are relative to this file); meshes/generate_meshes.py regenerates them.
name: debris-mesh
start:
  position: [-50.0, -30.0, 10.0]
  attitude_euler_deg: [30.0, 0.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
  tolerance: {position: 1.0, velocity: 0.05, attitude_deg: 5.0, angular_velocity_deg_s: 0.5}
obstacles:
  - mesh: {file: meshes/rock.obj, position: [-35.0, -21.0, 7.0], attitude_euler_deg: [10, 20, 30], scale: 6.0}
  - mesh: {file: meshes/rock.obj, position: [-22.0, -14.0, 3.0], attitude_euler_deg: [70, -10, 0], scale: 4.0}
  - mesh: {file: meshes/rock.obj, position: [-12.0, -6.0, 4.0], scale: 3.0}
  - mesh: {file: meshes/panel.stl, position: [-28.0, -15.0, 5.0], attitude_euler_deg: [45, 0, 60], scale: 2.0}
planner:
  objective: min_time
