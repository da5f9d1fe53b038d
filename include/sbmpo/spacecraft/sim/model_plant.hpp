#pragma once
//! @file model_plant.hpp
//! The `planner` truth as a Plant (interfaces.hpp): the scenario's own dynamics (model.hpp with
//! the FreeSpace or Hcw policy), integrated by the planner's RK4 with `refinement` times the
//! sub-steps the planner's model would take over the same interval, the quaternion
//! renormalised after each sub-step. This is what closed_loop.hpp's simulate_run() flies
//! today, packaged behind the Plant seam so that it and the two-body truth (two_body.hpp) are
//! interchangeable. Allocation-free.

#include <algorithm>

#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/sim/interfaces.hpp"

namespace sbmpo::spacecraft::sim {

template <class Dynamics>
class ModelPlant {
 public:
  //! `refinement` < 4 is raised to 4, as in closed_loop.hpp.
  explicit ModelPlant(const SpacecraftParams& craft = SpacecraftParams{},
                      const ModelOptions& model_options = ModelOptions{}, const Dynamics& dynamics = Dynamics{},
                      int refinement = 4) noexcept
      : model_(craft, NoObstacles{}, model_options, dynamics), refine_(std::max(4, refinement)) {}

  void reset(const State& x_T, double t_s) noexcept {
    x_ = x_T;
    t_ = t_s;
  }
  void advance(const Control& applied_body, double dt_s) noexcept {
    if (!(dt_s > 0.0)) return;
    const int n = refine_ * model_.substeps_for(x_, dt_s);
    x_ = model_.step(x_, applied_body, dt_s, n);
    t_ += dt_s;
  }
  State state() const noexcept { return x_; }
  double time_s() const noexcept { return t_; }
  //! False when the craft or the dynamics are unusable (the model's params_error() names it)
  //! or the state is no longer finite.
  bool ok() const noexcept { return model_.params_error() == nullptr && x_.allFinite(); }
  const SpacecraftModel<NoObstacles, Dynamics>& model() const noexcept { return model_; }

 private:
  SpacecraftModel<NoObstacles, Dynamics> model_;
  int refine_ = 4;
  State x_ = State::Zero();
  double t_ = 0.0;
};

static_assert(check_plant<ModelPlant<FreeSpace>>::value, "ModelPlant meets the Plant interface");

}  // namespace sbmpo::spacecraft::sim
