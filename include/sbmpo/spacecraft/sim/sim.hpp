#pragma once
//! @file sim.hpp
//! The truth side of a closed-loop simulation, all of it, behind the Plant / Actuator /
//! Navigation interfaces of flight/ (plant.hpp, actuator.hpp, navigation.hpp; simulate_run's):
//! the planner-model and two-body (+J2) truths (truth.hpp, two_body.hpp, orbit.hpp), the on-off
//! thrusters (thrusters.hpp) and the Gauss-Markov navigation (navigation.hpp).

#include "sbmpo/spacecraft/sim/navigation.hpp"
#include "sbmpo/spacecraft/sim/orbit.hpp"
#include "sbmpo/spacecraft/sim/thrusters.hpp"
#include "sbmpo/spacecraft/sim/truth.hpp"
#include "sbmpo/spacecraft/sim/two_body.hpp"
