// The backward-integration property test of tests/spacecraft/test_heuristic_backward.cpp at
// 100 000 programs per heuristic and case (ctest label `slow`: ctest -L slow). Each TEST is one
// ctest test and runs in well under a minute in Release on a 2-core machine.

#include <gtest/gtest.h>

#include "../spacecraft/heuristic_backward.hpp"

namespace {

constexpr long kPrograms = 100000;

void expect_admissible(const hb::Suite& s) {
  for (const hb::Stat& st : s.stats) {
    EXPECT_GE(st.n, kPrograms * 45 / 100) << st.name;  // goals at rest / moving: about half each
    if (st.admissible) {
      EXPECT_EQ(st.violations, 0) << st.name << " worst excess " << st.worst_excess;
    }
  }
}

}  // namespace

TEST(HeuristicBackwardSlow, FreeSpaceTable2Cube) {
  hb::Suite s;
  const long refined = hb::run_free_space(s, hb::sc::SpacecraftParams{}, "cube", kPrograms, 21);
  s.print("free space, Table 2 cube, 100000 programs:");
  std::printf("  (%ld programs re-integrated finely because a heuristic came within 1e-6 of its cost)\n", refined);
  expect_admissible(s);
}

TEST(HeuristicBackwardSlow, FreeSpaceAnisotropicInertia) {
  std::mt19937_64 rng(22);
  hb::Suite s;
  long refined = 0;
  for (int k = 0; k < 100; ++k) {
    hb::sc::SpacecraftParams p;
    p.inertia_kgm2 = hb::random_inertia(rng);
    refined += hb::run_free_space(s, p, "aniso", kPrograms / 100, 1000 + k);
  }
  s.print("free space, 100 random anisotropic inertias, 100000 programs:");
  std::printf("  (%ld programs re-integrated finely)\n", refined);
  expect_admissible(s);
}

TEST(HeuristicBackwardSlow, HcwTable2Cube) {
  hb::Suite s;
  const long refined =
      hb::run_hcw(s, hb::sc::SpacecraftParams{}, "cube", hb::sc::Hcw::for_altitude_km(400.0), kPrograms, 23);
  s.print("HCW 400 km, Table 2 cube, 100000 programs:");
  std::printf("  (%ld programs re-integrated finely)\n", refined);
  expect_admissible(s);
}

TEST(HeuristicBackwardSlow, HcwAnisotropicWithGravityGradient) {
  std::mt19937_64 rng(24);
  hb::Suite s;
  long refined = 0;
  for (int k = 0; k < 100; ++k) {
    hb::sc::SpacecraftParams p;
    p.inertia_kgm2 = 20.0 * hb::random_inertia(rng);
    refined += hb::run_hcw(s, p, "aniso+gg", hb::sc::Hcw::for_altitude_km(400.0, true), kPrograms / 100, 2000 + k);
  }
  s.print("HCW 400 km with gravity gradient, 100 random anisotropic inertias, 100000 programs:");
  std::printf("  (%ld programs re-integrated finely)\n", refined);
  expect_admissible(s);
}
