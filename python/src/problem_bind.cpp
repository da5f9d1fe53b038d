//! @file problem_bind.cpp
//! sbmpo._core.Problem: a scenario read by the library's YAML reader (io/scenario_yaml.hpp), with
//! its fields readable and settable in SI units (names carry the unit). Vectors are NumPy arrays;
//! a setter checks the shape and finiteness and names the field in its ValueError. Ranges are
//! the library's to judge (Problem::validate, at validate() and at plan()).

#include <cmath>
#include <string>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "sbmpo/io/scenario_yaml.hpp"

namespace sbmpo::python {

namespace {

namespace sc = sbmpo::spacecraft;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

//! `value` as `n` finite doubles, or a ValueError naming `field`.
Eigen::VectorXd vector_of(const py::object& value, py::ssize_t n, const char* field) {
  Arr a;
  try {
    a = Arr::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw py::value_error(std::string(field) + ": expected " + std::to_string(n) + " numbers");
  if (a.ndim() != 1 || a.shape(0) != n) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(field) + ": expected shape (" + std::to_string(n) + ",), got " + shape +
                          (a.ndim() == 1 ? ",)" : ")"));
  }
  Eigen::VectorXd v(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    v[i] = a.at(i);
    if (!std::isfinite(v[i])) throw py::value_error(std::string(field) + ": every component must be finite");
  }
  return v;
}

py::array_t<double> array_of(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

double finite(double v, const char* field) {
  if (!std::isfinite(v)) throw py::value_error(std::string(field) + ": must be finite");
  return v;
}

sc::Objective objective_of(const std::string& name) {
  for (const sc::Objective o :
       {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel, sc::Objective::MinPropellant})
    if (name == io::to_string(o)) return o;
  throw py::value_error("planner.objective: expected min_time, min_distance, min_fuel or min_propellant, got '" + name +
                        "'");
}

//! A 3-vector property over a member reached by `get(problem)`.
template <class Get>
void vec3(py::class_<ProblemHandle>& c, const char* name, const char* field, Get get, const char* doc) {
  c.def_property(
      name, [get](ProblemHandle& h) { return array_of(get(h.s.problem)); },
      [get, field](ProblemHandle& h, const py::object& v) { get(h.s.problem) = vector_of(v, 3, field); }, doc);
}

//! A scalar property over a member reached by `get(problem)`.
template <class Get>
void scalar(py::class_<ProblemHandle>& c, const char* name, const char* field, Get get, const char* doc) {
  c.def_property(
      name, [get](ProblemHandle& h) { return get(h.s.problem); },
      [get, field](ProblemHandle& h, double v) { get(h.s.problem) = finite(v, field); }, doc);
}

//! A non-negative integer property (int or uint64 member).
template <class T, class Get>
void integer(py::class_<ProblemHandle>& c, const char* name, const char* field, Get get, const char* doc) {
  c.def_property(
      name, [get](ProblemHandle& h) { return get(h.s.problem); },
      [get, field](ProblemHandle& h, const py::int_& v) {
        const long long x = v.cast<long long>();
        if (x < 0) throw py::value_error(std::string(field) + ": must be >= 0, got " + std::to_string(x));
        if constexpr (sizeof(T) < sizeof(long long))
          if (x > 0x7fffffffLL) throw py::value_error(std::string(field) + ": must be below 2^31");
        get(h.s.problem) = static_cast<T>(x);
      },
      doc);
}

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<ProblemHandle> c(m, "Problem", "A scenario read by the library's YAML reader (wrapped by sbmpo.Problem).");
  c.def_static(
      "from_yaml", [](const std::string& path) { return ProblemHandle{io::read_scenario(path)}; }, py::arg("path"),
      "Read and validate the scenario file at `path` (raises ScenarioError).");
  c.def_static(
      "from_text",
      [](const std::string& text, const std::string& file, const std::string& directory) {
        return ProblemHandle{io::parse_scenario(text, file, directory)};
      },
      py::arg("text"), py::arg("file"), py::arg("directory") = ".",
      "Parse and validate scenario YAML text; `file` names it in errors, `directory` resolves meshes.");
  c.def("validate", [](const ProblemHandle& h) {
    if (const sc::ProblemError e = h.s.problem.validate()) throw io::ScenarioError(h.s.file, e.field, e.message);
  }, "Raise ScenarioError naming the first unusable field (Problem::validate), else return None.");
  c.def_property("name", [](const ProblemHandle& h) { return h.s.problem.name; },
                 [](ProblemHandle& h, const std::string& v) { h.s.problem.name = v; }, "The scenario's name.");
  c.def_property_readonly("file", [](const ProblemHandle& h) { return h.s.file; }, "Where the scenario was read from.");
  c.def_property_readonly("directory", [](const ProblemHandle& h) { return h.s.directory; },
                          "The folder relative mesh paths are resolved against.");
  c.def_property(
      "start", [](const ProblemHandle& h) { return array_of(h.s.problem.start); },
      [](ProblemHandle& h, const py::object& v) { h.s.problem.start = vector_of(v, 13, "start"); },
      "Start state (13,): position m (T), velocity m/s (T), quaternion body->T (w, x, y, z), body rate rad/s.");
  vec3(c, "goal_position_m", "goal.position", [](sc::Problem& p) -> Eigen::Vector3d& { return p.goal.position_m; },
       "Goal position, m, target frame.");
  vec3(c, "goal_velocity_mps", "goal.velocity", [](sc::Problem& p) -> Eigen::Vector3d& { return p.goal.velocity_mps; },
       "Goal velocity, m/s, target frame.");
  vec3(c, "goal_angular_velocity_radps", "goal.angular_velocity",
       [](sc::Problem& p) -> Eigen::Vector3d& { return p.goal.angular_velocity_radps; }, "Goal body rate, rad/s.");
  c.def_property(
      "goal_attitude", [](const ProblemHandle& h) { return array_of(h.s.problem.goal.attitude); },
      [](ProblemHandle& h, const py::object& v) { h.s.problem.goal.attitude = vector_of(v, 4, "goal.attitude"); },
      "Goal quaternion body->T, scalar first (4,).");
  scalar(c, "goal_tolerance_position_m", "goal.tolerance.position",
         [](sc::Problem& p) -> double& { return p.goal.tolerance.position_m; }, "Goal position tolerance, m.");
  scalar(c, "goal_tolerance_velocity_mps", "goal.tolerance.velocity",
         [](sc::Problem& p) -> double& { return p.goal.tolerance.velocity_mps; }, "Goal velocity tolerance, m/s.");
  scalar(c, "goal_tolerance_attitude_rad", "goal.tolerance.attitude_deg",
         [](sc::Problem& p) -> double& { return p.goal.tolerance.attitude_rad; }, "Goal attitude tolerance, rad.");
  scalar(c, "goal_tolerance_angular_velocity_radps", "goal.tolerance.angular_velocity_deg_s",
         [](sc::Problem& p) -> double& { return p.goal.tolerance.angular_velocity_radps; },
         "Goal body-rate tolerance, rad/s.");
  integer<std::uint64_t>(c, "seed", "planner.seed", [](sc::Problem& p) -> std::uint64_t& { return p.planner.seed; },
                         "planner.seed: the sampler's seed (a plan is deterministic for a seed).");
  integer<int>(c, "max_iterations", "planner.max_iterations",
               [](sc::Problem& p) -> int& { return p.planner.max_iterations; }, "planner.max_iterations.");
  integer<int>(c, "max_nodes", "planner.max_nodes", [](sc::Problem& p) -> int& { return p.planner.max_nodes; },
               "planner.max_nodes.");
  scalar(c, "time_budget_s", "planner.time_budget_s", [](sc::Problem& p) -> double& { return p.planner.time_budget_s; },
         "planner.time_budget_s: wall clock for one plan, s (0: none).");
  scalar(c, "step_s", "planner.step_s", [](sc::Problem& p) -> double& { return p.planner.step_s; },
         "planner.step_s: the longest edge, s.");
  scalar(c, "clearance_m", "planner.clearance_m", [](sc::Problem& p) -> double& { return p.planner.clearance_m; },
         "planner.clearance_m: margin around every obstacle, m.");
  c.def_property(
      "objective", [](const ProblemHandle& h) { return std::string(io::to_string(h.s.problem.planner.objective)); },
      [](ProblemHandle& h, const std::string& v) { h.s.problem.planner.objective = objective_of(v); },
      "planner.objective: 'min_time', 'min_distance', 'min_fuel' or 'min_propellant'.");
  c.def_property(
      "dynamics", [](const ProblemHandle& h) { return std::string(io::to_string(h.s.problem.dynamics.model)); },
      [](ProblemHandle& h, const std::string& v) {
        if (v == "free_space") h.s.problem.dynamics.model = sc::DynamicsChoice::Model::FreeSpace;
        else if (v == "hcw") h.s.problem.dynamics.model = sc::DynamicsChoice::Model::Hcw;
        else throw py::value_error("dynamics.model: expected free_space or hcw, got '" + v + "'");
      },
      "dynamics.model: 'free_space' or 'hcw' (HCW needs mean_motion_radps > 0).");
  scalar(c, "mean_motion_radps", "dynamics.mean_motion_rad_s",
         [](sc::Problem& p) -> double& { return p.dynamics.mean_motion_radps; }, "HCW mean motion n, rad/s.");
  c.def_property_readonly("mass_kg", [](const ProblemHandle& h) { return h.s.problem.spacecraft.mass_kg; },
                          "spacecraft.mass, kg.");
  c.def_property_readonly("obstacle_count", [](const ProblemHandle& h) { return h.s.problem.obstacles.size(); },
                          "How many obstacles the scenario has.");
  c.def_property_readonly("has_approach", [](const ProblemHandle& h) { return h.s.problem.approach.enabled; },
                          "The scenario has an approach block (docking rules).");
  c.def_property_readonly("has_closed_loop", [](const ProblemHandle& h) { return h.s.closed_loop.has_value(); },
                          "The scenario has a closed_loop block (campaign settings).");
  c.def_property(
      "closed_loop_runs", [](const ProblemHandle& h) { return h.s.closed_loop ? h.s.closed_loop->runs : 0; },
      [](ProblemHandle& h, int runs) {
        if (!h.s.closed_loop) throw io::ScenarioError(h.s.file, "closed_loop", "missing: the scenario has no closed_loop block");
        io::ClosedLoopSettings cl = *h.s.closed_loop;
        cl.runs = runs;
        if (const char* bad = cl.validate()) throw io::ScenarioError(h.s.file, std::string("closed_loop.") + bad, "out of range");
        h.s.closed_loop = cl;
      },
      "closed_loop.runs: the campaign's Monte Carlo runs (0 without the block; settable when present).");
  c.def_property_readonly(
      "closed_loop_seed",
      [](const ProblemHandle& h) { return h.s.closed_loop ? h.s.closed_loop->seed : std::uint64_t{0}; },
      "closed_loop.seed (0 without the block).");
}

}  // namespace sbmpo::python
