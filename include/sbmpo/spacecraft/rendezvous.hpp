#pragma once
//! @file rendezvous.hpp
//! The ready-made rendezvous planner: the spacecraft model, the objective's heuristic and cost,
//! the sampler and step schedule, the implicit grid over all 13 state components (coarser far
//! from the goal if asked), the analytic connection and the anytime schedule, behind one
//! settings struct (settings.hpp). Flight code that wants everything fixed at compile time can
//! instantiate sbmpo::Planner with the same pieces directly (`RendezvousPlanner::PlannerT`);
//! this is what the CLI, the benchmarks and the examples use.
//!
//! Memory: configure() allocates (the planner's node pool, heap and grid, once; a later
//! configure() with capacities that fit reuses them); plan() does not.

#include <cmath>
#include <limits>
#include <memory>

#include "sbmpo/planner.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/approach_connector.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/guidance/directional_time.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_aware_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_bound.hpp"
#include "sbmpo/spacecraft/guidance/samplers.hpp"
#include "sbmpo/spacecraft/guidance/time_regularized.hpp"
#include "sbmpo/spacecraft/metrics.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"
#include "sbmpo/spacecraft/settings.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Grid policy: cells double in size each time the distance to the goal doubles beyond
//! `base_m` (level floor(log2(d / base_m)), at most `max_level`); base_m <= 0: uniform.
struct GoalDistanceLevels {
  Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
  double base_m = 0.0;
  int max_level = 6;
  int level(const State& x) const noexcept {
    if (!(base_m > 0.0)) return 0;
    const double d = (x.segment<3>(kPos) - goal_m).norm();
    int l = 0;
    for (double r = 2.0 * base_m; d >= r && l < max_level; r *= 2.0) ++l;
    return l;
  }
};

//! The facade. `Checker` is the environment (NoObstacles, ObstacleField, sbmpo::AllOf<...>, ...);
//! `Dynamics` the relative-motion policy (dynamics/).
template <class Checker = NoObstacles, class Dynamics = FreeSpace>
class RendezvousPlanner {
 public:
  using Model = SpacecraftModel<Checker, Dynamics>;
  using ResultType = Result<State, Control>;
  using Sampler = BasicRendezvousSampler<Dynamics>;
  template <class H, class C>
  using PlannerT = Planner<State, Control, Model, H, GoalRegion, C, Sampler,
                           ApproachConnector<Dynamics>, GoalDistanceLevels>;
  using TimeBound = BasicMinTimeHeuristic<Dynamics>;
  // Each objective's heuristic, inside the obstacle-aware wrapper (exactly the inner one unless
  // settings.obstacle_bound; guidance/obstacle_aware_heuristic.hpp).
  using TimeHeuristic = ObstacleAwareHeuristic<BasicDirectionalMinTimeHeuristic<Dynamics>, Dynamics>;
  using DistanceHeuristic =
      ObstacleAwareHeuristic<TimeRegularizedHeuristic<BasicMinDistanceHeuristic<Dynamics>, TimeBound>, Dynamics>;
  using DistanceCost = TimeRegularizedCost<PathLengthCost>;
  using FuelHeuristic =
      ObstacleAwareHeuristic<TimeRegularizedHeuristic<BasicMinFuelHeuristic<Dynamics, DeltaVNorm::L2>, TimeBound>, Dynamics>;
  using FuelCost = TimeRegularizedCost<DeltaVL2Cost>;
  using PropellantHeuristic = TimeRegularizedHeuristic<BasicMinFuelHeuristic<Dynamics, DeltaVNorm::L1>, TimeBound>;
  using PropellantCost = TimeRegularizedCost<DeltaVL1Cost>;

