#pragma once
//! @file plant.hpp
//! The TRUTH of a closed-loop simulation as a pluggable plant, and the default one.
//!
//! A Plant is the real vehicle in its real environment: what the simulator (closed_loop.hpp)
//! pushes with the applied controls and reads the true state from. The interface, checked by
//! `check_plant` (static_assert in simulate_run):
//! @code
//! struct MyPlant {
//!   // Start over at the true relative state x_T (target frame T, state.hpp layout) at t_s.
//!   void reset(const State& x_T, double t_s);
//!   // Fly dt_s seconds with the body-frame force and torque `applied_body` held constant
//!   // (thrust N in 0..2, torque N m in 3..5): the plant integrates however it needs to.
//!   void advance(const Control& applied_body, double dt_s);
//!   State state() const;    // the true relative state in T now
//!   double time_s() const;  // the plant's clock, s
//! };
//! @endcode
//! Units SI, frames as in state.hpp. advance() should be noexcept and allocation-free (the
//! simulator calls it once per actuator piece); a plant that owns random disturbances draws them
//! from its own stream (random.hpp, RandomStream::Plant) so it shifts no other model's draws.
//!
//! `ModelPlant<Dynamics>` is the default: the scenario's own dynamics (spacecraft_derivative of
//! model.hpp with the FreeSpace or Hcw policy, the planner's model without a checker), each
//! advance() integrated by RK4 with `refinement` (>= 4) times the sub-steps the planner's model
//! takes over the same interval from the same state (SpacecraftModel::substeps_for: more when the
//! body turns fast), the quaternion renormalised after each sub-step.

#include <algorithm>
#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/limits.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

namespace detail::flight {
template <class P, class = void>
struct plant_shape : std::false_type {};
template <class P>
struct plant_shape<P, std::void_t<decltype(std::declval<P&>().reset(std::declval<const State&>(), 0.0)),
                                  decltype(std::declval<P&>().advance(std::declval<const Control&>(), 0.0)),
                                  decltype(State(std::declval<const P&>().state())),
                                  decltype(static_cast<double>(std::declval<const P&>().time_s()))>>
    : std::true_type {};
}  // namespace detail::flight

//! True when P has the Plant interface (file comment).
template <class P>
struct check_plant : detail::flight::plant_shape<P> {};

//! The default plant (file comment). Cheap to copy; no allocation.
template <class Dynamics = FreeSpace>
class ModelPlant {
 public:
  ModelPlant(const SpacecraftParams& craft, const ModelOptions& model_options, const Dynamics& dynamics,
             int refinement = 4)
      : model_(craft, NoObstacles{}, model_options, dynamics), refinement_(std::min(std::max(4, refinement), limits::kMaxRefinement)) {}

  void reset(const State& x_T, double t_s) noexcept {
    x_ = x_T;
    t_ = t_s;
  }
  void advance(const Control& applied_body, double dt_s) noexcept {
    if (!(dt_s > 0.0)) return;
    // int64 product, capped: refinement x sub-steps cannot overflow (limits.hpp).
    const long long n_wide = static_cast<long long>(refinement_) * static_cast<long long>(model_.substeps_for(x_, dt_s));
    const int n = static_cast<int>(std::min<long long>(std::max<long long>(n_wide, 1), limits::kMaxTruthSubsteps));
    x_ = model_.step(x_, applied_body, dt_s, n);
    t_ += dt_s;
  }
  State state() const noexcept { return x_; }
  double time_s() const noexcept { return t_; }

  int refinement() const noexcept { return refinement_; }
  const SpacecraftModel<NoObstacles, Dynamics>& model() const noexcept { return model_; }

 private:
  SpacecraftModel<NoObstacles, Dynamics> model_;
  int refinement_ = 4;
  State x_ = State::Zero();
  double t_ = 0.0;
};

}  // namespace sbmpo::spacecraft
