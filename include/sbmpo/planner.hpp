#pragma once
//! @file planner.hpp
//! The SBMPO planner: a randomized A* search that samples only the control inputs, integrates
//! the model over one step per edge, and prunes with an implicit grid. It implements steps 1-6
//! of section II.A of Francis et al. (AIAA GNC 2013):
//!   1. select the vertex of highest priority (lowest f = g + w h) from the open list (a binary
//!      heap); stop if it is in the goal;
//!   2. sample a control and integrate the model over one step from the selected vertex;
//!   3. map the new state to its implicit-grid cell; if the cell is occupied, the new vertex
//!      replaces the occupant only when it is cheaper, otherwise it is dropped;
//!   4. evaluate the new vertex's cost g and heuristic h and push it on the open list;
//!   5. repeat 2-4 for `samples_per_expansion` samples;
//!   6. repeat 1-5 until the goal, max_iterations, max_nodes or the time budget.
//!
//! Beyond the paper, each optional and documented in params.hpp:
//!   - anytime improvement (anytime repairing A*): after the first solution the search goes on
//!     with a falling weight, pruning every vertex that cannot beat the incumbent, and records
//!     each improvement in Result::improvements;
//!   - a Connector (analytic expansion, as in Hybrid A*) that proposes a direct manoeuvre from
//!     selected vertices; it is integrated through the model and kept only when valid;
//!   - a warm start: a control sequence (e.g. the rest of the previous plan) integrated from the
//!     start becomes the first incumbent when it is valid and ends in the goal;
//!   - a Sampler may choose each edge's duration, and a grid policy may make cells coarser far
//!     from the goal (concepts.hpp).
//!
//! Vertices keep their true continuous states, so replaying the returned controls through the
//! model reproduces the returned states. A replaced occupant is marked superseded (its children,
//! built from its own state, keep a consistent chain) and is skipped when popped.
//!
//! Memory: set_params() reserves the node pool, the heap, the grid and the result buffers from
//! the capacity parameters (nothing is constructed or filled: a plan touches what it uses).
//! plan() allocates nothing and throws nothing.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <vector>

#include "sbmpo/concepts.hpp"
#include "sbmpo/costs.hpp"
#include "sbmpo/detail/buffer.hpp"
#include "sbmpo/implicit_grid.hpp"
#include "sbmpo/open_list.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/result.hpp"
#include "sbmpo/samplers.hpp"

namespace sbmpo {

namespace detail {
template <class T, class = void>
struct has_static_zero : std::false_type {};
template <class T>
struct has_static_zero<T, std::void_t<decltype(T::Zero())>> : std::true_type {};
//! A Goal with `const char* validate() const` (nullptr when usable).
template <class T, class = void>
struct has_validate : std::false_type {};
template <class T>
struct has_validate<T, std::void_t<decltype(static_cast<const char*>(std::declval<const T&>().validate()))>>
    : std::true_type {};
}  // namespace detail

//! Passed to the optional progress callback about every `progress_interval` expansions and at
//! every improvement of the incumbent.
struct Progress {
  std::int64_t iterations;
  std::int64_t nodes;
  double best_heuristic;  //!< lowest h seen
  double elapsed_s;
  double incumbent_cost;  //!< cost of the best solution so far; +inf before the first
};
using ProgressCallback = void (*)(const Progress&, void* user);

template <class State, class Control, class Model, class Heuristic, class Goal,
          class Cost = ElapsedTimeCost, class Sampler = UniformBoxSampler<Control>,
          class Connector = NoConnector, class GridPolicy = UniformGrid>
class Planner {
  static_assert(check_interfaces<State, Control, Model, Heuristic, Goal, Cost, Sampler, Connector,
                                 GridPolicy>::value,
                "sbmpo interface check");
  static constexpr bool kHasConnector = !std::is_same<Connector, NoConnector>::value;
  static constexpr bool kSamplerDurations = detail::has_sample_duration<Sampler, State, Control>::value;
  static constexpr bool kGridLevels = !std::is_same<GridPolicy, UniformGrid>::value;

 public:
  using ResultType = Result<State, Control>;
  using StateType = State;
  using ControlType = Control;
  using GoalType = Goal;