  //! Build the planner for `settings` (allocates, or reuses what an earlier configure()
  //! reserved). Returns InvalidParameters when the settings, the goal or the spacecraft are
  //! unusable (invalid_parameter() names the field then), OutOfMemory when the capacities
  //! cannot be reserved.
  Status configure(const SpacecraftParams& craft, const GoalRegion& goal, Checker checker,
                   const RendezvousSettings& s, const Dynamics& dynamics = Dynamics{}) {
    craft_ = craft;
    goal_ = goal;
    settings_ = s;
    dynamics_ = dynamics;
    active_ = Active::None;
    last_status_ = Status::InvalidParameters;
    invalid_ = craft.validate();
    if (invalid_ == nullptr) invalid_ = goal.validate();
    if (invalid_ == nullptr) invalid_ = dynamics.validate();
    if (invalid_ == nullptr && s.corner_samples < 0) invalid_ = "corner_samples";
    if (invalid_ == nullptr && s.guided_samples < 0) invalid_ = "guided_samples";
    if (invalid_ == nullptr && !(s.min_step_s > 0.0 && s.min_step_s <= s.step_s))
      invalid_ = "min_step_s";
    if (invalid_ == nullptr && !(s.step_fraction >= 0.0 && std::isfinite(s.step_fraction)))
      invalid_ = "step_fraction";
    if (invalid_ == nullptr && !(s.grid_coarsening_m >= 0.0 && std::isfinite(s.grid_coarsening_m)))
      invalid_ = "grid_coarsening_m";
    // Library-side checks of values used here (issue 18; the settings layer validates them too).
    if (invalid_ == nullptr) invalid_ = library_limits_violation(s);
    if (invalid_ == nullptr && s.obstacle_bound) {
      if (!bound_) bound_ = std::make_shared<ObstacleBound>();
      invalid_ = bound_->configure({}, {}, bound_options(s));  // obstacles: set_bound_obstacles()
    }
    if (invalid_ != nullptr) return Status::InvalidParameters;

    const Params p = params_for(s);
    Model model(craft, std::move(checker), s.model, dynamics);
    SamplerOptions so;
    so.kind = s.sampler;
    so.corners = s.corner_samples;
    so.guided = s.guided_samples;
    so.aim_offset = s.aim_offset;
    so.law = s.objective == Objective::MinTime ? GuidanceLaw::PerAxisBangBang
                                               : GuidanceLaw::StraightLine;
    so.max_step_s = s.step_s;
    so.min_step_s = s.min_step_s;
    so.step_fraction = s.step_fraction;
    Sampler sampler(craft, so, dynamics);
    sampler.set_path_field(bound_if_on());
    ConnectorOptions co;
    co.objective = s.objective;
    co.segment_s = s.step_s;
    co.max_distance_m = s.connect_max_distance_m;
    co.cruise_speed_mps = s.cruise_speed_mps;
    co.synchronize_axes = s.synchronize_axes;
    co.fuel_time_weight_mps2 = s.fuel_time_weight_mps2;
    ApproachConnector<Dynamics> conn(craft, goal, co, s.model, dynamics);
    GoalDistanceLevels levels{goal.position_m, s.grid_coarsening_m, s.max_grid_level};
    Status st = Status::Ok;
    switch (s.objective) {
      case Objective::MinTime:
        st = setup(time_, std::move(model), time_heuristic(goal), ElapsedTimeCost{},
                   std::move(sampler), p, std::move(conn), levels);
        active_ = Active::Time;
        break;
      case Objective::MinDistance:
        st = setup(dist_, std::move(model), distance_heuristic(goal), distance_cost(),
                   std::move(sampler), p, std::move(conn), levels);
        active_ = Active::Distance;
        break;
      case Objective::MinFuel:
        st = setup(fuel_, std::move(model), fuel_heuristic(goal), fuel_cost(), std::move(sampler),
                   p, std::move(conn), levels);
        active_ = Active::Fuel;
        break;
      case Objective::MinPropellant:
        st = setup(prop_, std::move(model), propellant_heuristic(goal), propellant_cost(),
                   std::move(sampler), p, std::move(conn), levels);
        active_ = Active::Propellant;
        break;
    }
    if (st == Status::Ok && active_ == Active::None) {  // an objective outside the enumeration
      invalid_ = "objective";
      st = Status::InvalidParameters;
    }
    if (st != Status::Ok) active_ = Active::None;
    last_status_ = st;
    return st;
  }
  //! What the last configure() returned (Ok, InvalidParameters or OutOfMemory).
  Status last_status() const noexcept { return last_status_; }

