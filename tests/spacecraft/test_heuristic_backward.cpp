// Backward-integration property test of every heuristic (heuristic_backward.hpp), 2 000 programs
// per heuristic and vehicle: the Table 2 cube and a random anisotropic inertia in free space,
// and the cube under HCW at 400 km. The heuristics claimed admissible must never exceed the
// achievable cost-to-go; the others (PerAxis, assume_aligned, free-space heuristics flown in
// orbit) have their worst ratio printed. The 100 000-program run is tests/slow/.

#include <gtest/gtest.h>

#include "heuristic_backward.hpp"

namespace {

void expect_admissible(const hb::Suite& s) {
  for (const hb::Stat& st : s.stats) {
    EXPECT_GT(st.n, 0) << st.name;
    if (st.admissible) {
      EXPECT_EQ(st.violations, 0) << st.name << " worst excess " << st.worst_excess;
    }
  }
}

}  // namespace

TEST(HeuristicBackward, FreeSpaceTable2Cube) {
  hb::Suite s;
  hb::run_free_space(s, hb::sc::SpacecraftParams{}, "cube", 2000, 11);
  s.print("free space, Table 2 cube, 2000 programs:");
  expect_admissible(s);
}

TEST(HeuristicBackward, FreeSpaceAnisotropicInertia) {
  std::mt19937_64 rng(12);
  hb::Suite s;
  for (int k = 0; k < 10; ++k) {
    hb::sc::SpacecraftParams p;
    p.inertia_kgm2 = hb::random_inertia(rng);
    hb::run_free_space(s, p, "aniso", 200, 100 + k);
  }
  s.print("free space, 10 random anisotropic inertias, 2000 programs:");
  expect_admissible(s);
}

TEST(HeuristicBackward, HcwTable2Cube) {
  hb::Suite s;
  hb::run_hcw(s, hb::sc::SpacecraftParams{}, "cube", hb::sc::Hcw::for_altitude_km(400.0), 2000, 13);
  s.print("HCW 400 km, Table 2 cube, 2000 programs:");
  expect_admissible(s);
}

TEST(HeuristicBackward, HcwAnisotropicWithGravityGradient) {
  std::mt19937_64 rng(14);
  hb::Suite s;
  for (int k = 0; k < 10; ++k) {
    hb::sc::SpacecraftParams p;
    p.inertia_kgm2 = 20.0 * hb::random_inertia(rng);  // a bigger body: stronger gravity gradient
    hb::run_hcw(s, p, "aniso+gg", hb::sc::Hcw::for_altitude_km(400.0, true), 200, 200 + k);
  }
  s.print("HCW 400 km with gravity gradient, 10 random anisotropic inertias, 2000 programs:");
  expect_admissible(s);
}
