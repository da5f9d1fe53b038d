#pragma once
//! @file rendezvous.hpp
//! A ready-made rendezvous planner: the spacecraft model, the objective's heuristic and cost, a
//! run-time choice of sampler, the implicit grid over all 13 state components and the analytic
//! connection, behind one settings struct. Flight code that wants everything fixed at compile
//! time can instantiate sbmpo::Planner with the same pieces directly; this is what the CLI, the
//! benchmarks and the examples use.
//!
//! Memory: configure() allocates (the planner's node pool, heap and grid); plan() does not.

#include <cmath>
#include <limits>
#include <memory>

#include "sbmpo/planner.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The sampler behind SamplerKind, switched at run time without virtual calls.
class RendezvousSampler {
 public:
  RendezvousSampler() : RendezvousSampler(SpacecraftParams{}, SamplerKind::Uniform, 0) {}
  RendezvousSampler(const SpacecraftParams& p, SamplerKind kind, int corners)
      : kind_(kind),
        uniform_(lower(p), upper(p)),
        halton_(lower(p), upper(p)),
        corners_(make_corners(p)),
        n_corners_(corners) {}
  void reset(std::uint64_t seed) noexcept {
    uniform_.reset(seed);
    halton_.reset(seed);
  }
  void operator()(const State& x, std::uint32_t node, int k, int n, Control& out) noexcept {
    switch (kind_) {
      case SamplerKind::Uniform: uniform_(x, node, k, n, out); return;
      case SamplerKind::Halton: halton_(x, node, k, n, out); return;
      case SamplerKind::CornersUniform:
        if (k < n_corners_ && !corners_.empty()) {
          // walk the corner set from a per-vertex offset so every corner gets used
          const std::size_t i = (static_cast<std::size_t>(node) * 7u + static_cast<std::size_t>(k)) % corners_.size();
          out = corners_[i];
        } else {
          uniform_(x, node, k, n, out);
        }
        return;
    }
  }

 private:
  static Control lower(const SpacecraftParams& p) {
    Control c;
    c << -p.max_thrust_N, -p.max_torque_Nm;
    return c;
  }
  static Control upper(const SpacecraftParams& p) {
    Control c;
    c << p.max_thrust_N, p.max_torque_Nm;
    return c;
  }
  //! Thrust corners (8) and zero thrust, each with zero torque; plus the 6 single-axis torques.
  static std::vector<Control> make_corners(const SpacecraftParams& p) {
    std::vector<Control> out;
    const Eigen::Vector3d u = p.max_thrust_N, t = p.max_torque_Nm;
    for (int m = 0; m < 8; ++m) {
      Control c = Control::Zero();
      for (int i = 0; i < 3; ++i) c[kThrust + i] = ((m >> i) & 1) ? u[i] : -u[i];
      out.push_back(c);
    }
    for (int i = 0; i < 3; ++i)
      for (double s : {1.0, -1.0}) {
        Control c = Control::Zero();
        c[kTorque + i] = s * t[i];
        out.push_back(c);
      }
    out.push_back(Control::Zero());
    return out;
  }
  SamplerKind kind_;
  UniformBoxSampler<Control> uniform_;
  HaltonSampler<Control> halton_;
  std::vector<Control> corners_;
  int n_corners_;
};

//! Delta-v lower bound (m/s) for the fuel objective: the velocity change still needed,
//! |v_goal - v|. Admissible for DeltaVCost with either norm (|R u|₂ = |u|₂ <= |u|₁).
class MinFuelHeuristic {
 public:
  MinFuelHeuristic() = default;
  explicit MinFuelHeuristic(const GoalRegion& g) : goal_v_(g.velocity_mps) {}
  double operator()(const State& x) const noexcept {
    return (goal_v_ - x.segment<3>(kVel)).norm();
  }

 private:
  Eigen::Vector3d goal_v_ = Eigen::Vector3d::Zero();
};

//! Figures of merit of a trajectory (any objective).
struct TrajectoryMetrics {
  double path_length_m = 0.0;  //!< sum of chord lengths between consecutive states
  double duration_s = 0.0;
  double delta_v_mps = 0.0;    //!< sum |u|₂ dt / m (L2 norm of body thrust)
  GoalErrors final_errors{};
};

template <class State_, class Control_>
TrajectoryMetrics measure(const Result<State_, Control_>& r, const SpacecraftParams& p,
                          const GoalRegion& goal) {
  TrajectoryMetrics m;
  for (std::size_t i = 0; i + 1 < r.states.size(); ++i) {
    m.path_length_m += (r.states[i + 1].template segment<3>(kPos) - r.states[i].template segment<3>(kPos)).norm();
    const double dt = r.times_s[i + 1] - r.times_s[i];
    m.delta_v_mps += r.controls[i].template segment<3>(kThrust).norm() * dt / p.mass_kg;
  }
  if (!r.times_s.empty()) m.duration_s = r.times_s.back();
  if (!r.states.empty()) m.final_errors = goal.errors(r.states.back());
  return m;
}

//! The facade. `Checker` is the environment (NoObstacles, ObstacleField, sbmpo::AllOf<...>, ...).
template <class Checker = NoObstacles>
class RendezvousPlanner {
 public:
  using Model = SpacecraftModel<Checker>;
  using ResultType = Result<State, Control>;
  template <class H, class C>
  using PlannerT = Planner<State, Control, Model, H, GoalRegion, C, RendezvousSampler, RendezvousConnector>;