  explicit Planner(Model model = Model{}, Heuristic heuristic = Heuristic{}, Cost cost = Cost{},
                   Sampler sampler = Sampler{}, const Params& params = Params{},
                   Connector connector = Connector{}, GridPolicy grid_policy = GridPolicy{})
      : model_(std::move(model)),
        heuristic_(std::move(heuristic)),
        cost_(std::move(cost)),
        sampler_(std::move(sampler)),
        connector_(std::move(connector)),
        grid_policy_(std::move(grid_policy)) {
    (void)set_params(params);  // the status stays readable: invalid_parameter(), and plan() refuses
  }
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  //! Validate `p` and reserve the search memory it asks for. Returns Ok; InvalidParameters
  //! (invalid_parameter() names the parameter) when a parameter is out of range; OutOfMemory when
  //! the memory cannot be had. Until a later call returns Ok the planner refuses to plan. Memory
  //! already reserved is kept and reused when the new capacities fit in it. The only call that
  //! allocates.
  [[nodiscard]] Status set_params(const Params& p) noexcept {
    invalid_ = "not configured";  // unusable until everything below succeeded
    params_ = p;
    if (const char* bad = validate(p)) {
      invalid_ = bad;
      return Status::InvalidParameters;
    }
    if (!grid_.configure(p.grid_dims, p.grid_index, p.grid_resolution)) {
      invalid_ = "grid_resolution";
      return Status::InvalidParameters;
    }
    const std::size_t n = static_cast<std::size_t>(p.max_nodes);
    const std::size_t path_cap =
        std::min<std::size_t>(n, static_cast<std::size_t>(p.max_iterations) + 1) + 1 +
        static_cast<std::size_t>(kMaxConnectSegments);
    const std::size_t samples = static_cast<std::size_t>(p.samples_per_expansion);
    bool ok = pool_.reserve(n, false) && open_.reserve(n) && grid_.reserve(n) && seg_.reserve(1, true) &&
              batch_.reserve(samples, false);
    if (ok)
      for (std::size_t i = 0; i < samples; ++i) ::new (static_cast<void*>(&batch_[i])) Child{};
    // The result vectors: std::vector::reserve cannot report a failure without exceptions (it
    // aborts), so the memory is first asked for from malloc and given back; only when that
    // succeeded are the vectors reserved. With exceptions on, a failure there is caught too.
    ok = ok && probe_memory(result_bytes(path_cap));
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
    if (ok) {
      try {
        reserve_vectors(path_cap);
      } catch (...) {
        ok = false;
      }
    }
#else
    if (ok) reserve_vectors(path_cap);
#endif
    if (!ok) {
      invalid_ = "memory";
      return Status::OutOfMemory;
    }
    invalid_ = nullptr;
    return Status::Ok;
  }

  //! Write every page of the reserved search memory (and with `lock`, mlock it), so that the
  //! first plan runs as fast as later ones. Returns false when locking was refused.
  [[nodiscard]] bool prefault(bool lock = false) noexcept {
    bool ok = pool_.prefault(lock);
    ok &= grid_.prefault(lock);
    ok &= open_.prefault(lock);
    return ok;
  }

  //! The goal every plan() aims at, kept here and only here; a heuristic and a connector with a
  //! `set_goal(const Goal&)` member receive it too (to precompute from it).
  //! A goal whose `validate()` (when the Goal type has one) names a field is kept but refused:
  //! plan() then returns InvalidParameters with invalid_parameter = that field.
  void set_goal(const Goal& goal) noexcept {
    goal_ = goal;
    has_goal_ = true;
    goal_invalid_ = nullptr;
    if constexpr (detail::has_validate<Goal>::value) goal_invalid_ = goal.validate();
    if constexpr (detail::has_set_goal<Heuristic, Goal>::value) heuristic_.set_goal(goal);
    if constexpr (detail::has_set_goal<Connector, Goal>::value) connector_.set_goal(goal);
  }
  const Goal& goal() const noexcept { return goal_; }

  const Params& params() const noexcept { return params_; }
  const char* invalid_parameter() const noexcept { return invalid_; }
  Model& model() noexcept { return model_; }
  const Model& model() const noexcept { return model_; }
  Heuristic& heuristic() noexcept { return heuristic_; }
  const Heuristic& heuristic() const noexcept { return heuristic_; }
  Cost& cost() noexcept { return cost_; }
  Sampler& sampler() noexcept { return sampler_; }
  Connector& connector() noexcept { return connector_; }
  GridPolicy& grid_policy() noexcept { return grid_policy_; }
  const ResultType& result() const noexcept { return result_; }

  //! Optional progress hook, called about every `interval` expansions from inside plan().
  void set_progress_callback(ProgressCallback cb, void* user, int interval = 4096) noexcept {
    progress_ = cb;
    progress_user_ = user;
    progress_interval_ = interval > 0 ? interval : 4096;
  }
  //! Change the wall-clock budget of the next plans (s; <= 0: none) without set_params() (no
  //! allocation): a replanning loop's latency budget.
  void set_time_budget_s(double budget_s) noexcept {
    params_.time_budget_s = std::isfinite(budget_s) && budget_s > 0.0 ? budget_s : 0.0;
  }

