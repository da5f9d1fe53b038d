#pragma once
// Shared by the flight tests: a field of balls with a margin (a checker with min_clearance), a
// bubble the chaser must stay in, and a plan built by integrating controls with the model.

#include <cmath>
#include <limits>
#include <vector>

#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/flight/plan_view.hpp"

namespace flight_test {

namespace sc = sbmpo::spacecraft;

//! Balls (centre, radius) in T; a state is valid when the chaser's centre keeps `margin_m`.
struct Balls {
  std::vector<Eigen::Vector3d> centers;
  std::vector<double> radii;
  double margin_m = 0.5;

  void add(const Eigen::Vector3d& c, double r) {
    centers.push_back(c);
    radii.push_back(r);
  }
  double min_clearance(const sc::State& x) const noexcept {
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < centers.size(); ++i)
      m = std::fmin(m, (x.segment<3>(sc::kPos) - centers[i]).norm() - radii[i]);
    return m;
  }
  bool state_valid(const sc::State& x) const noexcept { return min_clearance(x) >= margin_m; }
  //! The chord a-b keeps the margin (the test edges are short and nearly straight).
  bool edge_valid(const sc::State& a, const sc::State& b, double) const noexcept {
    if (!state_valid(b)) return false;
    const Eigen::Vector3d p = a.segment<3>(sc::kPos), q = b.segment<3>(sc::kPos), d = q - p;
    for (std::size_t i = 0; i < centers.size(); ++i) {
      const double L2 = d.squaredNorm();
      const double s = L2 > 0.0 ? std::fmin(1.0, std::fmax(0.0, (centers[i] - p).dot(d) / L2)) : 0.0;
      if ((p + s * d - centers[i]).norm() - radii[i] < margin_m) return false;
    }
    return true;
  }
};

//! Valid only within radius_m of the origin (no min_clearance: a checker the supervisor can only
//! ask yes or no).
struct Bubble {
  double radius_m = 3.0;
  bool state_valid(const sc::State& x) const noexcept { return x.segment<3>(sc::kPos).norm() < radius_m; }
  bool edge_valid(const sc::State&, const sc::State& b, double) const noexcept { return state_valid(b); }
};

//! A plan from x0: the controls u[k] each held dt_s, integrated with `model`.
struct BuiltPlan {
  std::vector<sc::State> states;
  std::vector<sc::Control> controls;
  std::vector<double> times_s;
  template <class Model>
  BuiltPlan(const Model& model, const sc::State& x0, const std::vector<sc::Control>& u, double dt_s) {
    states.push_back(x0);
    times_s.push_back(0.0);
    for (const sc::Control& c : u) {
      states.push_back(model.step(states.back(), c, dt_s));
      controls.push_back(c);
      times_s.push_back(times_s.back() + dt_s);
    }
  }
  sc::PlanView view(double offset_s = 0.0) const { return sc::plan_view(*this, offset_s); }
  template <class Model>
  sc::State reference_at_time(const Model& model, double t_s) const {
    const sc::PlanView v = view();
    return v.reference_at(model, v.segment_at(t_s), t_s);
  }
};

inline sc::State at_rest(const Eigen::Vector3d& r) {
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = r;
  x[sc::kQuat] = 1.0;
  return x;
}

inline sc::Control thrust(double fx, double fy, double fz) {
  sc::Control u = sc::Control::Zero();
  u << fx, fy, fz, 0.0, 0.0, 0.0;
  return u;
}

}  // namespace flight_test