  //! Configure for a whole Problem with the obstacle environment `checker` built from it
  //! (allocates). Returns the offending field, named as the YAML names it.
  //! The dynamics are the facade's own (`dynamics`); ProblemPlanner chooses the facade from
  //! Problem::dynamics.
  ProblemError configure(const Problem& problem, Checker checker, const Dynamics& dynamics = Dynamics{}) {
    if (ProblemError e = problem.validate()) return e;
    const Status st =
        configure(problem.spacecraft, problem.goal, std::move(checker), problem.planner, dynamics);
    last_status_ = st;
    if (st == Status::OutOfMemory)
      return ProblemError{"planner.max_nodes", "cannot reserve the search memory for this many nodes"};
    if (st != Status::Ok)
      return ProblemError{std::string("planner.") + (invalid_ ? invalid_ : "?"), "is not usable"};
    start_ = problem.start;
    std::vector<GuidanceHint> hints;
    const double inflate = 0.5 * problem.spacecraft.size_m.norm() + problem.planner.clearance_m;
    for (const Obstacle& o : problem.obstacles) {
      const BoundingSphere b = bounding_sphere(o.shape);
      hints.push_back({b.center_m, b.radius_m + inflate});
    }
    set_obstacle_hints(hints);
    set_bound_obstacles(problem.obstacles, problem.planner.clearance_m, problem.approach.enabled && problem.approach.cone.enabled);
    // The approach rules (if any) for the analytic connection: guided approach (approach_connector.hpp).
    const ApproachConstraints rules = make_approach_constraints(problem);
    visit_void([&](auto& pl) { pl.connector().set_approach(rules); });
    return {};
  }
  //! The obstacles the sampler's detour aims go around (guidance/samplers.hpp); allocates.
  void set_obstacle_hints(const std::vector<GuidanceHint>& hints) {
    visit_void([&](auto& pl) { pl.sampler().set_obstacle_hints(hints); });
  }
  //! The obstacles of the obstacle-aware heuristic (settings.obstacle_bound; allocates): each
  //! inflated by the chaser's inscribed radius and its clearance less the 0.02 m an edge may
  //! lose between certified poses (the contact margin for a target-body obstacle when the
  //! approach corridor is on). Call after configure(); configure(Problem) does.
  void set_bound_obstacles(const std::vector<Obstacle>& obstacles, double clearance_m, bool contact_corridor) {
    if (!bound_ || !settings_.obstacle_bound) return;
    const double r_in = 0.5 * craft_.size_m.minCoeff();
    const double contact = 0.02;  // ObstacleFieldOptions::contact_margin_m's default
    std::vector<double> rho(obstacles.size());
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double c = contact_corridor && obstacles[i].target_body ? std::fmin(clearance_m, contact) : clearance_m;
      rho[i] = r_in + std::fmax(0.0, c - 0.02);
    }
    (void)bound_->configure(obstacles, rho, bound_options(settings_));
    bound_->set_goal(goal_.position_m);
  }
  //! What the obstacle bound did in the last plan (nullptr when settings.obstacle_bound is off).
  const ObstacleBoundStats* obstacle_bound_stats() const noexcept {
    return bound_ && settings_.obstacle_bound ? &bound_->stats() : nullptr;
  }
  //! Plan from the configured Problem's start.
  const ResultType& plan() noexcept { return plan(start_); }

  //! Plan from `start` (no allocation). Valid after a successful configure().
  const ResultType& plan(const State& start) noexcept {
    return visit([&](auto& pl) -> const ResultType& { return pl.plan(start); });
  }
  //! Plan with a warm start (Planner::plan_warm): `n` (control, duration) pairs from `start`.
  const ResultType& plan_warm(const State& start, const Control* u, const double* dt, int n) noexcept {
    return visit([&](auto& pl) -> const ResultType& { return pl.plan_warm(start, u, dt, n); });
  }
  //! A new goal for the next plans (no allocation): a moving port, say.
  void set_goal(const GoalRegion& goal) noexcept {
    goal_ = goal;
    if (bound_) bound_->set_goal(goal.position_m);
    switch (active_) {  // the heuristics precompute from the goal: build them again (no allocation)
      case Active::Time: time_->heuristic() = time_heuristic(goal); break;
      case Active::Distance: dist_->heuristic() = distance_heuristic(goal); break;
      case Active::Fuel: fuel_->heuristic() = fuel_heuristic(goal); break;
      case Active::Propellant: prop_->heuristic() = propellant_heuristic(goal); break;
      case Active::None: break;
    }
    visit_void([&](auto& pl) {
      pl.set_goal(goal);
      pl.sampler().set_goal(goal);
      pl.grid_policy().goal_m = goal.position_m;
    });
  }

  void set_progress_callback(ProgressCallback cb, void* user, int interval = 4096) noexcept {
    visit_void([&](auto& pl) { pl.set_progress_callback(cb, user, interval); });
  }
  //! The wall-clock budget of the next plans, s (no allocation; see Planner::set_time_budget_s).
  void set_time_budget_s(double budget_s) noexcept {
    settings_.time_budget_s = budget_s;
    visit_void([&](auto& pl) { pl.set_time_budget_s(budget_s); });
  }
  void set_cancel_flag(const std::atomic<bool>* flag) noexcept {
    visit_void([&](auto& pl) { pl.set_cancel_flag(flag); });
  }
  //! Touch (and optionally lock) the reserved search memory: see Planner::prefault().
  bool prefault(bool lock = false) noexcept {
    bool ok = true;
    visit_void([&](auto& pl) { ok = pl.prefault(lock); });
    return ok;
  }

  const Model* model() const noexcept {
    switch (active_) {
      case Active::Time: return &time_->model();
      case Active::Distance: return &dist_->model();
      case Active::Fuel: return &fuel_->model();
      case Active::Propellant: return &prop_->model();
      case Active::None: break;
    }
    return nullptr;
  }
  const char* invalid_parameter() const noexcept { return invalid_; }
  const SpacecraftParams& craft() const noexcept { return craft_; }
  const GoalRegion& goal() const noexcept { return goal_; }
  const RendezvousSettings& settings() const noexcept { return settings_; }
  TrajectoryMetrics metrics(const ResultType& r) const { return measure(r, craft_, goal_); }

  //! The core Params the settings give (the planner's own view of them).
  static Params params_for(const RendezvousSettings& s) noexcept {
    Params p;
    p.step_s = s.step_s;
    p.samples_per_expansion = s.samples_per_expansion;
    p.seed = s.seed;
    p.max_iterations = s.max_iterations;
    p.max_nodes = s.max_nodes;
    p.time_budget_s = s.time_budget_s;
    p.heuristic_weight = s.heuristic_weight;
    p.final_weight = s.final_weight;
    p.improve_iterations = s.improve_iterations;
    p.improve_gap = s.improve_gap;
    p.improve_until_time_budget = s.improve_until_time_budget;
    p.restart_on_improvement = s.restart_on_improvement;
    p.goal_check_on_generation = s.goal_check_on_generation;
    p.connect_every = s.analytic_connection ? s.connect_every : 0;
    for (int i = 0; i < 3; ++i) {
      p.grid(i, kPos + i, s.grid_position_m);
      p.grid(3 + i, kVel + i, s.grid_velocity_mps);
      p.grid(10 + i, kOmega + i, s.grid_angular_velocity_radps);
    }
    for (int i = 0; i < 4; ++i) p.grid(6 + i, kQuat + i, s.grid_quaternion);
    return p;
  }

 private:
  enum class Active { None, Time, Distance, Fuel, Propellant };

  //! The obstacle bound's grid settings.
  static ObstacleBoundOptions bound_options(const RendezvousSettings& s) noexcept {
    ObstacleBoundOptions o;
    o.cell_m = s.obstacle_bound_cell_m;
    o.max_cells = s.obstacle_bound_max_cells;
    return o;
  }
  //! The bound the heuristics share: none when the setting is off.
  std::shared_ptr<ObstacleBound> bound_if_on() const noexcept {
    return settings_.obstacle_bound ? bound_ : std::shared_ptr<ObstacleBound>();
  }
  //! The minimum-time heuristic: directional translation bound, geodesic attitude bound.
  TimeHeuristic time_heuristic(const GoalRegion& goal) const noexcept {
    BasicDirectionalMinTimeHeuristic<Dynamics> h(craft_, goal, AttitudeBound::Geodesic, dynamics_);
    h.set_local_widening(settings_.heuristic_local_widening);
    return TimeHeuristic(h, bound_if_on(), craft_, goal, dynamics_);
  }
  //! The admissible time bound the regularised objectives add.
  TimeBound time_bound(const GoalRegion& goal) const noexcept {
    MinTimeOptions o;
    o.attitude = AttitudeBound::Geodesic;
    return TimeBound(craft_, goal, o, dynamics_);
  }
  DistanceHeuristic distance_heuristic(const GoalRegion& goal) const noexcept {
    MinDistanceOptions md;
    md.assume_aligned = settings_.heuristic_assume_aligned;
    using Inner = typename DistanceHeuristic::BaseType;
    return DistanceHeuristic(Inner{BasicMinDistanceHeuristic<Dynamics>(craft_, goal, md, dynamics_), time_bound(goal),
                                   settings_.distance_time_weight_mps},
                             bound_if_on(), craft_, goal, dynamics_);
  }
  DistanceCost distance_cost() const noexcept {
    return DistanceCost{PathLengthCost{}, settings_.distance_time_weight_mps};
  }
  FuelHeuristic fuel_heuristic(const GoalRegion& goal) const noexcept {
    using Inner = typename FuelHeuristic::BaseType;
    return FuelHeuristic(Inner{BasicMinFuelHeuristic<Dynamics, DeltaVNorm::L2>(goal, dynamics_), time_bound(goal),
                               settings_.fuel_time_weight_mps2},
                         bound_if_on(), craft_, goal, dynamics_);
  }
  FuelCost fuel_cost() const noexcept {
    return FuelCost{DeltaVL2Cost(craft_.mass_kg), settings_.fuel_time_weight_mps2};
  }
  PropellantHeuristic propellant_heuristic(const GoalRegion& goal) const noexcept {
    return PropellantHeuristic{BasicMinFuelHeuristic<Dynamics, DeltaVNorm::L1>(goal, dynamics_),
                               time_bound(goal), settings_.fuel_time_weight_mps2};
  }
  PropellantCost propellant_cost() const noexcept {
    return PropellantCost{DeltaVL1Cost(craft_.mass_kg), settings_.fuel_time_weight_mps2};
  }

  //! Create the planner of this objective once; later, hand it the new parts and parameters so
  //! that the memory it reserved is reused.
  template <class P, class M, class H, class C, class S, class Cn>
  Status setup(std::unique_ptr<P>& pl, M&& model, H&& h, C&& c, S&& sampler, const Params& p,
               Cn&& conn, const GoalDistanceLevels& levels) {
    if (!pl) {
      pl = std::make_unique<P>(std::forward<M>(model), std::forward<H>(h), std::forward<C>(c),
                               std::forward<S>(sampler), p, std::forward<Cn>(conn), levels);
    } else {
      pl->model() = std::forward<M>(model);
      pl->heuristic() = std::forward<H>(h);
      pl->cost() = std::forward<C>(c);
      pl->sampler() = std::forward<S>(sampler);
      pl->connector() = std::forward<Cn>(conn);
      pl->grid_policy() = levels;
    }
    const Status st = pl->set_params(p);
    invalid_ = pl->invalid_parameter();
    pl->set_goal(goal_);
    pl->sampler().set_goal(goal_);
    return st;
  }

  //! nullptr, or the first setting outside what the library accepts where it uses it: the
  //! objective, the time weights (finite, >= 0: a NaN or negative weight makes a NaN or negative
  //! cost that A* would call optimal), the model's quaternion tolerance (finite, in [0, 1)) and
  //! sub-steps (limits::kMaxModelSubsteps).
  static const char* library_limits_violation(const RendezvousSettings& s) noexcept {
    const auto finite_nonneg = [](double v) { return v >= 0.0 && std::isfinite(v); };
    if (s.objective != Objective::MinTime && s.objective != Objective::MinDistance && s.objective != Objective::MinFuel &&
        s.objective != Objective::MinPropellant)
      return "objective";
    if (!finite_nonneg(s.distance_time_weight_mps)) return "distance_time_weight_mps";
    if (!finite_nonneg(s.fuel_time_weight_mps2)) return "fuel_time_weight_mps2";
    if (!(s.model.quat_norm_tolerance >= 0.0 && s.model.quat_norm_tolerance < 1.0)) return "model.quat_norm_tolerance";
    if (s.model.substeps < 1 || s.model.substeps > limits::kMaxModelSubsteps) return "model.substeps";
    return nullptr;
  }

  template <class F>
  const ResultType& visit(F&& f) noexcept {
    switch (active_) {
      case Active::Time: return f(*time_);
      case Active::Distance: return f(*dist_);
      case Active::Fuel: return f(*fuel_);
      case Active::Propellant: return f(*prop_);
      case Active::None: break;
    }
    empty_.status = Status::InvalidParameters;
    empty_.invalid_parameter = invalid_ ? invalid_ : "not configured";
    return empty_;
  }
  template <class F>
  void visit_void(F&& f) noexcept {
    switch (active_) {
      case Active::Time: f(*time_); break;
      case Active::Distance: f(*dist_); break;
      case Active::Fuel: f(*fuel_); break;
      case Active::Propellant: f(*prop_); break;
      case Active::None: break;
    }
  }

  SpacecraftParams craft_{};
  Dynamics dynamics_{};
  GoalRegion goal_{};
  RendezvousSettings settings_{};
  State start_ = State::Zero();
  const char* invalid_ = "not configured";
  Active active_ = Active::None;
  Status last_status_ = Status::InvalidParameters;
  std::shared_ptr<ObstacleBound> bound_;  //!< the obstacle-aware heuristic's field (shared with the sampler)
  std::unique_ptr<PlannerT<TimeHeuristic, ElapsedTimeCost>> time_;
  std::unique_ptr<PlannerT<DistanceHeuristic, DistanceCost>> dist_;
  std::unique_ptr<PlannerT<FuelHeuristic, FuelCost>> fuel_;
  std::unique_ptr<PlannerT<PropellantHeuristic, PropellantCost>> prop_;
  ResultType empty_{};
};

}  // namespace sbmpo::spacecraft
