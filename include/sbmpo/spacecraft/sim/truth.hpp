#pragma once
//! @file truth.hpp
//! The truth model of a campaign (closed_loop.truth in the YAML) and the plant it makes:
//!   model: planner   the scenario's own dynamics, finer RK4 steps (flight/plant.hpp's
//!                    ModelPlant; the default)
//!   model: two_body  two-body motion in inertial space, optional J2 (two_body.hpp); needs the
//!                    orbital (hcw) dynamics block: its mean motion sizes the target's orbit.
//! TruthPlant<Dynamics> holds both and dispatches at run time, so a campaign compiles
//! simulate_run once per dynamics whatever the truth (a Plant of flight/plant.hpp's interface).

#include <type_traits>

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/flight/plant.hpp"
#include "sbmpo/spacecraft/sim/two_body.hpp"

namespace sbmpo::spacecraft::sim {

enum class TruthModel { Planner, TwoBody };

inline const char* truth_model_name(TruthModel m) noexcept {
  return m == TruthModel::TwoBody ? "two_body" : "planner";
}

struct TruthOptions {
  TruthModel model = TruthModel::Planner;
  //! model: two_body. Its mean_motion_radps is filled from the dynamics (two_body_options_for).
  TwoBodyOptions two_body;

  //! nullptr, or the YAML key of the first bad setting, for a scenario whose dynamics are
  //! orbital (`orbital`: Hcw) or not (FreeSpace: two_body is not defined there).
  const char* validate(bool orbital, double mean_motion_radps) const noexcept {
    if (model == TruthModel::Planner) return nullptr;
    if (!orbital) return "closed_loop.truth.model";
    TwoBodyOptions o = two_body;
    o.mean_motion_radps = mean_motion_radps;
    return o.validate();
  }
};

//! The two-body options of `t` for a target whose circular mean motion is that of `hcw`.
inline TwoBodyOptions two_body_options_for(const TruthOptions& t, const Hcw& hcw) noexcept {
  TwoBodyOptions o = t.two_body;
  o.mean_motion_radps = hcw.mean_motion_radps;
  o.gravity_gradient = o.gravity_gradient || hcw.gravity_gradient;
  return o;
}
//! Free space has no orbit: options a TwoBodyPlant refuses (it is never flown there).
inline TwoBodyOptions two_body_options_for(const TruthOptions& t, const FreeSpace&) noexcept {
  TwoBodyOptions o = t.two_body;
  o.mean_motion_radps = 0.0;
  return o;
}

//! The truth plant `TruthOptions` names (file comment). Meets check_plant; noexcept,
//! allocation-free. Under FreeSpace the two-body choice is not defined: validate() rejects it,
//! and here it is the planner truth.
template <class Dynamics>
class TruthPlant {
 public:
  //! `refinement`: the planner truth's sub-steps per planner sub-step (ClosedLoopOptions').
  TruthPlant(const TruthOptions& t, const SpacecraftParams& craft, const ModelOptions& model_options,
             const Dynamics& dynamics, int refinement = 4) noexcept
      : model_(craft, model_options, dynamics, refinement), two_body_(craft, two_body_options_for(t, dynamics)),
        two_body_on_(std::is_same<Dynamics, Hcw>::value && t.model == TruthModel::TwoBody) {}

  void reset(const State& x_T, double t_s) noexcept {
    if (two_body_on_) two_body_.reset(x_T, t_s);
    else model_.reset(x_T, t_s);
  }
  void advance(const Control& applied_body, double dt_s) noexcept {
    if (two_body_on_) two_body_.advance(applied_body, dt_s);
    else model_.advance(applied_body, dt_s);
  }
  State state() const noexcept { return two_body_on_ ? two_body_.state() : model_.state(); }
  double time_s() const noexcept { return two_body_on_ ? two_body_.time_s() : model_.time_s(); }
  //! False when the two-body integration failed (two_body().status() says why) or its settings
  //! are unusable; the planner truth has no failure.
  bool ok() const noexcept { return !two_body_on_ || two_body_.ok(); }
  TruthModel model() const noexcept { return two_body_on_ ? TruthModel::TwoBody : TruthModel::Planner; }
  const TwoBodyPlant& two_body() const noexcept { return two_body_; }
  const ModelPlant<Dynamics>& planner_model() const noexcept { return model_; }

 private:
  ModelPlant<Dynamics> model_;
  TwoBodyPlant two_body_;
  bool two_body_on_ = false;
};

static_assert(check_plant<TruthPlant<Hcw>>::value, "TruthPlant meets the Plant interface");

}  // namespace sbmpo::spacecraft::sim
