# The minimal scenario with the propellant objective: the L1 sum over the six body-axis
# thrusters (what they burn), plus the default price on time. README, "Fuel in orbit".
start:
  position: [-20.0, 10.0, 5.0]
goal:
  position: [0.0, 0.0, 0.0]
planner:
  objective: min_propellant
