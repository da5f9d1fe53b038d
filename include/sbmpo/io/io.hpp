#pragma once
//! @file io.hpp
//! Umbrella header of the sbmpo::io target (YAML scenarios, CSV and JSON outputs, safe output
//! files). Link `sbmpo::io`; the core (`sbmpo::sbmpo`) never includes any of these.
#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/loaded_scenario.hpp"
#include "sbmpo/io/mesh_io.hpp"
#include "sbmpo/io/output_files.hpp"
#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/io/text.hpp"
#include "sbmpo/io/trajectory_csv.hpp"
