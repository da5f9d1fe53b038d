#pragma once
//! @file truth.hpp
//! The truth model of a campaign (closed_loop.truth in the YAML) and the plant it makes:
//!   model: planner   the scenario's own dynamics, finer RK4 steps (model_plant.hpp; the default)
//!   model: two_body  two-body motion in inertial space, optional J2 (two_body.hpp); needs the
//!                    orbital (hcw) dynamics block: its mean motion sizes the target's orbit.
//! with_truth_plant() builds the chosen plant and hands it to a callable, so the simulator is
//! written once against the Plant interface (interfaces.hpp) and compiled for both.

#include <type_traits>
#include <utility>

#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/sim/model_plant.hpp"
#include "sbmpo/spacecraft/sim/two_body.hpp"

namespace sbmpo::spacecraft::sim {

enum class TruthModel { Planner, TwoBody };

inline const char* truth_model_name(TruthModel m) noexcept {
  return m == TruthModel::TwoBody ? "two_body" : "planner";
}

struct TruthOptions {
  TruthModel model = TruthModel::Planner;
  //! model: two_body. Its mean_motion_radps is filled from the dynamics by with_truth_plant().
  TwoBodyOptions two_body;
  int refinement = 4;  //!< model: planner: truth sub-steps per planner sub-step (>= 4)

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

//! Build the truth plant that `t` names for a scenario with `dynamics` and call f(plant) (a
//! ModelPlant<Dynamics> or a TwoBodyPlant); returns f's result. Under FreeSpace the two-body
//! choice is not defined: validate() rejects it, and here it falls back to the planner truth.
template <class Dynamics, class F>
decltype(auto) with_truth_plant(const TruthOptions& t, const SpacecraftParams& craft, const ModelOptions& model_options,
                                const Dynamics& dynamics, F&& f) {
  if constexpr (std::is_same<Dynamics, Hcw>::value) {
    if (t.model == TruthModel::TwoBody) {
      TwoBodyPlant plant(craft, two_body_options_for(t, dynamics));
      return std::forward<F>(f)(plant);
    }
  }
  ModelPlant<Dynamics> plant(craft, model_options, dynamics, t.refinement);
  return std::forward<F>(f)(plant);
}

}  // namespace sbmpo::spacecraft::sim