  //! The clock plan() reads (time budget, planning_time_s, progress), s on any monotonic scale:
  //! `clock(user)`. nullptr: std::chrono::steady_clock. Flight code passes its own (an RTOS tick,
  //! a simulated clock); it is called once per expansion when a budget is set, and must not block.
  using ClockFn = double (*)(void* user);
  void set_clock(ClockFn clock, void* user = nullptr) noexcept {
    clock_ = clock;
    clock_user_ = user;
  }

  //! Optional cancel flag, read before every expansion: when it reads true, plan() stops with
  //! Status::Cancelled (or Solved, with the incumbent, if there is one). nullptr: none.
  void set_cancel_flag(const std::atomic<bool>* flag) noexcept { cancel_ = flag; }

  //! Plan from `start` to the goal given to set_goal(). Never throws, never allocates; returns
  //! a reference to the planner's own result, valid until the next call.
  const ResultType& plan(const State& start) noexcept { return run(start, nullptr, nullptr, 0); }

  //! set_goal(goal), then plan(start).
  const ResultType& plan(const State& start, const Goal& goal) noexcept {
    set_goal(goal);
    return plan(start);
  }

  //! Plan with a warm start: the `n` (control, duration) pairs (e.g. the rest of the previous
  //! plan) are integrated from `start` through the model, edge by edge with every check, and
  //! each state reached becomes a vertex of the graph, so the search starts from the whole
  //! chain (the deepest vertex, nearest the goal, first) and the connector can take any of them
  //! to the goal. When the chain is valid to its end and ends in the goal, it is the first
  //! incumbent (Result::warm_started) and the search looks for cheaper solutions within the
  //! improvement budget. The chain stops at its first invalid edge. Result::warm_start_vertices
  //! counts the vertices it gave. n is capped at kMaxConnectSegments.
  const ResultType& plan_warm(const State& start, const Control* controls, const double* durations_s,
                              int n) noexcept {
    return run(start, controls, durations_s, n);
  }

 private:
  struct Node {
    State x;
    Control u;      //!< control applied on the edge from the parent
    double g;       //!< cost from the start
    double h;       //!< heuristic
    double t_s;     //!< time from the start
    std::uint32_t parent;
    std::uint32_t depth;
    bool closed;
    bool superseded;
  };
  //! One generated child between the two passes of an expansion.
  struct Child {
    State x{};
    Control u{};
    double g = 0.0;
    double dt_s = 0.0;
    CellKey key{};
  };
  static_assert(std::is_trivially_destructible<State>::value &&
                    std::is_trivially_destructible<Control>::value,
                "State and Control must be trivially destructible (fixed-size vectors are)");

  //! The mutable state of one run(): a member, not locals, so that run() is a short loop of
  //! named steps (each under ~60 lines) and none of it is on the stack.
  struct Search {
    double t0 = 0.0;                  //!< now_s() at the start
    double w = 1.0, w_final = 1.0;    //!< the heuristic weight, and where the anytime schedule ends
    std::uint32_t best = 0;           //!< lowest h seen: the best partial path
    Status stop = Status::OpenListExhausted;
    bool proven = false;
    std::int64_t improve_deadline = 0;  //!< iterations at which improvement stops
    bool restart = false;               //!< set by on_found(): start the search over (restarting A*)
    std::int64_t stored = 0;            //!< nodes stored before the last restart
  };

  //! The planning loop behind plan() and plan_warm().
  const ResultType& run(const State& start, const Control* warm_u, const double* warm_dt,
                        int warm_n) noexcept {
    s_ = Search{};
    s_.t0 = now_s();
    reset_result();
    if (!usable_call(start)) return result_;
    begin_search(start);
    const auto found = [this](std::uint32_t node, int segments, double total) noexcept {
      return on_found(node, segments, total);
    };
    if (goal_.contains(start)) {
      found(0, 0, 0.0);
      s_.proven = true;  // nothing is cheaper than standing still at zero cost
    } else if (warm_n > 0 && warm_u != nullptr && warm_dt != nullptr) {
      seed_chain(warm_u, warm_dt, warm_n, s_.w, found);
    }
    u_ = zero_control();
    while (!s_.proven) {
      if (s_.restart && improving()) restart_search(start);
      if (should_stop()) break;
      report_progress();
      // Step 1: select the vertex with the lowest f.
      const OpenList::Entry top = open_.pop();
      if (!select(top.node)) continue;
      if constexpr (kHasConnector) {
        if (params_.connect_every > 0 && (result_.iterations - 1) % params_.connect_every == 0) {
          try_connect(top.node, found);
          if (s_.restart) continue;
        }
      }
      // Steps 2-5.
      if (!store_children(top.node, generate_children(top.node))) {
        s_.stop = Status::NodeLimit;
        break;
      }
    }
    finish_run();
    return result_;
  }

