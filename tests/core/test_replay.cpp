// The returned trajectory is consistent: replaying the controls through the model from the start
// reproduces every returned state bit for bit (vertices keep their continuous states), even when
// grid cells are coarse and occupants are replaced.
#include <gtest/gtest.h>

#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/sbmpo.hpp"

TEST(Replay, ControlsReproduceStatesExactlyWithCoarseGrid) {
  using DI = sbmpo::models::DoubleIntegrator<3>;
  DI m;
  sbmpo::Params p;
  p.step_s = 0.7;
  p.samples_per_expansion = 12;
  p.max_nodes = 200000;
  p.max_iterations = 100000;
  p.heuristic_weight = 1.5;
  for (int i = 0; i < 6; ++i) p.grid(i, i, 0.5);  // coarse: many cell replacements
  sbmpo::models::DoubleIntegratorMinTime<3> h;
  h.goal.setZero();
  sbmpo::ComponentToleranceGoal<DI::State> goal;
  for (int i = 0; i < 3; ++i) goal.require(i, 0.0, 0.5).require(3 + i, 0.0, 0.3);
  sbmpo::Planner<DI::State, DI::Control, DI, sbmpo::models::DoubleIntegratorMinTime<3>,
                 sbmpo::ComponentToleranceGoal<DI::State>>
      planner(m, h, {}, sbmpo::UniformBoxSampler<DI::Control>(DI::Control::Constant(-1), DI::Control::Constant(1)), p);
  DI::State s0;
  s0 << 6.0, -4.0, 3.0, 0.0, 0.5, 0.0;
  const auto& r = planner.plan(s0, goal);
  ASSERT_TRUE(r.solved());
  EXPECT_GT(r.replacements, 0) << "the test should exercise cell replacement";
  ASSERT_EQ(r.controls.size() + 1, r.states.size());
  DI::State x = s0;
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    DI::State n;
    ASSERT_TRUE(m.propagate(x, r.controls[i], p.step_s, n));
    x = n;
    for (int j = 0; j < 6; ++j) ASSERT_EQ(x[j], r.states[i + 1][j]) << "step " << i;
    EXPECT_DOUBLE_EQ(r.times_s[i + 1], static_cast<double>(i + 1) * p.step_s);
  }
  EXPECT_TRUE(goal.contains(x));
  EXPECT_NEAR(r.cost, p.step_s * static_cast<double>(r.controls.size()), 1e-9);
}
