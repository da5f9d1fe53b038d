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
//! Vertices keep their true continuous states, so replaying the returned controls through the
//! model reproduces the returned states. A replaced occupant is marked superseded (its children,
//! built from its own state, keep a consistent chain) and is skipped when popped.
//!
//! Memory: the constructor (or set_params) allocates the node pool, the heap, the grid and the
//! result buffers from the capacity parameters. plan() allocates nothing and throws nothing.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sbmpo/concepts.hpp"
#include "sbmpo/costs.hpp"
#include "sbmpo/implicit_grid.hpp"
#include "sbmpo/open_list.hpp"
#include "sbmpo/params.hpp"
#include "sbmpo/result.hpp"
#include "sbmpo/samplers.hpp"

namespace sbmpo {

//! Passed to the optional progress callback about every `progress_interval` expansions.
struct Progress {
  std::int64_t iterations;
  std::int64_t nodes;
  double best_heuristic;
  double elapsed_s;
};
using ProgressCallback = void (*)(const Progress&, void* user);

template <class State, class Control, class Model, class Heuristic, class Goal,
          class Cost = ElapsedTimeCost, class Sampler = UniformBoxSampler<Control>,
          class Connector = NoConnector>
class Planner {
  static_assert(
      check_interfaces<State, Control, Model, Heuristic, Goal, Cost, Sampler, Connector>::value,
      "sbmpo interface check");
  static constexpr bool kHasConnector = !std::is_same<Connector, NoConnector>::value;

 public:
  using ResultType = Result<State, Control>;

  explicit Planner(Model model = Model{}, Heuristic heuristic = Heuristic{}, Cost cost = Cost{},
                   Sampler sampler = Sampler{}, const Params& params = Params{},
                   Connector connector = Connector{})
      : model_(std::move(model)),
        heuristic_(std::move(heuristic)),
        cost_(std::move(cost)),
        sampler_(std::move(sampler)),
        connector_(std::move(connector)) {
    set_params(params);
  }

  //! Validate `p` and allocate the search memory it asks for. Returns InvalidParameters (and
  //! keeps the planner unusable until a valid set is given) when a parameter is out of range;
  //! `invalid_parameter()` names it. This is the only call that allocates.
  Status set_params(const Params& p) {
    params_ = p;
    invalid_ = validate(p);
    if (invalid_ != nullptr) return Status::InvalidParameters;
    const std::size_t n = static_cast<std::size_t>(p.max_nodes);
    if (pool_.size() < n) pool_.resize(n);
    open_.reserve(n);
    batch_.resize(static_cast<std::size_t>(p.samples_per_expansion));
    grid_.reserve(p.grid_dims, p.grid_index, p.grid_resolution, n);
    const std::size_t path_cap =
        std::min<std::size_t>(n, static_cast<std::size_t>(p.max_iterations) + 1) + 1 +
        static_cast<std::size_t>(kMaxConnectSegments);
    result_.states.reserve(path_cap);
    result_.controls.reserve(path_cap);
    result_.times_s.reserve(path_cap);
    return Status::Solved;
  }

  const Params& params() const noexcept { return params_; }
  const char* invalid_parameter() const noexcept { return invalid_; }
  Model& model() noexcept { return model_; }
  const Model& model() const noexcept { return model_; }
  Heuristic& heuristic() noexcept { return heuristic_; }
  Cost& cost() noexcept { return cost_; }
  Sampler& sampler() noexcept { return sampler_; }
  Connector& connector() noexcept { return connector_; }
  const ImplicitGrid& grid() const noexcept { return grid_; }
  const ResultType& result() const noexcept { return result_; }

  //! Optional progress hook, called about every `interval` expansions from inside plan().
  void set_progress_callback(ProgressCallback cb, void* user, int interval = 4096) noexcept {
    progress_ = cb;
    progress_user_ = user;
    progress_interval_ = interval > 0 ? interval : 4096;
  }

