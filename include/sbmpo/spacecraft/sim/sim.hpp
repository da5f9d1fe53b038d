#pragma once
//! @file sim.hpp
//! The truth side of a closed-loop simulation, all of it: the Plant / Actuator / Navigation
//! interfaces (interfaces.hpp), the planner-model and two-body (+J2) truths (model_plant.hpp,
//! two_body.hpp, truth.hpp, orbit.hpp), the on-off thrusters (thrusters.hpp) and the
//! Gauss-Markov navigation (navigation.hpp).

#include "sbmpo/spacecraft/sim/interfaces.hpp"
#include "sbmpo/spacecraft/sim/model_plant.hpp"
#include "sbmpo/spacecraft/sim/navigation.hpp"
#include "sbmpo/spacecraft/sim/orbit.hpp"
#include "sbmpo/spacecraft/sim/thrusters.hpp"
#include "sbmpo/spacecraft/sim/truth.hpp"
#include "sbmpo/spacecraft/sim/two_body.hpp"
