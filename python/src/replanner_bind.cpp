//! @file replanner_bind.cpp
//! sbmpo._core.Replanner: the library's receding-horizon replanner (spacecraft/replanner.hpp)
//! over a planner configured for one problem, for closed loops written in Python: plan or adopt
//! a plan, replan from a (navigation) state within a wall-clock budget, and read the control to
//! hold. The GIL is released while planning.

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "sbmpo/spacecraft/replanner.hpp"

namespace sbmpo::python {

namespace {

namespace sc = sbmpo::spacecraft;
using app::Environment;

class ReplannerHandle {
  // Forward to the replanner of the problem's dynamics (defined first: their return types are deduced).
  template <class F>
  auto visit(F&& f) {
    if (hcw_) return f(*hcw_);
    return f(*free_);
  }
  template <class F>
  auto cvisit(F&& f) const {
    if (hcw_) return f(static_cast<const sc::Replanner<Environment, sc::Hcw>&>(*hcw_));
    return f(static_cast<const sc::Replanner<Environment, sc::FreeSpace>&>(*free_));
  }

 public:
  explicit ReplannerHandle(const ProblemHandle& h) : file_(h.s.file), problem_(h.s.problem) {
    Environment env;
    if (const sc::ProblemError e = app::build_environment(problem_, env)) throw io::ScenarioError(file_, e.field, e.message);
    if (const sc::ProblemError e = planner_.configure(problem_, std::move(env)))
      throw io::ScenarioError(file_, e.field, e.message);
    if (problem_.dynamics.model == sc::DynamicsChoice::Model::Hcw)
      hcw_ = std::make_unique<sc::Replanner<Environment, sc::Hcw>>(*planner_.hcw());
    else
      free_ = std::make_unique<sc::Replanner<Environment, sc::FreeSpace>>(*planner_.free_space());
  }

  py::dict plan(const py::object& start) {
    const sc::State x = state_of(start, "start");
    return visit([&](auto& rp) {
      const app::Planner::ResultType* r = nullptr;
      {
        py::gil_scoped_release nogil;
        r = &rp.plan(x);
      }
      return outcome(*r, rp.last_adopted());
    });
  }

  bool adopt(const py::object& t, const py::object& x, const py::object& u) {
    const app::Planner::ResultType r = result_from_arrays(t, x, u);
    return visit([&](auto& rp) { return rp.adopt(r); });
  }

  py::dict replan(const py::object& x_now, double t_now_s, double budget_s) {
    const sc::State x = state_of(x_now, "x_now");
    if (!std::isfinite(t_now_s)) throw py::value_error("t_now_s: must be finite");
    return visit([&](auto& rp) {
      const app::Planner::ResultType* r = nullptr;
      {
        py::gil_scoped_release nogil;
        r = &rp.replan(x, t_now_s, budget_s);
      }
      return outcome(*r, rp.last_adopted());
    });
  }

  std::pair<py::array_t<double>, bool> control_at(double t_s) const {
    sc::Control u = sc::Control::Zero();
    const bool has = cvisit([&](const auto& rp) { return rp.control_at(t_s, u); });
    py::array_t<double> a(6);
    for (int k = 0; k < 6; ++k) a.mutable_at(k) = u[k];
    return {a, has};
  }

  double end_time_s() const { return cvisit([](const auto& rp) { return rp.end_time_s(); }); }
  double plan_time_offset_s() const { return cvisit([](const auto& rp) { return rp.plan_time_offset_s(); }); }
  bool solved() const { return cvisit([](const auto& rp) { return rp.solved(); }); }
  py::dict adopted() const {
    return cvisit([](const auto& rp) {
      app::Planner::ResultType r;
      r.states = rp.states();
      r.controls = rp.controls();
      r.times_s = rp.times_s();
      return trajectory_arrays(r);
    });
  }

 private:
  static sc::State state_of(const py::object& v, const char* field) {
    using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
    const Arr a = Arr::ensure(v);
    if (!a || a.ndim() != 1 || a.shape(0) != 13) throw py::value_error(std::string(field) + ": expected shape (13,)");
    sc::State x;
    for (int k = 0; k < 13; ++k) x[k] = a.at(k);
    if (!x.allFinite()) throw py::value_error(std::string(field) + ": every component must be finite");
    return x;
  }
  static py::dict outcome(const app::Planner::ResultType& r, bool adopted) {
    py::dict d = trajectory_arrays(r);
    d["status"] = std::string(sbmpo::to_string(r.status));
    d["solved"] = r.solved();
    d["adopted"] = adopted;
    d["cost"] = r.cost;
    d["iterations"] = r.iterations;
    d["planning_time_s"] = r.planning_time_s;
    return d;
  }

  std::string file_;
  sc::Problem problem_;
  app::Planner planner_;
  std::unique_ptr<sc::Replanner<Environment, sc::FreeSpace>> free_;
  std::unique_ptr<sc::Replanner<Environment, sc::Hcw>> hcw_;
};

}  // namespace

void bind_replanner(py::module_& m) {
  py::class_<ReplannerHandle>(m, "Replanner", "The library's replanner over one problem (wrapped by sbmpo.Replanner).")
      .def(py::init<const ProblemHandle&>(), py::arg("problem"))
      .def("plan", &ReplannerHandle::plan, py::arg("start"), "Plan from `start` (13,) and adopt the plan.")
      .def("adopt", &ReplannerHandle::adopt, py::arg("t"), py::arg("x"), py::arg("u"),
           "Adopt the plan (t, x, u) as the one being flown; False when it does not fit.")
      .def("replan", &ReplannerHandle::replan, py::arg("x_now"), py::arg("t_now_s"), py::arg("budget_s") = 0.0,
           "Replan from x_now at t_now_s (plan clock) within budget_s of wall clock (<= 0: the problem's).")
      .def("control_at", &ReplannerHandle::control_at, py::arg("t_s"),
           "(control (6,), True) held by the adopted plan at t_s, or (zeros, False) after its end.")
      .def_property_readonly("end_time_s", &ReplannerHandle::end_time_s, "When the adopted plan ends (plan clock), s.")
      .def_property_readonly("plan_time_offset_s", &ReplannerHandle::plan_time_offset_s,
                             "The old clock's time at which the adopted plan's times start, s.")
      .def_property_readonly("solved", &ReplannerHandle::solved, "The adopted plan reaches the goal.")
      .def_property_readonly("adopted", &ReplannerHandle::adopted, "The adopted plan as t, x, u arrays.");
}

}  // namespace sbmpo::python
