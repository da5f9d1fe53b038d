#pragma once
//! @file sbmpo.hpp
//! Umbrella header of the generic core (Eigen only). Spacecraft and FCL headers are separate:
//! include "sbmpo/spacecraft/..." for them.

#include "sbmpo/concepts.hpp"
#include "sbmpo/constraints.hpp"
#include "sbmpo/costs.hpp"
#include "sbmpo/goals.hpp"
#include "sbmpo/implicit_grid.hpp"
#include "sbmpo/integrators.hpp"
#include "sbmpo/open_list.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/planner.hpp"
#include "sbmpo/result.hpp"
#include "sbmpo/rng.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/version.hpp"