  //! Build the planner for `settings` (allocates). Returns InvalidParameters when the settings
  //! or the spacecraft are unusable; invalid_parameter() names the field then.
  Status configure(const SpacecraftParams& craft, const GoalRegion& goal, Checker checker,
                   const RendezvousSettings& s) {
    craft_ = craft;
    goal_ = goal;
    settings_ = s;
    invalid_ = craft.validate();
    if (invalid_ != nullptr) return Status::InvalidParameters;
    if (s.corner_samples < 0) {
      invalid_ = "corner_samples";
      return Status::InvalidParameters;
    }
    Params p;
    p.step_s = s.step_s;
    p.samples_per_expansion = s.samples_per_expansion;
    p.seed = s.seed;
    p.max_iterations = s.max_iterations;
    p.max_nodes = s.max_nodes;
    p.time_budget_s = s.time_budget_s;
    p.heuristic_weight = s.heuristic_weight;
    p.goal_check_on_generation = s.goal_check_on_generation;
    p.connect_every = s.analytic_connection ? s.connect_every : 0;
    p.connect_patience = s.connect_patience;
    for (int i = 0; i < 3; ++i) {
      p.grid(i, kPos + i, s.grid_position_m);
      p.grid(3 + i, kVel + i, s.grid_velocity_mps);
      p.grid(10 + i, kOmega + i, s.grid_angular_velocity_radps);
    }
    for (int i = 0; i < 4; ++i) p.grid(6 + i, kQuat + i, s.grid_quaternion);

    Model model(craft, std::move(checker), s.model);
    RendezvousSampler sampler(craft, s.sampler, s.corner_samples);
    ConnectorOptions co;
    co.objective = s.objective;
    co.segment_s = s.step_s;
    co.max_distance_m = s.connect_max_distance_m;
    co.cruise_speed_mps = s.cruise_speed_mps;
    co.synchronize_axes = s.synchronize_axes;
    RendezvousConnector conn(craft, goal, co, s.model);
    MinTimeOptions mt;
    mt.assume_aligned = s.heuristic_assume_aligned;
    MinDistanceOptions md;
    md.assume_aligned = s.heuristic_assume_aligned;
    time_.reset();
    dist_.reset();
    fuel_.reset();
    Status st = Status::Solved;
    switch (s.objective) {
      case Objective::MinTime:
        time_ = std::make_unique<PlannerT<MinTimeHeuristic, ElapsedTimeCost>>(
            model, MinTimeHeuristic(craft, goal, mt), ElapsedTimeCost{}, sampler, p, conn);
        st = time_->set_params(p);
        invalid_ = time_->invalid_parameter();
        break;
      case Objective::MinDistance:
        dist_ = std::make_unique<PlannerT<MinDistanceHeuristic, PathLengthCost>>(
            model, MinDistanceHeuristic(craft, goal, md), PathLengthCost{}, sampler, p, conn);
        st = dist_->set_params(p);
        invalid_ = dist_->invalid_parameter();
        break;
      case Objective::MinFuel:
        fuel_ = std::make_unique<PlannerT<MinFuelHeuristic, DeltaVCost>>(
            model, MinFuelHeuristic(goal), DeltaVCost(craft.mass_kg, DeltaVCost::Norm::L2), sampler, p, conn);
        st = fuel_->set_params(p);
        invalid_ = fuel_->invalid_parameter();
        break;
    }
    return st;
  }

  //! Configure for a whole Problem with the obstacle environment `checker` built from it
  //! (allocates). Returns the offending field, named as the YAML names it.
  ProblemError configure(const Problem& problem, Checker checker) {
    if (ProblemError e = problem.validate()) return e;
    if (configure(problem.spacecraft, problem.goal, std::move(checker), problem.planner) != Status::Solved)
      return ProblemError{std::string("planner.") + (invalid_ ? invalid_ : "?"), "is not usable"};
    start_ = problem.start;
    return {};
  }
  //! Plan from the configured Problem's start.
  const ResultType& plan() noexcept { return plan(start_); }

  //! Plan from `start` (no allocation). Valid after a successful configure().
  const ResultType& plan(const State& start) noexcept {
    if (time_) return time_->plan(start, goal_);
    if (dist_) return dist_->plan(start, goal_);
    if (fuel_) return fuel_->plan(start, goal_);
    empty_.status = Status::InvalidParameters;
    empty_.invalid_parameter = invalid_ ? invalid_ : "not configured";
    return empty_;
  }

  void set_progress_callback(ProgressCallback cb, void* user, int interval = 4096) noexcept {
    if (time_) time_->set_progress_callback(cb, user, interval);
    if (dist_) dist_->set_progress_callback(cb, user, interval);
    if (fuel_) fuel_->set_progress_callback(cb, user, interval);
  }

  const Model* model() const noexcept {
    if (time_) return &time_->model();
    if (dist_) return &dist_->model();
    if (fuel_) return &fuel_->model();
    return nullptr;
  }
  const char* invalid_parameter() const noexcept { return invalid_; }
  const SpacecraftParams& craft() const noexcept { return craft_; }
  const GoalRegion& goal() const noexcept { return goal_; }
  const RendezvousSettings& settings() const noexcept { return settings_; }
  TrajectoryMetrics metrics(const ResultType& r) const { return measure(r, craft_, goal_); }

 private:
  SpacecraftParams craft_{};
  GoalRegion goal_{};
  RendezvousSettings settings_{};
  State start_ = State::Zero();
  const char* invalid_ = "not configured";
  std::unique_ptr<PlannerT<MinTimeHeuristic, ElapsedTimeCost>> time_;
  std::unique_ptr<PlannerT<MinDistanceHeuristic, PathLengthCost>> dist_;
  std::unique_ptr<PlannerT<MinFuelHeuristic, DeltaVCost>> fuel_;
  ResultType empty_{};
};

}  // namespace sbmpo::spacecraft
