# The smallest scenario: only start and goal. Every other setting takes its default (the
# paper's Table 2 spacecraft, goal at rest and aligned, min_time, see the README's table).
start:
  position: [-20.0, 10.0, 5.0]
goal:
  position: [0.0, 0.0, 0.0]
