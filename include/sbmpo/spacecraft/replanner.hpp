#pragma once
//! @file replanner.hpp
//! Receding-horizon replanning: plan once, then, as the chaser flies the plan and drifts from
//! it, plan again from where it really is, warm-started from the rest of the previous plan.
//!
//! `Replanner` keeps the plan being flown in fixed-capacity buffers (reserved once, like the
//! planner's memory) and, at each `replan(x_now, t_now_s)`, hands the planner the remainder of
//! that plan from t_now (the segment under way shortened to what is left of it) as a warm start
//! (Planner::plan_warm): the remainder, integrated from the new state, seeds the search with a
//! chain of vertices and becomes the first incumbent when it still ends in the goal; the
//! search, the connector and the anytime improvement then work from it within the latency
//! budget. What plan() promises, replan() keeps: no allocation, no exceptions, a bounded time
//! (the budget, plus at most one expansion).
//!
//! A plan longer than the reserved capacity (`max_segments` controls) is never adopted in part:
//! adopt() returns false and leaves nothing adopted (solved() false), and replan() keeps the plan
//! being flown (last_adopted() false, so a caller does not count it as a new plan).
//! sizeof(Replanner) is about 150 bytes: every buffer is reserved by the constructor.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sbmpo::spacecraft {

template <class Checker = NoObstacles, class Dynamics = FreeSpace>
class Replanner {
 public:
  using Facade = RendezvousPlanner<Checker, Dynamics>;
  using ResultType = typename Facade::ResultType;

  //! `planner` must be configured; it is used (not owned) by this object. Reserves room for a
  //! plan of `max_segments` controls (allocates).
  explicit Replanner(Facade& planner, std::size_t max_segments = 4096)
      : planner_(&planner) {
    warm_u_.resize(static_cast<std::size_t>(kMaxConnectSegments), Control::Zero());
    warm_dt_.resize(static_cast<std::size_t>(kMaxConnectSegments), 0.0);
    u_.reserve(max_segments);
    dt_.reserve(max_segments);
    t_.reserve(max_segments + 1);
    states_.reserve(max_segments + 1);
  }

  //! Plan from `start` and adopt the result as the plan being flown (no allocation).
  const ResultType& plan(const State& start) noexcept {
    const ResultType& r = planner_->plan(start);
    last_adopted_ = adopt(r);
    return r;
  }

  //! True when `r` fits in the reserved capacity (it can be adopted whole).
  bool fits(const ResultType& r) const noexcept {
    const std::size_t n = r.controls.size();
    return n <= u_.capacity() && (n == 0 || (r.times_s.size() >= n + 1 && r.states.size() >= n + 1));
  }

  //! Take `r` as the plan being flown (copied). A plan that does not fit (fits()) is not adopted
  //! in part: nothing is adopted, solved() is false, and false is returned.
  [[nodiscard]] bool adopt(const ResultType& r) noexcept {
    if (!fits(r)) {
      u_.clear();
      dt_.clear();
      t_.clear();
      states_.clear();
      solved_ = false;
      t_offset_s_ = 0.0;
      return false;
    }
    const std::size_t n = r.controls.size();
    u_.assign(r.controls.begin(), r.controls.begin() + static_cast<std::ptrdiff_t>(n));
    dt_.clear();
    for (std::size_t i = 0; i < n; ++i) dt_.push_back(r.times_s[i + 1] - r.times_s[i]);
    t_.assign(r.times_s.begin(), r.times_s.begin() + static_cast<std::ptrdiff_t>(n + (n > 0 ? 1 : 0)));
    states_.assign(r.states.begin(), r.states.begin() + static_cast<std::ptrdiff_t>(t_.size()));
    solved_ = r.solved();
    t_offset_s_ = 0.0;
    return true;
  }

