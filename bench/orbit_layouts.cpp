// Prints the obstacle block of paper scenario (b) for clutter layouts 1..N (sc::paper_clutter,
// the rule every benchmark uses; layout 1 is examples/scenarios/paper-cluttered.yaml), one YAML
// document per layout separated by "---", for bench/orbit_targets.py.
//   orbit_layouts N
#include <cstdio>
#include <cstdlib>

#include "sbmpo/spacecraft/scenarios.hpp"

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20;
  if (n < 1 || n > 10000) {
    std::fprintf(stderr, "orbit_layouts: N must be in 1..10000\n");
    return 2;
  }
  for (int k = 1; k <= n; ++k) {
    std::printf("%s# layout %d\nobstacles:\n", k > 1 ? "---\n" : "", k);
    for (const auto& s : sbmpo::spacecraft::paper_clutter(static_cast<std::uint64_t>(k)))
      std::printf("  - sphere: {center: [%.6f, %.6f, %.6f], radius: %.6f}\n", s.center_m[0],
                  s.center_m[1], s.center_m[2], s.radius_m);
  }
  return 0;
}