  //! Plan from `start` to `goal`. Never throws, never allocates; returns a reference to the
  //! planner's own result, valid until the next call.
  const ResultType& plan(const State& start, const Goal& goal) noexcept {
    const auto t0 = std::chrono::steady_clock::now();
    ResultType& r = result_;
    r.states.clear();
    r.controls.clear();
    r.times_s.clear();
    r.cost = 0.0;
    r.final_heuristic = 0.0;
    r.iterations = r.nodes = r.replacements = r.rejected = r.connect_attempts = 0;
    r.connected_segments = 0;
    best_count_ = 0;
    best_node_ = ImplicitGrid::kNone;
    best_total_ = 0.0;
    r.invalid_parameter = invalid_;
    r.planning_time_s = 0.0;
    if (invalid_ != nullptr) {
      r.status = Status::InvalidParameters;
      return r;
    }
    if (!start_is_finite(start) || !model_.is_valid(start)) {
      r.status = Status::InvalidStart;
      r.planning_time_s = seconds_since(t0);
      return r;
    }

    const Params& p = params_;
    const double w = p.heuristic_weight;
    const double dt = p.step_s;
    const int n_samples = p.samples_per_expansion;
    const std::uint32_t max_nodes = static_cast<std::uint32_t>(p.max_nodes);
    const bool timed = p.time_budget_s > 0.0;

    sampler_.reset(p.seed);
    grid_.clear();
    open_.clear();

    std::uint32_t count = 0;
    Node& root = pool_[count];
    root.x = start;
    root.g = 0.0;
    root.h = heuristic_(start);
    root.parent = ImplicitGrid::kNone;
    root.depth = 0;
    root.closed = false;
    root.superseded = false;
    const auto key_of = [this](std::uint32_t id) noexcept { return grid_.key(pool_[id].x); };
    grid_.assign(grid_.key(start), count, key_of);
    open_.push({w * root.h, root.h, count});
    ++count;

    std::uint32_t best = 0;  // lowest h seen: the best partial path
    std::uint32_t final_node = ImplicitGrid::kNone;
    Status status = Status::OpenListExhausted;

    if (goal.contains(start)) {
      final_node = 0;
      status = Status::Solved;
    }

    Control u{};
    std::int64_t connect_deadline = 0;  // with connect_patience: stop looking for better ones here
    while (final_node == ImplicitGrid::kNone) {
      if (best_node_ != ImplicitGrid::kNone &&
          (open_.empty() || r.iterations >= connect_deadline || open_.top().f >= best_total_)) {
        status = Status::Solved;  // the best connection found: nothing cheaper is left in reach
        break;
      }
      if (open_.empty()) {
        status = Status::OpenListExhausted;
        break;
      }
      if (r.iterations >= p.max_iterations) {
        status = Status::IterationLimit;
        break;
      }
      if (timed && (r.iterations & 63) == 0 && seconds_since(t0) > p.time_budget_s) {
        status = Status::TimeLimit;
        break;
      }
      if (progress_ != nullptr && r.iterations > 0 && (r.iterations % progress_interval_) == 0) {
        progress_(Progress{r.iterations, static_cast<std::int64_t>(count), pool_[best].h,
                           seconds_since(t0)},
                  progress_user_);
      }

      // Step 1: select the vertex with the lowest f.
      const OpenList::Entry top = open_.pop();
      Node& cur = pool_[top.node];
      if (cur.superseded || cur.closed) continue;
      if (goal.contains(cur.x)) {
        final_node = top.node;
        status = Status::Solved;
        break;
      }
      cur.closed = true;
      ++r.iterations;
      if constexpr (kHasConnector) {
        if (p.connect_every > 0 && (r.iterations - 1) % p.connect_every == 0) {
          const bool first = best_node_ == ImplicitGrid::kNone;
          if (try_connect(top.node, goal) && first) {
            if (p.connect_patience == 0) {
              status = Status::Solved;
              break;
            }
            connect_deadline = r.iterations + p.connect_patience;
          }
        }
      }

      bool full = false;
      // Steps 2-5, in two passes so the memory latency of the grid overlaps the integration:
      // (1) sample and integrate every child, hash its cell and prefetch the cell's slot and
      // occupant; (2) look each child up in the grid, in sample order, and store it. The result
      // is the same as doing both per child: the samples and the insertion order do not change.
      int m = 0;
      {
        const Node& parent = pool_[top.node];
        for (int k = 0; k < n_samples; ++k) {
          sampler_(parent.x, top.node, k, n_samples, u);
          Child& c = batch_[static_cast<std::size_t>(m)];
          if (!model_.propagate(parent.x, u, dt, c.x)) {
            ++r.rejected;
            continue;
          }
          c.u = u;
          c.g = parent.g + cost_(parent.x, u, c.x, dt);
          c.key = grid_.key(c.x);
          grid_.prefetch(c.key);
          ++m;
        }
        for (int i = 0; i < m; ++i) {  // the occupants whose states the lookup will compare
          const std::uint32_t cand = grid_.first_candidate(batch_[static_cast<std::size_t>(i)].key);
          if (cand != ImplicitGrid::kNone) prefetch_node(cand);
        }
      }
      for (int i = 0; i < m; ++i) {
        const Child& c = batch_[static_cast<std::size_t>(i)];
        const std::size_t slot = grid_.probe(c.key, key_of);
        const std::uint32_t occupant = grid_.occupant(slot);
        if (occupant != ImplicitGrid::kNone) {
          if (!(c.g < pool_[occupant].g)) continue;  // not cheaper: keep the occupant
        }
        if (count >= max_nodes) {
          full = true;
          break;
        }
        if (occupant != ImplicitGrid::kNone) {
          pool_[occupant].superseded = true;
          ++r.replacements;
        }
        Node& child = pool_[count];
        child.x = c.x;
        child.u = c.u;
        child.g = c.g;
        child.h = heuristic_(c.x);
        child.parent = top.node;
        child.depth = pool_[top.node].depth + 1;
        child.closed = false;
        child.superseded = false;
        grid_.set(slot, c.key, count);
        open_.push({c.g + w * child.h, child.h, count});
        if (child.h < pool_[best].h) best = count;
        const std::uint32_t id = count++;
        if (p.goal_check_on_generation && goal.contains(c.x)) {
          final_node = id;
          status = Status::Solved;
          break;
        }
      }
      if (full) {
        status = Status::NodeLimit;
        break;
      }
    }

    // A connection found on the way wins over a sampled goal vertex only when cheaper; it also
    // stands when a limit stopped the search that was looking for a better one.
    if (best_node_ != ImplicitGrid::kNone &&
        (final_node == ImplicitGrid::kNone || best_total_ < pool_[final_node].g)) {
      final_node = best_node_;
      status = Status::Solved;
    } else {
      best_count_ = 0;
    }
    r.nodes = count;
    r.status = status;
    extract_path(final_node != ImplicitGrid::kNone ? final_node : best, dt);
    r.planning_time_s = seconds_since(t0);
    return r;
  }

