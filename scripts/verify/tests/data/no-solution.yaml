# A scenario with no solution: the goal sits inside a closed cage of six walls, so no path
# reaches it. The input itself is valid (exit code 1, not 2); the limits keep the search short.
name: no-solution
start:
  position: [-30.0, 0.0, 0.0]
goal:
  position: [0.0, 0.0, 0.0]
obstacles:
  - box: {center: [-6.0, 0.0, 0.0], size: [1.0, 13.0, 13.0]}
  - box: {center: [6.0, 0.0, 0.0], size: [1.0, 13.0, 13.0]}
  - box: {center: [0.0, -6.0, 0.0], size: [13.0, 1.0, 13.0]}
  - box: {center: [0.0, 6.0, 0.0], size: [13.0, 1.0, 13.0]}
  - box: {center: [0.0, 0.0, -6.0], size: [13.0, 13.0, 1.0]}
  - box: {center: [0.0, 0.0, 6.0], size: [13.0, 13.0, 1.0]}
planner:
  max_iterations: 3000
  time_budget_s: 10.0
