#pragma once
//! @file bind.hpp
//! What the files of the extension `sbmpo._core` share: the problem object Python holds (a loaded
//! scenario, as the YAML reader returns it), the plan result, and the registration functions of
//! each file (module.cpp: the module, the error, plan(); problem_bind.cpp: Problem;
//! closed_loop_bind.cpp: the closed loop and the campaign statistics; replanner_bind.cpp: Replanner).

#include <string>

#include <pybind11/pybind11.h>

#include "plan_step.hpp"
#include "sbmpo/io/loaded_scenario.hpp"
#include "sbmpo/io/summary_json.hpp"

namespace sbmpo::python {

namespace py = pybind11;

//! A scenario as Python sees it: the reader's LoadedScenario (problem, closed_loop block, file).
struct ProblemHandle {
  io::LoadedScenario s;
};

//! One plan: the summary the CLI writes as JSON, and the trajectory.
struct PlanOutcome {
  io::PlanSummary summary;
  app::Planner::ResultType result;
};

//! Raise sbmpo.ScenarioError(file, key_path, message) (a ValueError) from a reader error.
[[noreturn]] void raise_scenario_error(const io::ScenarioError& e);

//! An ordered_json value as the Python object json.loads gives (NaN/Inf are already null).
py::object to_python(const io::Json& j);

//! The trajectory arrays of `r`: t (N,), x (N, 13), u (N, 6) (the last row's control zero, as in
//! the CSV), as a dict of NumPy arrays.
py::dict trajectory_arrays(const app::Planner::ResultType& r);

//! A Result<State, Control> from the arrays trajectory_arrays gives (status Solved).
app::Planner::ResultType result_from_arrays(const py::object& t, const py::object& x, const py::object& u);

void bind_problem(py::module_& m);
void bind_closed_loop(py::module_& m);
void bind_replanner(py::module_& m);

}  // namespace sbmpo::python