 private:
  struct Node {
    State x{};
    Control u{};  //!< control applied on the edge from the parent
    double g = 0.0;
    double h = 0.0;
    std::uint32_t parent = ImplicitGrid::kNone;
    std::uint32_t depth = 0;
    bool closed = false;
    bool superseded = false;
  };

  //! Analytic expansion from vertex `id`: integrate the connector's proposal through the model;
  //! it counts only if every edge is valid and it ends in the goal, and it is kept (in best_*)
  //! when it is cheaper than any connection found before.
  bool try_connect(std::uint32_t id, const Goal& goal) noexcept {
    ++result_.connect_attempts;
    const int n = connector_(pool_[id].x, conn_u_, conn_dt_, kMaxConnectSegments);
    if (n <= 0 || n > kMaxConnectSegments) return false;
    State x = pool_[id].x;
    double c = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!(conn_dt_[i] > 0.0) || !std::isfinite(conn_dt_[i])) return false;
      bool ok;
      if constexpr (detail::has_propagate_connection<Model, State, Control>::value)
        ok = model_.propagate_connection(x, conn_u_[i], conn_dt_[i], conn_x_[i]);
      else
        ok = model_.propagate(x, conn_u_[i], conn_dt_[i], conn_x_[i]);
      if (!ok) return false;
      c += cost_(x, conn_u_[i], conn_x_[i], conn_dt_[i]);
      x = conn_x_[i];
    }
    if (!goal.contains(x)) return false;
    const double total = pool_[id].g + c;
    if (best_node_ == ImplicitGrid::kNone || total < best_total_) {
      for (int i = 0; i < n; ++i) {
        best_u_[i] = conn_u_[i];
        best_dt_[i] = conn_dt_[i];
        best_x_[i] = conn_x_[i];
      }
      best_count_ = n;
      best_cost_ = c;
      best_total_ = total;
      best_node_ = id;
    }
    return true;
  }

  //! One generated child between the two passes of an expansion.
  struct Child {
    State x{};
    Control u{};
    double g = 0.0;
    CellKey key{};
  };

  void prefetch_node(std::uint32_t id) const noexcept {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(&pool_[id].x);
#else
    (void)id;
#endif
  }

  static double seconds_since(std::chrono::steady_clock::time_point t0) noexcept {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  bool start_is_finite(const State& s) const noexcept {
    for (int j = 0; j < grid_.dims(); ++j)
      if (!std::isfinite(static_cast<double>(s[grid_.index(j)]))) return false;
    return true;
  }

  static const char* validate(const Params& p) noexcept {
    if (!(p.step_s > 0.0) || !std::isfinite(p.step_s)) return "step_s";
    if (p.samples_per_expansion < 1) return "samples_per_expansion";
    if (p.max_iterations < 1) return "max_iterations";
    if (p.max_nodes < 1 || p.max_nodes >= 0x7FFFFFFF) return "max_nodes";
    if (!std::isfinite(p.time_budget_s) || p.time_budget_s < 0.0) return "time_budget_s";
    if (!(p.heuristic_weight >= 0.0) || !std::isfinite(p.heuristic_weight))
      return "heuristic_weight";
    if (p.connect_every < 0) return "connect_every";
    if (p.connect_patience < 0) return "connect_patience";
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

  void extract_path(std::uint32_t last, double dt) noexcept {
    ResultType& r = result_;
    const Node& end = pool_[last];
    const std::size_t len = static_cast<std::size_t>(end.depth) + 1;
    const std::size_t extra = last == best_node_ ? static_cast<std::size_t>(best_count_) : 0u;
    r.states.resize(len + extra);  // within the capacity reserved by set_params: no allocation
    r.times_s.resize(len + extra);
    r.controls.resize(len + extra - 1);
    std::uint32_t i = last;
    for (std::size_t k = len; k-- > 0;) {
      const Node& nd = pool_[i];
      r.states[k] = nd.x;
      r.times_s[k] = static_cast<double>(k) * dt;
      if (k > 0) r.controls[k - 1] = nd.u;
      i = nd.parent;
    }
    r.cost = end.g;
    r.final_heuristic = end.h;
    double t = static_cast<double>(len - 1) * dt;
    for (std::size_t k = 0; k < extra; ++k) {
      r.controls[len - 1 + k] = best_u_[k];
      t += best_dt_[k];
      r.states[len + k] = best_x_[k];
      r.times_s[len + k] = t;
    }
    if (extra > 0) {
      r.cost += best_cost_;
      r.final_heuristic = heuristic_(best_x_[extra - 1]);
      r.connected_segments = best_count_;
    }
  }

  Model model_;
  Heuristic heuristic_;
  Cost cost_;
  Sampler sampler_;
  Connector connector_;
  Control conn_u_[kMaxConnectSegments]{};
  double conn_dt_[kMaxConnectSegments]{};
  State conn_x_[kMaxConnectSegments]{};
  Control best_u_[kMaxConnectSegments]{};  // the cheapest accepted connection so far
  double best_dt_[kMaxConnectSegments]{};
  State best_x_[kMaxConnectSegments]{};
  int best_count_ = 0;
  double best_cost_ = 0.0, best_total_ = 0.0;
  std::uint32_t best_node_ = ImplicitGrid::kNone;
  Params params_{};
  const char* invalid_ = "not configured";
  std::vector<Node> pool_;
  std::vector<Child> batch_;  //!< the children of one expansion (samples_per_expansion)
  OpenList open_;
  ImplicitGrid grid_;
  ResultType result_;
  ProgressCallback progress_ = nullptr;
  void* progress_user_ = nullptr;
  int progress_interval_ = 4096;
};

}  // namespace sbmpo