  //! The checks before any search: parameters, goal, start. False (with the status set) when
  //! the call cannot plan.
  bool usable_call(const State& start) noexcept {
    ResultType& r = result_;
    if (invalid_ != nullptr || !has_goal_ || goal_invalid_ != nullptr) {
      r.status = Status::InvalidParameters;
      r.invalid_parameter = invalid_ != nullptr ? invalid_ : goal_invalid_ != nullptr ? goal_invalid_ : "goal";
      return false;
    }
    if (!start_is_finite(start) || !model_.is_valid(start)) {
      r.status = Status::InvalidStart;
      r.planning_time_s = seconds_since(s_.t0);
      return false;
    }
    return true;
  }

  //! A fresh graph: the seeds reset, the grid and the open list empty, the root stored.
  void begin_search(const State& start) noexcept {
    const Params& p = params_;
    s_.w = p.heuristic_weight;
    s_.w_final = p.final_weight < s_.w ? p.final_weight : s_.w;
    sampler_.reset(p.seed);
    if constexpr (detail::has_reset<Connector>::value) connector_.reset(p.seed);
    if constexpr (detail::has_prepare<Heuristic, State>::value) heuristic_.prepare(start);
    grid_.clear();
    open_.clear();
    incumbent_ = Incumbent{};
    count_ = 0;
    Node& root = new_node(start, zero_control(), 0.0, 0.0, ImplicitGrid::kNone, 0);
    (void)grid_.assign(key_for(start), 0, key_of_fn());  // an empty grid has room for the root
    open_.push({s_.w * root.h, root.h, 0});
    result_.cost_lower_bound = root.h;
  }

  //! Restarting weighted A* (Richter, Thayer & Ruml, ICAPS 2010): forget the graph and search
  //! again from the root with the lower weight, pruning by the incumbent's cost. The incumbent's
  //! path is already in the result.
  void restart_search(const State& start) noexcept {
    s_.restart = false;
    s_.stored += count_;
    count_ = 0;
    s_.best = 0;
    grid_.clear();
    open_.clear();
    Node& rt = new_node(start, zero_control(), 0.0, 0.0, ImplicitGrid::kNone, 0);
    (void)grid_.assign(key_for(start), 0, key_of_fn());  // an empty grid has room for the root
    open_.push({s_.w * rt.h, rt.h, 0});
  }

  bool improving() const noexcept { return params_.improve_until_time_budget || params_.improve_iterations > 0; }
  bool have_incumbent() const noexcept { return incumbent_.node != ImplicitGrid::kNone; }
  auto key_of_fn() const noexcept {
    return [this](std::uint32_t id) noexcept { return key_for(pool_[id].x); };
  }

  //! A new incumbent (node `node`, plus `segments` trailing segments in conn_*, at cost
  //! `total`) when it is cheaper than the one there is: its path goes into the result, the
  //! anytime schedule lowers the weight. Returns whether it was taken.
  [[nodiscard]] bool on_found(std::uint32_t node, int segments, double total) noexcept {
    ResultType& r = result_;
    const Params& p = params_;
    if (have_incumbent() && !(total < incumbent_.cost)) return false;
    incumbent_.node = node;
    incumbent_.cost = total;
    incumbent_.segments = segments;
    Segments& sg = seg_[0];
    for (int i = 0; i < segments; ++i) {
      sg.inc_u[i] = sg.conn_u[i];
      sg.inc_dt[i] = sg.conn_dt[i];
      sg.inc_x[i] = sg.conn_x[i];
    }
    // The incumbent's path goes into the result at once, so that the search may forget its
    // nodes (restart) and still return it.
    extract_path(node, segments);
    r.cost = total;
    const double now = seconds_since(s_.t0);
    if (r.first_solution_time_s < 0.0) {
      r.first_solution_time_s = now;
      r.first_solution_iterations = r.iterations;
      s_.improve_deadline = r.iterations + p.improve_iterations;
    }
    record_improvement(Improvement{now, total, r.iterations});
    if (progress_ != nullptr)
      progress_(Progress{r.iterations, static_cast<std::int64_t>(count_), pool_[s_.best].h, now, total},
                progress_user_);
    // Anytime schedule: lower the weight, then re-key the open list or restart the search.
    if (s_.w > s_.w_final) {
      s_.w = s_.w_final + 0.5 * (s_.w - s_.w_final);
      if (s_.w - s_.w_final < 1e-3) s_.w = s_.w_final;
      if (!p.restart_on_improvement) rekey(s_.w);
    }
    s_.restart = p.restart_on_improvement;
    return true;
  }