  //! Replan from the state `x_now` reached (or estimated) at `t_now_s` on the plan's clock,
  //! within `budget_s` of wall clock (<= 0: the planner's own budget). The new plan starts at
  //! x_now; its times restart at 0 (plan_time_offset_s() gives the old clock's t_now). When the
  //! new plan is not solved, the old one stays adopted and is returned by control_at().
  const ResultType& replan(const State& x_now, double t_now_s, double budget_s) noexcept {
    const ResultType& r = propose(x_now, t_now_s, budget_s);
    if (r.solved()) (void)accept(r, t_now_s);
    else last_adopted_ = false;
    return r;
  }

  //! replan() without adopting anything: the warm-started plan from x_now at t_now_s, for the
  //! caller to check before accept() (flight/guidance.hpp certifies it first). The adopted plan
  //! stays as it was.
  const ResultType& propose(const State& x_now, double t_now_s, double budget_s) noexcept {
    // The remainder of the adopted plan from t_now: the segment under way, shortened, then the
    // rest as it was.
    const double t_rel = t_now_s - t_offset_s_;
    int n = 0;
    for (std::size_t i = 0; i < u_.size() && n < kMaxConnectSegments; ++i) {
      const double t0 = t_[i], t1 = t_[i + 1];
      if (t1 <= t_rel + 1e-9) continue;
      const double d = std::min(t1 - t0, t1 - t_rel);
      if (!(d > 1e-6)) continue;
      warm_u_[static_cast<std::size_t>(n)] = u_[i];
      warm_dt_[static_cast<std::size_t>(n)] = d;
      ++n;
    }
    if (budget_s > 0.0) planner_->set_time_budget_s(budget_s);
    return planner_->plan_warm(x_now, warm_u_.data(), warm_dt_.data(), n);
  }

  //! Adopt `r`, a plan from the state at t_now_s, as the plan being flown (its t = 0 at
  //! t_now_s on the plan clock; no allocation). A plan that does not fit the reserved capacity is
  //! never adopted in part: the old plan stays and false is returned.
  bool accept(const ResultType& r, double t_now_s) noexcept {
    last_adopted_ = fits(r);
    if (!last_adopted_) return false;
    (void)adopt(r);  // fits: cannot fail
    t_offset_s_ = t_now_s;
    return true;
  }

  //! The control the adopted plan holds at `t_s` (plan clock), and whether the plan still has
  //! one (false after its end: the control is then zero).
  bool control_at(double t_s, Control& u) const noexcept {
    const double t = t_s - t_offset_s_;
    for (std::size_t i = 0; i < u_.size(); ++i) {
      if (t >= t_[i] - 1e-12 && t < t_[i + 1]) {
        u = u_[i];
        return true;
      }
    }
    u = Control::Zero();
    return false;
  }
  //! When the adopted plan ends, on the plan's clock.
  double end_time_s() const noexcept { return t_.empty() ? t_offset_s_ : t_offset_s_ + t_.back(); }
  //! The plan clock's time at which the adopted plan's own t = 0 lies.
  double plan_time_offset_s() const noexcept { return t_offset_s_; }
  bool solved() const noexcept { return solved_; }
  //! Whether the last plan() / replan() result was adopted (solved and within the capacity).
  bool last_adopted() const noexcept { return last_adopted_; }
  //! The planner replanning is done with (for a cold plan from the same state: the adopted plan
  //! lives in this object's buffers, so planning with it directly does not disturb that plan).
  Facade& planner() noexcept { return *planner_; }
  const std::vector<State>& states() const noexcept { return states_; }
  const std::vector<Control>& controls() const noexcept { return u_; }
  const std::vector<double>& times_s() const noexcept { return t_; }

 private:
  Facade* planner_;
  std::vector<Control> u_;
  std::vector<double> dt_, t_;
  std::vector<State> states_;
  std::vector<Control> warm_u_;  //!< the warm start handed to plan_warm (kMaxConnectSegments)
  std::vector<double> warm_dt_;
  bool solved_ = false;
  bool last_adopted_ = false;
  double t_offset_s_ = 0.0;
};

}  // namespace sbmpo::spacecraft
