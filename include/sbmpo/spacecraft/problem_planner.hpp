#pragma once
//! @file problem_planner.hpp
//! Plans a whole Problem (problem.hpp), choosing the dynamics at run time from
//! `Problem::dynamics`: the facade (rendezvous.hpp) is a compile-time template on the dynamics
//! policy; this holds one facade per policy (created on first use, kept and reconfigured after
//! that) and forwards to the one the problem asks for. The obstacle environment `Checker` is
//! built by the caller from the same Problem.

#include <memory>

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sbmpo::spacecraft {

template <class Checker>
class ProblemPlanner {
 public:
  using FreeSpacePlanner = RendezvousPlanner<Checker, FreeSpace>;
  using HcwPlanner = RendezvousPlanner<Checker, Hcw>;
  using ResultType = Result<State, Control>;

  //! Configure for `problem` with the environment `checker` built from it (allocates, or reuses
  //! what an earlier configure() reserved). Returns the offending field as the YAML names it.
  ProblemError configure(const Problem& problem, Checker checker) {
    if (ProblemError e = problem.validate()) {
      active_ = DynamicsChoice::Model::FreeSpace;
      ready_ = false;
      last_status_ = Status::InvalidParameters;
      return e;
    }
    active_ = problem.dynamics.model;
    ProblemError e;
    if (active_ == DynamicsChoice::Model::Hcw) {
      if (!hcw_) hcw_ = std::make_unique<HcwPlanner>();
      e = hcw_->configure(problem, std::move(checker),
                          Hcw(problem.dynamics.mean_motion_radps, problem.dynamics.gravity_gradient));
      last_status_ = hcw_->last_status();
    } else {
      if (!free_) free_ = std::make_unique<FreeSpacePlanner>();
      e = free_->configure(problem, std::move(checker), FreeSpace{});
      last_status_ = free_->last_status();
    }
    ready_ = !e;
    return e;
  }

  //! What the last configure() returned (Ok, InvalidParameters or OutOfMemory).
  Status last_status() const noexcept { return last_status_; }
  const char* dynamics_name() const noexcept {
    return active_ == DynamicsChoice::Model::Hcw ? Hcw::kName : FreeSpace::kName;
  }

  const ResultType& plan() noexcept {
    return visit([](auto& p) -> const ResultType& { return p.plan(); });
  }
  const ResultType& plan(const State& start) noexcept {
    return visit([&](auto& p) -> const ResultType& { return p.plan(start); });
  }
  const ResultType& plan_warm(const State& start, const Control* u, const double* dt, int n) noexcept {
    return visit([&](auto& p) -> const ResultType& { return p.plan_warm(start, u, dt, n); });
  }
  void set_goal(const GoalRegion& goal) noexcept {
    visit_void([&](auto& p) { p.set_goal(goal); });
  }
  void set_time_budget_s(double s) noexcept {
    visit_void([&](auto& p) { p.set_time_budget_s(s); });
  }
  void set_cancel_flag(const std::atomic<bool>* flag) noexcept {
    visit_void([&](auto& p) { p.set_cancel_flag(flag); });
  }
  void set_progress_callback(ProgressCallback cb, void* user, int interval = 4096) noexcept {
    visit_void([&](auto& p) { p.set_progress_callback(cb, user, interval); });
  }
  bool prefault(bool lock = false) noexcept {
    bool ok = true;
    visit_void([&](auto& p) { ok = p.prefault(lock); });
    return ok;
  }
  TrajectoryMetrics metrics(const ResultType& r) const {
    if (!ready_) return TrajectoryMetrics{};
    return active_ == DynamicsChoice::Model::Hcw ? hcw_->metrics(r) : free_->metrics(r);
  }
  const char* invalid_parameter() const noexcept {
    if (active_ == DynamicsChoice::Model::Hcw) return hcw_ ? hcw_->invalid_parameter() : "not configured";
    return free_ ? free_->invalid_parameter() : "not configured";
  }
  //! What the obstacle bound did in the last plan (nullptr when planner.obstacle_bound is off).
  const ObstacleBoundStats* obstacle_bound_stats() const noexcept {
    if (!ready_) return nullptr;
    return active_ == DynamicsChoice::Model::Hcw ? hcw_->obstacle_bound_stats() : free_->obstacle_bound_stats();
  }
  //! The facades, for what the forwarding above does not cover (nullptr until first used).
  FreeSpacePlanner* free_space() noexcept { return free_.get(); }
  HcwPlanner* hcw() noexcept { return hcw_.get(); }

 private:
  template <class F>
  const ResultType& visit(F&& f) noexcept {
    if (ready_) {
      if (active_ == DynamicsChoice::Model::Hcw) return f(*hcw_);
      return f(*free_);
    }
    empty_.status = Status::InvalidParameters;
    empty_.invalid_parameter = "not configured";
    return empty_;
  }
  template <class F>
  void visit_void(F&& f) noexcept {
    if (!ready_) return;
    if (active_ == DynamicsChoice::Model::Hcw) f(*hcw_);
    else f(*free_);
  }

  std::unique_ptr<FreeSpacePlanner> free_;
  std::unique_ptr<HcwPlanner> hcw_;
  DynamicsChoice::Model active_ = DynamicsChoice::Model::FreeSpace;
  bool ready_ = false;
  Status last_status_ = Status::InvalidParameters;
  ResultType empty_{};
};

}  // namespace sbmpo::spacecraft
