//! @file module.cpp
//! The extension `sbmpo._core`: the error type, plan() (the CLI's planner step, src/plan_step.cpp,
//! with the GIL released while it plans) and the conversions the other files share. The public
//! API is the Python package around it (python/sbmpo/__init__.py).

#include <chrono>
#include <cstring>
#include <new>
#include <optional>
#include <sstream>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "sbmpo/io/trajectory_csv.hpp"
#include "sbmpo/version.hpp"

namespace sbmpo::python {

namespace {

PyObject* g_scenario_error = nullptr;  // sbmpo.ScenarioError, created at import

//! A message plan_step.cpp formatted as "FILE: KEY: MESSAGE" back into its parts.
io::ScenarioError split_message(const std::string& file, const std::string& text) {
  const std::string head = file + ": ";
  if (text.rfind(head, 0) != 0) return io::ScenarioError(file, "", text);
  const std::string rest = text.substr(head.size());
  const auto colon = rest.find(": ");
  if (colon == std::string::npos || rest.find(' ') < colon) return io::ScenarioError(file, "", rest);
  return io::ScenarioError(file, rest.substr(0, colon), rest.substr(colon + 2));
}

PlanOutcome plan(const ProblemHandle& h, std::optional<std::uint64_t> seed) {
  io::LoadedScenario s = h.s;
  if (seed) s.problem.planner.seed = *seed;
  // One planner per thread, reconfigured for every plan (as sbmpo-plan batch's workers do): its
  // reserved memory is reused, and threads planning at once (the GIL released) do not share one.
  thread_local app::Planner planner;
  app::PlanRun run;
  {
    py::gil_scoped_release nogil;
    run = app::plan_scenario(planner, s, app::Clock::now(), nullptr);
  }
  if (run.kind == app::PlanRun::Kind::OutOfMemory) throw std::bad_alloc();
  if (run.kind == app::PlanRun::Kind::Invalid) raise_scenario_error(split_message(s.file, run.error));
  PlanOutcome out;
  out.summary = run.summary;
  out.result = *run.result;
  return out;
}

//! Bench helper: the wall clock of the C++ planner step alone (copy of the problem, configure +
//! plan on a reused planner, no Python), s.
std::vector<double> time_plan_step(const ProblemHandle& h, int repeats) {
  std::vector<double> wall;
  py::gil_scoped_release nogil;
  app::Planner planner;  // reused, as a C++ caller keeps its facade
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = app::Clock::now();
    io::LoadedScenario s = h.s;
    const app::PlanRun run = app::plan_scenario(planner, s, t0, nullptr);
    wall.push_back(std::chrono::duration<double>(app::Clock::now() - t0).count());
    if (run.kind != app::PlanRun::Kind::Planned) break;
  }
  return wall;
}

std::string csv_text(const app::Planner::ResultType& r) {
  std::ostringstream os;
  io::write_trajectory_csv(os, r);
  return os.str();
}

}  // namespace

void raise_scenario_error(const io::ScenarioError& e) {
  py::object err = py::reinterpret_borrow<py::object>(g_scenario_error)(e.what());
  err.attr("file") = e.file();
  err.attr("key_path") = e.key_path();
  err.attr("message") = e.message();
  err.attr("line") = e.line();
  err.attr("column") = e.column();
  PyErr_SetObject(g_scenario_error, err.ptr());
  throw py::error_already_set();
}

py::object to_python(const io::Json& j) { return py::module_::import("json").attr("loads")(io::json_text(j)); }

py::dict trajectory_arrays(const app::Planner::ResultType& r) {
  const auto n = static_cast<py::ssize_t>(r.states.size());
  py::array_t<double> t(n), x({n, py::ssize_t{13}}), u({n, py::ssize_t{6}});
  auto tv = t.mutable_unchecked<1>();
  auto xv = x.mutable_unchecked<2>();
  auto uv = u.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    tv(i) = k < r.times_s.size() ? r.times_s[k] : 0.0;
    for (py::ssize_t c = 0; c < 13; ++c) xv(i, c) = r.states[k][c];
    for (py::ssize_t c = 0; c < 6; ++c) uv(i, c) = k < r.controls.size() ? r.controls[k][c] : 0.0;
  }
  py::dict d;
  d["t"] = t;
  d["x"] = x;
  d["u"] = u;
  return d;
}