  //! Step 6's stopping rules, in their order: the improvement budget, the gap, an empty open
  //! list, the proof, the limits, the cancel flag. True (s_.stop / s_.proven set) to stop.
  bool should_stop() noexcept {
    const Params& p = params_;
    const ResultType& r = result_;
    const bool have = have_incumbent();
    if (have) {
      if (!improving()) return stop_with(Status::Solved);
      if (!p.improve_until_time_budget && r.iterations >= s_.improve_deadline) return stop_with(Status::Solved);
      if (p.improve_gap > 0.0 && incumbent_.cost <= (1.0 + p.improve_gap) * r.cost_lower_bound)
        return stop_with(Status::Solved);  // within improve_gap of the lower bound h(start)
    }
    if (open_.empty()) {
      if (have) s_.proven = true;
      return stop_with(Status::OpenListExhausted);
    }
    if (have && s_.w <= 1.0 && s_.w == s_.w_final && open_.top().f >= incumbent_.cost) {
      s_.proven = true;  // every open vertex costs at least the incumbent (admissible h)
      return true;
    }
    if (r.iterations >= p.max_iterations) return stop_with(Status::IterationLimit);
    if (p.time_budget_s > 0.0 && seconds_since(s_.t0) > p.time_budget_s) return stop_with(Status::TimeLimit);
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) return stop_with(Status::Cancelled);
    return false;
  }
  bool stop_with(Status st) noexcept {
    s_.stop = st;
    return true;
  }

  void report_progress() noexcept {
    const ResultType& r = result_;
    if (progress_ != nullptr && r.iterations > 0 && (r.iterations % progress_interval_) == 0)
      progress_(Progress{r.iterations, static_cast<std::int64_t>(count_), pool_[s_.best].h, seconds_since(s_.t0),
                         have_incumbent() ? incumbent_.cost : kInf},
                progress_user_);
  }

  //! Step 1's filters on the popped vertex `id`: stale, closed, hopeless, or in the goal (a new
  //! incumbent). True when it is to be expanded (it is then closed and counted).
  bool select(std::uint32_t id) noexcept {
    ResultType& r = result_;
    Node& cur = pool_[id];
    if (cur.superseded || cur.closed) return false;
    if (have_incumbent() && !(cur.g + cur.h < incumbent_.cost)) {  // cannot beat the incumbent
      ++r.pruned;
      return false;
    }
    if (goal_.contains(cur.x)) {
      (void)on_found(id, 0, cur.g);  // a goal vertex dearer than the incumbent is just closed
      cur.closed = true;
      return false;
    }
    cur.closed = true;
    ++r.iterations;
    return true;
  }

  //! Steps 2-4, first pass: sample and integrate every child of `parent_id` into batch_, hash
  //! its cell and prefetch the cell's slot and occupant, so the memory latency of the grid
  //! overlaps the integration. Returns the children made. (The second pass, store_children,
  //! looks them up in sample order: the same result as doing both per child.)
  int generate_children(std::uint32_t parent_id) noexcept {
    const Params& p = params_;
    const int n_samples = p.samples_per_expansion;
    const Node& parent = pool_[parent_id];
    Control& u = u_;
    int m = 0;
    for (int k = 0; k < n_samples; ++k) {
      double dt = p.step_s;
      if constexpr (kSamplerDurations) {
        sampler_(parent.x, parent_id, k, n_samples, u, dt);
        if (!(dt > 0.0) || !std::isfinite(dt)) {
          ++result_.rejected;
          continue;
        }
      } else {
        sampler_(parent.x, parent_id, k, n_samples, u);
      }
      Child& c = batch_[static_cast<std::size_t>(m)];
      if (!model_.propagate(parent.x, u, dt, c.x)) {
        ++result_.rejected;
        continue;
      }
      c.u = u;
      c.dt_s = dt;
      c.g = parent.g + cost_(parent.x, u, c.x, dt);
      c.key = key_for(c.x);
      grid_.prefetch(c.key);
      ++m;
    }
    for (int i = 0; i < m; ++i) {  // the occupants whose states the lookup will compare
      const std::uint32_t cand = grid_.first_candidate(batch_[static_cast<std::size_t>(i)].key);
      if (cand != ImplicitGrid::kNone) prefetch_node(cand);
    }
    return m;
  }

