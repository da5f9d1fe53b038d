#pragma once
//! @file heuristics.hpp
//! Cost-to-go estimates for the spacecraft planner (the Heuristic interface of concepts.hpp).
//! Each type is a pure estimate with no weight: the planner applies `heuristic_weight`. Pick one
//! at compile time as the Heuristic template argument of the planner:
//!
//! | type                               | units | pair with               | paper                  |
//! |------------------------------------|-------|-------------------------|------------------------|
//! | MinTimeHeuristic                   | s     | ElapsedTimeCost         | section III.A, eq. (6) |
//! | MinDistanceHeuristic               | m     | PathLengthCost (arc)    | section III.B, alg. 1  |
//! | MinFuelL2Heuristic                 | m/s   | DeltaVL2Cost            | future work (sec. V)   |
//! | MinFuelL1Heuristic                 | m/s   | DeltaVL1Cost            | future work (sec. V)   |
//!
//! Each is `Basic...Heuristic<Dynamics>` for the FreeSpace policy of the paper; instantiate
//! `BasicMinTimeHeuristic<Hcw>` etc. for a plan flown under Hill-Clohessy-Wiltshire dynamics
//! (dynamics/hcw.hpp). Under a rotating-frame policy the estimates widen their acceleration
//! bounds by the natural acceleration the chaser can meet on the way (detail::NaturalReach), so
//! that they stay admissible; see each type.
//!
//! All estimate the cost to the exact goal state. A GoalRegion with tolerances is entered a
//! little earlier than the exact goal, so near the goal the estimate can exceed the cost to the
//! region by the cost of covering the tolerances; A* stays optimal up to that slack.
//!
//! "Admissible" below is always with respect to the continuous model of model.hpp with controls
//! inside the boxes of SpacecraftParams; the sampled search graph can only cost more. Every
//! claim is checked by integrating random control programs backwards from goal states, which
//! gives start states with a known achievable cost (tests/spacecraft/test_heuristic_backward.cpp,
//! 2 000 programs per heuristic; tests/slow/, 100 000, `ctest -L slow`). The figures quoted here
//! are from those runs.

//!
//! One concern per file: natural_reach.hpp (what the natural motion can do on the way),
//! min_time_heuristic.hpp, min_distance_heuristic.hpp, min_fuel_heuristic.hpp; the
//! directional minimum-time bound is directional_time.hpp.

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"  // the orbital policy of Basic...Heuristic<Hcw>
#include "sbmpo/spacecraft/guidance/min_distance_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/min_fuel_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/min_time_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/natural_reach.hpp"

