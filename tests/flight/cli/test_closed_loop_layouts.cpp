// The seeded HCW campaign layouts (examples/closed_loop/): each is the shipped HCW campaign
// (examples/scenarios/paper-cluttered-hcw-closed-loop.yaml, layout 1) with the spheres of
// paper_clutter(seed) for seeds 2..6, and nothing else changed.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
namespace io = sbmpo::io;

TEST(ClosedLoopLayouts, AreThePaperClutterLayouts) {
  const io::LoadedScenario shipped = io::read_scenario(std::string(SBMPO_EXAMPLES_DIR) + "/paper-cluttered-hcw-closed-loop.yaml");
  ASSERT_TRUE(shipped.closed_loop.has_value());
  for (int seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("layout " + std::to_string(seed));
    const io::LoadedScenario s =
        seed == 1 ? shipped
                  : io::read_scenario(std::string(SBMPO_EXAMPLES_DIR) + "/../closed_loop/paper-cluttered-hcw-closed-loop-layout-" +
                                      std::to_string(seed) + ".yaml");
    const std::vector<sc::SphereObstacle> expect = sc::paper_clutter(static_cast<std::uint64_t>(seed));
    ASSERT_EQ(s.problem.obstacles.size(), expect.size());
    for (std::size_t i = 0; i < expect.size(); ++i) {
      const auto* sphere = std::get_if<sc::obstacles::Sphere>(&s.problem.obstacles[i].shape);
      ASSERT_NE(sphere, nullptr);
      EXPECT_LE((sphere->center_m - expect[i].center_m).cwiseAbs().maxCoeff(), 5e-4);
      EXPECT_NEAR(sphere->radius_m, expect[i].radius_m, 5e-4);
    }
    EXPECT_EQ(s.problem.start, shipped.problem.start);
    EXPECT_EQ(s.problem.goal.position_m, shipped.problem.goal.position_m);
    EXPECT_EQ(s.problem.dynamics.mean_motion_radps, shipped.problem.dynamics.mean_motion_radps);
    ASSERT_TRUE(s.closed_loop.has_value());
    EXPECT_EQ(s.closed_loop->runs, shipped.closed_loop->runs);
    EXPECT_EQ(s.closed_loop->seed, shipped.closed_loop->seed);
    EXPECT_EQ(s.closed_loop->replan_budget_expansions, shipped.closed_loop->replan_budget_expansions);
    EXPECT_EQ(s.closed_loop->dispersions.navigation_position_m, shipped.closed_loop->dispersions.navigation_position_m);
    EXPECT_EQ(s.closed_loop->dispersions.thrust_misalignment_deg, shipped.closed_loop->dispersions.thrust_misalignment_deg);
  }
}
