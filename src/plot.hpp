#pragma once
//! @file plot.hpp
//! --plot: scripts/plot_trajectory.py drawn in a child process (no shell), its stderr captured so
//! that a failure is one line, its output written by the output rules (io/output_files.hpp).

#include <string>

#include "sbmpo/io/output_plan.hpp"
#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/io/summary_json.hpp"

namespace sbmpo::app {

//! Where --plot finds the script: $SBMPO_PLOT_SCRIPT, the source tree, the install prefix, or
//! ../share/sbmpo/scripts beside the executable. Empty when none is a regular file.
std::string find_plot_script();

//! Before planning: `plot_path`'s format is one matplotlib writes (png, pdf, svg, svgz, eps, ps:
//! the extension; png without one), the script is found, and the Python ($SBMPO_PYTHON or
//! /usr/bin/python3) starts and imports matplotlib. "" or one line "cannot draw 'P': ...".
std::string check_plotter(const std::string& plot_path, bool closed_loop);

//! Draw `csv_text` (the trajectory CSV) and `scene` (io::scene_json) into output `index` of
//! `plan`, STAGED (committed with the other outputs by plan.commit_all()). The CSV and the scene
//! go to scratch files beside the plot (or in $TMPDIR when the plot is a device or a
//! descriptor). Returns "" or one line: "cannot draw 'P': ...", ending with the last line the
//! script wrote to stderr.
std::string draw_plot(io::OutputPlan& plan, int index, const std::string& csv_text, const io::Json& scene,
                      const std::string& title);

//! --closed-loop: scripts/plot_closed_loop.py draws `data` (scene, summary, runs with their
//! subsampled paths and final errors) into output `index` of `plan`, staged: the fan of executed
//! trajectories with the obstacles, the final errors against the tolerance box, the delta-v
//! histogram. "" or one line.
std::string draw_closed_loop_plot(io::OutputPlan& plan, int index, const io::Json& data, const std::string& title);

}  // namespace sbmpo::app