  //! Steps 3-5, second pass: each of the `m` children in batch_, in sample order, replaces its
  //! cell's occupant only when cheaper, is pruned by the incumbent, or is stored and pushed.
  //! False when the node pool is full.
  bool store_children(std::uint32_t parent_id, int m) noexcept {
    ResultType& r = result_;
    const auto key_of = key_of_fn();
    const std::uint32_t max_nodes = static_cast<std::uint32_t>(params_.max_nodes);
    for (int i = 0; i < m; ++i) {
      const Child& c = batch_[static_cast<std::size_t>(i)];
      const std::size_t slot = grid_.probe(c.key, key_of);
      const std::uint32_t occupant = grid_.occupant(slot);
      if (occupant != ImplicitGrid::kNone && !(c.g < pool_[occupant].g)) continue;  // keep the occupant
      const double h = heuristic_(c.x);
      if (have_incumbent() && !(c.g + h < incumbent_.cost)) {
        ++r.pruned;  // cannot beat the incumbent: not stored
        continue;
      }
      if (count_ >= max_nodes) return false;
      const std::uint32_t id = count_;
      Node& child = new_node(c.x, c.u, c.g, h, parent_id, pool_[parent_id].depth + 1);
      child.t_s = pool_[parent_id].t_s + c.dt_s;
      if (!grid_.set(slot, c.key, id, key_of)) return false;  // cannot happen: cells <= nodes
      if (occupant != ImplicitGrid::kNone) {
        pool_[occupant].superseded = true;
        ++r.replacements;
      }
      open_.push({c.g + s_.w * h, h, id});
      if (h < pool_[s_.best].h) s_.best = id;
      if (params_.goal_check_on_generation && goal_.contains(c.x)) {
        (void)on_found(id, 0, c.g);
        pool_[id].closed = true;  // a goal vertex is not expanded
        if (!improving() || s_.restart) break;
      }
    }
    return true;
  }

  //! The result's status and counters once the loop has stopped.
  void finish_run() noexcept {
    ResultType& r = result_;
    r.nodes = s_.stored + count_;
    r.optimality_proven = s_.proven;
    if (have_incumbent()) {
      r.status = Status::Solved;  // its path was extracted when it was found
    } else {
      r.status = s_.stop;
      extract_path(s_.best, 0);
    }
    r.planning_time_s = seconds_since(s_.t0);
  }

  static constexpr double kInf = 1e300;

  //! The root's control, initialised (Control{} leaves a fixed-size Eigen vector uninitialised,
  //! and copying it is what g++ -Wmaybe-uninitialized reports): Control::Zero() when the type has
  //! one, else a value-initialised Control. The root's control is never part of a returned plan.
  static Control zero_control() noexcept {
    if constexpr (detail::has_static_zero<Control>::value) return Control::Zero();
    else return Control{};
  }

  struct Incumbent {
    std::uint32_t node = ImplicitGrid::kNone;
    int segments = 0;  //!< trailing segments (connection or warm start) in inc_*
    double cost = kInf;
  };

  Node& new_node(const State& x, const Control& u, double g, double h, std::uint32_t parent,
                 std::uint32_t depth) noexcept {
    Node* n = ::new (static_cast<void*>(&pool_[count_])) Node{x, u, g, h, 0.0, parent, depth,
                                                                 false, false};
    if (parent == ImplicitGrid::kNone) n->h = heuristic_(x);
    ++count_;
    return *n;
  }

  CellKey key_for(const State& x) const noexcept {
    if constexpr (kGridLevels) return grid_.key(x, grid_policy_.level(x));
    return grid_.key(x, 0);
  }

  //! The warm start's chain of vertices from the root (see plan_warm()).
  template <class Found>
  void seed_chain(const Control* u, const double* dt, int n, double w, const Found& found) noexcept {
    const auto key_of = [this](std::uint32_t id) noexcept { return key_for(pool_[id].x); };
    if (n > kMaxConnectSegments) n = kMaxConnectSegments;
    std::uint32_t parent = 0;
    for (int i = 0; i < n; ++i) {
      if (count_ >= static_cast<std::uint32_t>(params_.max_nodes)) return;
      if (!(dt[i] > 0.0) || !std::isfinite(dt[i])) return;
      State next;
      if (!model_.propagate(pool_[parent].x, u[i], dt[i], next)) return;
      const double g = pool_[parent].g + cost_(pool_[parent].x, u[i], next, dt[i]);
      const double h = heuristic_(next);
      const std::uint32_t id = count_;
      Node& nd = new_node(next, u[i], g, h, parent, pool_[parent].depth + 1);
      nd.t_s = pool_[parent].t_s + dt[i];
      const CellKey k = key_for(next);
      const std::size_t slot = grid_.probe(k, key_of);
      if (grid_.occupant(slot) == ImplicitGrid::kNone) (void)grid_.set(slot, k, id, key_of);  // cells <= nodes
      open_.push({g + w * h, h, id});
      ++result_.warm_start_vertices;
      if (goal_.contains(next)) {
        result_.warm_started = true;
        found(id, 0, g);
        pool_[id].closed = true;
        return;
      }
      parent = id;
    }
  }

