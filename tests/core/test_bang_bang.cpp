// The bang-bang minimum-time heuristic (eq. 6, asymmetric bounds, any goal velocity) against
// the true optimum: (a) an independent brute-force search over one-switch bang-bang profiles
// that integrates them numerically, (b) an exact breadth-first search on an integer lattice
// (discrete time can only be slower than continuous time, so h <= lattice optimum).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <queue>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/rng.hpp"

namespace {

// Independent optimum: for each order (+ then -, - then +) bisect on the first-phase duration
// t1 such that the second phase, which must reach vf, ends exactly at xf. Integrates the motion
// with closed-form constant-acceleration steps rather than using the closed-form optimum.
double brute_force_min_time(double x0, double v0, double xf, double vf, double a_lo, double a_hi) {
  double best = INFINITY;
  for (int order = 0; order < 2; ++order) {
    const double a1 = order == 0 ? a_hi : -a_lo;
    const double a2 = order == 0 ? -a_lo : a_hi;
    // end-position miss as a function of t1 (phase 2 duration fixed by the velocity match)
    auto miss = [&](double t1, double& total) {
      const double v1 = v0 + a1 * t1;
      const double t2 = (vf - v1) / a2;
      if (t2 < 0) return static_cast<double>(NAN);
      const double x1 = x0 + v0 * t1 + 0.5 * a1 * t1 * t1;
      const double x2 = x1 + v1 * t2 + 0.5 * a2 * t2 * t2;
      total = t1 + t2;
      return x2 - xf;
    };
    // scan t1 on a fine grid, then bisect every sign change
    const double tmax = 200.0;
    const int n = 20000;
    double prev_t = 0, tot = 0;
    double prev = miss(0.0, tot);
    for (int i = 1; i <= n; ++i) {
      const double t = tmax * i / n;
      double cur = miss(t, tot);
      if (!std::isnan(prev) && !std::isnan(cur) && (prev == 0 || prev * cur < 0)) {
        double lo = prev_t, hi = t, flo = prev;
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double fm = miss(mid, tot);
          if (std::isnan(fm)) break;
          if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        miss(0.5 * (lo + hi), tot);
        best = std::fmin(best, tot);
      }
      prev = cur;
      prev_t = t;
    }
  }
  return best;
}

}  // namespace

TEST(BangBang, ZeroAtGoalAndKnownRestToRest) {
  EXPECT_EQ(sbmpo::bang_bang_min_time(1.0, 0.5, 1.0, 0.5, 1, 2), 0.0);
  // rest to rest over d with symmetric a: t = 2 sqrt(d / a)
  EXPECT_NEAR(sbmpo::bang_bang_min_time(-111.2, 0, 0, 0, 0.01, 0.01), 2 * std::sqrt(111.2 / 0.01), 1e-9);
  // asymmetric: t = sqrt(2 d (1/a_hi + 1/a_lo))
  EXPECT_NEAR(sbmpo::bang_bang_min_time(0, 0, 3, 0, 1, 2), std::sqrt(2 * 3 * (0.5 + 1.0)), 1e-12);
  EXPECT_TRUE(std::isinf(sbmpo::bang_bang_min_time(0, 0, 1, 0, 0.0, 1.0)));
}

TEST(BangBang, MatchesIndependentBruteForceOnRandomCases) {
  sbmpo::Rng rng(2013);
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = -20 + 40 * rng.uniform01(), v0 = -4 + 8 * rng.uniform01();
    const double xf = -20 + 40 * rng.uniform01();
    const double vf = trial % 2 ? 0.0 : -3 + 6 * rng.uniform01();
    const double a_lo = 0.2 + 2 * rng.uniform01(), a_hi = 0.2 + 2 * rng.uniform01();
    const double h = sbmpo::bang_bang_min_time(x0, v0, xf, vf, a_lo, a_hi);
    const double t = brute_force_min_time(x0, v0, xf, vf, a_lo, a_hi);
    ASSERT_TRUE(std::isfinite(t)) << trial;
    EXPECT_LE(h, t + 1e-6) << "overestimates, trial " << trial;
    EXPECT_NEAR(h, t, 1e-6 * (1 + t)) << "not tight, trial " << trial;
  }
}

TEST(BangBang, NeverExceedsExactLatticeOptimum) {
  // Lattice: dt = 1, integer accelerations in [-a_lo, a_hi], coordinates (2x, v) integers.
  sbmpo::Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int a_lo = 1 + static_cast<int>(rng() % 3), a_hi = 1 + static_cast<int>(rng() % 3);
    const int x2 = static_cast<int>(rng() % 41) - 20, v = static_cast<int>(rng() % 7) - 3;
    const int g2 = 0, gv0 = static_cast<int>(rng() % 3) - 1;
    // 2x - v changes by an even number each step (2x' - 2x = 2v + a, v' - v = a), so only goals
    // with the same parity of 2x - v are reachable: pick the goal velocity accordingly.
    const int gv = (((x2 - v) - (g2 - gv0)) % 2 == 0) ? gv0 : gv0 + 1;
    std::map<std::pair<int, int>, int> dist;
    std::queue<std::pair<int, int>> q;
    dist[{x2, v}] = 0;
    q.push({x2, v});
    int found = -1;
    while (!q.empty() && found < 0) {
      auto [px, pv] = q.front();
      q.pop();
      if (px == g2 && pv == gv) {
        found = dist[{px, pv}];
        break;
      }
      for (int a = -a_lo; a <= a_hi; ++a) {  // every integer acceleration within the bounds
        std::pair<int, int> n{px + 2 * pv + a, pv + a};
        if (std::abs(n.first) > 400 || std::abs(n.second) > 40 || dist.count(n)) continue;
        dist[n] = dist[{px, pv}] + 1;
        q.push(n);
      }
    }
    if (found < 0) continue;  // e.g. a_lo = a_hi = 2 keeps the parity of v: goal unreachable
    ++checked;
    const double h = sbmpo::bang_bang_min_time(0.5 * x2, v, 0.5 * g2, gv, a_lo, a_hi);
    EXPECT_LE(h, found + 1e-9) << "trial " << trial;
  }
  EXPECT_GE(checked, 55);
}

TEST(BangBang, ThreeAxisHeuristicIsMaxOfAxes) {
  sbmpo::models::DoubleIntegratorMinTime<3> h;
  h.goal.setZero();
  sbmpo::models::DoubleIntegrator<3>::State x;
  x << 4, -9, 1, 0, 0, 0;
  EXPECT_NEAR(h(x), 2 * std::sqrt(9.0), 1e-12);
}