app::Planner::ResultType result_from_arrays(const py::object& t_obj, const py::object& x_obj, const py::object& u_obj) {
  using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Arr t = Arr::ensure(t_obj), x = Arr::ensure(x_obj), u = Arr::ensure(u_obj);
  if (!t || !x || !u) throw py::type_error("t, x and u must be arrays of numbers");
  if (t.ndim() != 1) throw py::value_error("t must have shape (N,), got " + std::to_string(t.ndim()) + " dimensions");
  const py::ssize_t n = t.shape(0);
  if (x.ndim() != 2 || x.shape(0) != n || x.shape(1) != 13)
    throw py::value_error("x must have shape (N, 13) with N = len(t) = " + std::to_string(n));
  if (u.ndim() != 2 || u.shape(0) != n || u.shape(1) != 6)
    throw py::value_error("u must have shape (N, 6) with N = len(t) = " + std::to_string(n));
  app::Planner::ResultType r;
  r.status = Status::Solved;
  auto tv = t.unchecked<1>();
  auto xv = x.unchecked<2>();
  auto uv = u.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    r.times_s.push_back(tv(i));
    spacecraft::State s;
    for (py::ssize_t c = 0; c < 13; ++c) s[c] = xv(i, c);
    r.states.push_back(s);
    if (i + 1 < n) {
      spacecraft::Control c6;
      for (py::ssize_t c = 0; c < 6; ++c) c6[c] = uv(i, c);
      r.controls.push_back(c6);
    }
  }
  return r;
}

}  // namespace sbmpo::python

PYBIND11_MODULE(_core, m) {
  using namespace sbmpo;
  using namespace sbmpo::python;
  m.doc() = "sbmpo._core: the compiled part of the sbmpo module (use the package sbmpo, not this).";
  m.attr("__version__") = sbmpo::version_string;
  m.attr("SOURCE_DIR") = SBMPO_SOURCE_DIR;  // where scripts/verify (the independent verifier) is found
  g_scenario_error = PyErr_NewExceptionWithDoc(
      "sbmpo.ScenarioError",
      "A scenario that cannot be planned (the YAML reader's error): attributes file, key_path, message, "
      "line, column; str() is the one line FILE: KEY.PATH: MESSAGE.",
      PyExc_ValueError, nullptr);
  m.attr("ScenarioError") = py::reinterpret_borrow<py::object>(g_scenario_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::ScenarioError& e) {
      try {
        raise_scenario_error(e);
      } catch (py::error_already_set& set) {
        set.restore();
      }
    }
  });

  bind_problem(m);
  bind_closed_loop(m);
  bind_replanner(m);

  py::class_<PlanOutcome>(m, "PlanOutcome", "One plan as the library returns it (wrapped by sbmpo.Result).")
      .def_property_readonly("summary", [](const PlanOutcome& o) { return to_python(io::summary_json(o.summary)); },
                             "The CLI's JSON summary of the plan (--summary) as a dict.")
      .def_property_readonly("status", [](const PlanOutcome& o) { return o.summary.status; }, "'solved', ...")
      .def_property_readonly("solved", [](const PlanOutcome& o) { return o.summary.solved; }, "Reached the goal.")
      .def_property_readonly("cost", [](const PlanOutcome& o) { return o.summary.cost; }, "The plan's cost.")
      .def_property_readonly("iterations", [](const PlanOutcome& o) { return o.summary.iterations; }, "Expansions.")
      .def_property_readonly("nodes", [](const PlanOutcome& o) { return o.summary.nodes; }, "Stored vertices.")
      .def_property_readonly("seed", [](const PlanOutcome& o) { return o.summary.seed; }, "The planner seed.")
      .def_property_readonly("planning_time_s", [](const PlanOutcome& o) { return o.summary.planning_time_s; },
                             "Wall clock of plan(), s.")
      .def_property_readonly("arrays", [](const PlanOutcome& o) { return trajectory_arrays(o.result); },
                             "t (N,), x (N, 13), u (N, 6) as NumPy arrays.")
      .def_property_readonly("csv_text", [](const PlanOutcome& o) { return csv_text(o.result); },
                             "The trajectory CSV text, as sbmpo-plan --out writes it.");
  m.def("plan", &plan, py::arg("problem"), py::arg("seed") = py::none(),
        "Plan the problem once (the CLI's planner step, GIL released). Raises ScenarioError for a problem that "
        "cannot be planned (start inside an obstacle, ...).");
  m.def("time_plan_step", &time_plan_step, py::arg("problem"), py::arg("repeats"),
        "Bench helper: wall clock (s) of each of `repeats` C++ planner steps (problem copy, configure + plan "
        "on a reused planner) on the problem, the GIL released, no Python in the loop.");
  m.def("trajectory_csv", [](const py::object& t, const py::object& x, const py::object& u) {
        return csv_text(result_from_arrays(t, x, u));
      }, py::arg("t"), py::arg("x"), py::arg("u"), "The trajectory CSV text of arrays t, x, u (the CLI's writer).");
}