  //! Integrate n (control, duration) pairs from x into seg_[0].conn_x, accumulating the cost in c.
  bool integrate_segments(const State& from, const Control* u, const double* dt, int n,
                          double& c) noexcept {
    State x = from;
    c = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(dt[i] > 0.0) || !std::isfinite(dt[i])) return false;
      seg_[0].conn_u[i] = u[i];
      seg_[0].conn_dt[i] = dt[i];
      bool ok;
      if constexpr (detail::has_propagate_connection<Model, State, Control>::value)
        ok = model_.propagate_connection(x, u[i], dt[i], seg_[0].conn_x[i]);
      else
        ok = model_.propagate(x, u[i], dt[i], seg_[0].conn_x[i]);
      if (!ok) return false;
      c += cost_(x, u[i], seg_[0].conn_x[i], dt[i]);
      x = seg_[0].conn_x[i];
    }
    return true;
  }

  //! Analytic expansion from vertex `id`: integrate the connector's proposal through the model;
  //! it counts only if every edge is valid and it ends in the goal.
  template <class Found>
  void try_connect(std::uint32_t id, const Found& found) noexcept {
    ++result_.connect_attempts;
    const int n = connector_(pool_[id].x, seg_[0].prop_u, seg_[0].prop_dt, kMaxConnectSegments);
    if (n <= 0 || n > kMaxConnectSegments) return;
    double c = 0.0;
    if (!integrate_segments(pool_[id].x, seg_[0].prop_u, seg_[0].prop_dt, n, c)) return;
    if (!goal_.contains(seg_[0].conn_x[n - 1])) return;
    found(id, n, pool_[id].g + c);
  }

  //! Re-key every open entry for weight w and restore the heap order (no allocation).
  void rekey(double w) noexcept {
    open_.rekey([this, w](std::uint32_t id) noexcept { return pool_[id].g + w * pool_[id].h; });
  }

  void record_improvement(const Improvement& imp) noexcept {
    auto& v = result_.improvements;
    if (v.size() < v.capacity()) v.push_back(imp);  // within the reserved capacity
    else if (!v.empty()) v.back() = imp;
  }

  void prefetch_node(std::uint32_t id) const noexcept {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(&pool_[id].x);
#else
    (void)id;
#endif
  }

  double now_s() const noexcept {
    if (clock_ != nullptr) return clock_(clock_user_);
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  double seconds_since(double t0) const noexcept { return now_s() - t0; }

  //! Bytes the result vectors reserve for paths of `path_cap` states.
  static std::size_t result_bytes(std::size_t path_cap) noexcept {
    const std::size_t per = sizeof(State) + sizeof(Control) + sizeof(double);
    if (path_cap > (static_cast<std::size_t>(-1) / 2) / per) return static_cast<std::size_t>(-1) / 2;
    return path_cap * per + static_cast<std::size_t>(kMaxImprovements) * sizeof(Improvement);
  }
  //! True when `bytes` can be had now (asked for from malloc, which never throws or aborts, and
  //! given back at once).
  static bool probe_memory(std::size_t bytes) noexcept {
    void* p = std::malloc(bytes);
    if (p == nullptr) return false;
    std::free(p);
    return true;
  }

  bool start_is_finite(const State& s) const noexcept {
    for (int j = 0; j < grid_.dims(); ++j)
      if (!std::isfinite(static_cast<double>(s[grid_.index(j)]))) return false;
    return true;
  }

  static const char* validate(const Params& p) noexcept {
    if (!(p.step_s > 0.0) || !std::isfinite(p.step_s)) return "step_s";
    if (p.samples_per_expansion < 1 || p.samples_per_expansion > 65536) return "samples_per_expansion";
    if (p.max_iterations < 1) return "max_iterations";
    if (p.max_nodes < 1 || p.max_nodes >= 0x7FFFFFFF) return "max_nodes";
    if (!std::isfinite(p.time_budget_s) || p.time_budget_s < 0.0) return "time_budget_s";
    if (!(p.heuristic_weight >= 0.0) || !std::isfinite(p.heuristic_weight))
      return "heuristic_weight";
    if (!(p.final_weight >= 0.0) || !std::isfinite(p.final_weight)) return "final_weight";
    if (p.improve_iterations < 0) return "improve_iterations";
    if (!(p.improve_gap >= 0.0) || !std::isfinite(p.improve_gap)) return "improve_gap";
    if (p.connect_every < 0) return "connect_every";
    if (p.grid_dims < 1 || p.grid_dims > kMaxGridDims) return "grid_dims";
    constexpr int state_dim = state_dim_or_zero();
    for (int j = 0; j < p.grid_dims; ++j) {
      if (p.grid_index[j] < 0 || (state_dim > 0 && p.grid_index[j] >= state_dim))
        return "grid_index";
      if (!(p.grid_resolution[j] > 0.0) || !std::isfinite(p.grid_resolution[j]))
        return "grid_resolution";
    }
    return nullptr;
  }

  static constexpr int state_dim_or_zero() noexcept {
    if constexpr (detail::has_fixed_dim<State>::value) return vector_dim<State>;
    return 0;
  }

  void reserve_vectors(std::size_t path_cap) {
    result_.states.reserve(path_cap);
    result_.controls.reserve(path_cap);
    result_.times_s.reserve(path_cap);
    result_.improvements.reserve(static_cast<std::size_t>(kMaxImprovements));
  }

  void reset_result() noexcept {
    ResultType& r = result_;
    r.states.clear();
    r.controls.clear();
    r.times_s.clear();
    r.improvements.clear();
    r.cost = 0.0;
    r.final_heuristic = 0.0;
    r.iterations = r.nodes = r.replacements = r.rejected = r.pruned = r.connect_attempts = 0;
    r.connected_segments = 0;
    r.invalid_parameter = invalid_;
    r.planning_time_s = 0.0;
    r.first_solution_time_s = -1.0;
    r.first_solution_iterations = -1;
    r.optimality_proven = false;
    r.cost_lower_bound = 0.0;
    r.warm_started = false;
    r.warm_start_vertices = 0;
  }

  void extract_path(std::uint32_t last, int segments) noexcept {
    ResultType& r = result_;
    r.connected_segments = 0;
    const Node& end = pool_[last];
    const std::size_t len = static_cast<std::size_t>(end.depth) + 1;
    const std::size_t extra = static_cast<std::size_t>(segments);
    r.states.resize(len + extra);  // within the capacity reserved by set_params: no allocation
    r.times_s.resize(len + extra);
    r.controls.resize(len + extra - 1);
    std::uint32_t i = last;
    for (std::size_t k = len; k-- > 0;) {
      const Node& nd = pool_[i];
      r.states[k] = nd.x;
      r.times_s[k] = nd.t_s;
      if (k > 0) r.controls[k - 1] = nd.u;
      i = nd.parent;
    }
    r.cost = end.g;
    r.final_heuristic = end.h;
    double t = end.t_s;
    for (std::size_t k = 0; k < extra; ++k) {
      r.controls[len - 1 + k] = seg_[0].inc_u[k];
      t += seg_[0].inc_dt[k];
      r.states[len + k] = seg_[0].inc_x[k];
      r.times_s[len + k] = t;
    }
    if (extra > 0) {
      r.final_heuristic = heuristic_(seg_[0].inc_x[extra - 1]);
      r.connected_segments = segments;
    }
  }

  Model model_;
  Heuristic heuristic_;
  Cost cost_;
  Sampler sampler_;
  Connector connector_;
  GridPolicy grid_policy_;
  Goal goal_{};
  bool has_goal_ = false;
  //! The connector's proposal, its integration, and the incumbent's trailing segments: in the
  //! reserved memory (seg_, zeroed), not in the object, so that a Planner is small enough to be
  //! a local on a flight task's stack (sizes: README, "Flight code").
  struct Segments {
    Control prop_u[kMaxConnectSegments];
    double prop_dt[kMaxConnectSegments];
    Control conn_u[kMaxConnectSegments];
    double conn_dt[kMaxConnectSegments];
    State conn_x[kMaxConnectSegments];
    Control inc_u[kMaxConnectSegments];
    double inc_dt[kMaxConnectSegments];
    State inc_x[kMaxConnectSegments];
  };
  detail::Buffer<Segments> seg_;
  const char* goal_invalid_ = nullptr;
  ClockFn clock_ = nullptr;
  void* clock_user_ = nullptr;
  Incumbent incumbent_{};
  Search s_{};
  Control u_ = zero_control();  //!< the sampled control (its last value stays between expansions)
  Params params_{};
  const char* invalid_ = "not configured";
  detail::Buffer<Node> pool_;
  std::uint32_t count_ = 0;
  detail::Buffer<Child> batch_;  //!< the children of one expansion (samples_per_expansion)
  OpenList open_;
  ImplicitGrid grid_;
  ResultType result_;
  ProgressCallback progress_ = nullptr;
  void* progress_user_ = nullptr;
  int progress_interval_ = 4096;
  const std::atomic<bool>* cancel_ = nullptr;
};

//! The planner for a traits bundle: `Traits` names the types (State, Control, Model, Heuristic,
//! Goal, Cost, Sampler and, optionally, Connector and GridPolicy) as member typedefs.
template <class Traits>
using PlannerFor =
    Planner<typename Traits::State, typename Traits::Control, typename Traits::Model,
            typename Traits::Heuristic, typename Traits::Goal, typename Traits::Cost,
            typename Traits::Sampler, detail::connector_of_t<Traits>, detail::grid_policy_of_t<Traits>>;

}  // namespace sbmpo
