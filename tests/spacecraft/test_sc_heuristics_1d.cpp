// One-dimensional checks of the heuristic building blocks against true optima:
//  - bang_bang_min_time (and MinTimeHeuristic on a single axis) against (a) the optimum found by
//    a root search over the switch time of both bang-bang families, and (b) a breadth-first search
//    on an exact integer lattice (dt = 1, accelerations {-a_lo, 0, a_hi});
//  - min_distance_1d (and MinDistanceHeuristic on a single axis) against a Dijkstra search for
//    the shortest path length on the same lattice, and against an explicitly simulated
//    brake-then-return trajectory that attains it.

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"

namespace sc = sbmpo::spacecraft;
using sbmpo::bang_bang_min_time;
using sc::min_distance_1d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Minimum time by search over the switch time t1 of the two families "a1 for t1, then a2 for
// t2", (a1, a2) = (+a_hi, -a_lo) and (-a_lo, +a_hi). t2 follows from the final velocity; the
// final position error is scanned for sign changes and each bracket bisected.
double min_time_by_switch_search(double x0, double v0, double xf, double vf, double a_lo,
                                 double a_hi) {
  double best = kInf;
  const double fam[2][2] = {{a_hi, -a_lo}, {-a_lo, a_hi}};
  for (const auto& f : fam) {
    const double a1 = f[0], a2 = f[1];
    const double t1_min = std::fmax(0.0, (vf - v0) / a1);
    auto t2_of = [&](double t1) { return std::fmax(0.0, (vf - v0 - a1 * t1) / a2); };
    auto err = [&](double t1) {
      const double t2 = t2_of(t1);
      const double v1 = v0 + a1 * t1;
      return x0 + v0 * t1 + 0.5 * a1 * t1 * t1 + v1 * t2 + 0.5 * a2 * t2 * t2 - xf;
    };
    const int n = 20000;
    const double span = 200.0;
    double ta = t1_min, ea = err(ta);
    if (ea == 0.0) best = std::fmin(best, ta + t2_of(ta));
    for (int k = 1; k <= n; ++k) {
      const double tb = t1_min + span * k / n, eb = err(tb);
      if ((ea < 0.0 && eb >= 0.0) || (ea > 0.0 && eb <= 0.0)) {
        double lo = ta, hi = tb, elo = ea;
        for (int it = 0; it < 200; ++it) {
          const double mid = 0.5 * (lo + hi), em = err(mid);
          if ((em < 0.0) == (elo < 0.0)) {
            lo = mid;
            elo = em;
          } else {
            hi = mid;
          }
        }
        const double t1 = 0.5 * (lo + hi);
        best = std::fmin(best, t1 + t2_of(t1));
      }
      ta = tb;
      ea = eb;
    }
  }
  return best;
}

// Exact integer lattice: X = 2x (so that x + v + a/2 stays integral), v integer, dt = 1,
// accelerations {-a_lo, 0, a_hi}. Any lattice path is a feasible continuous trajectory, so its
// cost bounds the continuous optimum from above.
struct Lattice {
  static constexpr int kX = 120;  // |X| <= kX, i.e. |x| <= 60
  static constexpr int kV = 15;
  int a_lo, a_hi;
  static int index(int X, int v) { return (X + kX) * (2 * kV + 1) + (v + kV); }
  static bool inside(int X, int v) { return std::abs(X) <= kX && std::abs(v) <= kV; }
  static constexpr int size() { return (2 * kX + 1) * (2 * kV + 1); }

  // Fewest steps from (x0, v0) to (xf, vf); -1 if unreachable inside the box.
  int min_steps(int x0, int v0, int xf, int vf) const {
    std::vector<int> dist(size(), -1);
    std::queue<std::pair<int, int>> q;
    dist[index(2 * x0, v0)] = 0;
    q.push({2 * x0, v0});
    const int accel[3] = {-a_lo, 0, a_hi};
    while (!q.empty()) {
      const auto [X, v] = q.front();
      q.pop();
      const int d = dist[index(X, v)];
      if (X == 2 * xf && v == vf) return d;
      for (int a : accel) {
        const int X2 = X + 2 * v + a, v2 = v + a;
        if (!inside(X2, v2) || dist[index(X2, v2)] >= 0) continue;
        dist[index(X2, v2)] = d + 1;
        q.push({X2, v2});
      }
    }
    return -1;
  }

  // Path length ∫|v| dt over one unit step from velocity v with acceleration a.
  static double step_length(int v, int a) {
    const double v0 = v, v1 = v + a;
    if (v0 * v1 >= 0.0) return std::fabs(0.5 * (v0 + v1));
    return (v0 * v0 + v1 * v1) / (2.0 * std::fabs(static_cast<double>(a)));
  }

  // Shortest path length from (x0, v0) to rest at xg (Dijkstra); +inf if unreachable.
  double min_length(int x0, int v0, int xg) const {
    std::vector<double> dist(size(), kInf);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    dist[index(2 * x0, v0)] = 0.0;
    pq.push({0.0, index(2 * x0, v0)});
    const int accel[3] = {-a_lo, 0, a_hi};
    const int goal = index(2 * xg, 0);
    while (!pq.empty()) {
      const auto [d, id] = pq.top();
      pq.pop();
      if (d > dist[id]) continue;
      if (id == goal) return d;
      const int X = id / (2 * kV + 1) - kX, v = id % (2 * kV + 1) - kV;
      for (int a : accel) {
        const int X2 = X + 2 * v + a, v2 = v + a;
        if (!inside(X2, v2)) continue;
        const double nd = d + step_length(v, a);
        const int j = index(X2, v2);
        if (nd < dist[j]) {
          dist[j] = nd;
          pq.push({nd, j});
        }
      }
    }
    return kInf;
  }
};

// Path length of the explicit trajectory "brake at full until at rest, then go straight to the
// goal" (the second leg can be flown at any speed profile with no excess path).
double brake_then_return_length(double x, double v, double xg, double a_lo, double a_hi) {
  double len = 0.0;
  if (v != 0.0) {
    const double a = v > 0.0 ? -a_lo : a_hi;
    const double t = -v / a;
    const int n = 1000;
    double xp = x;
    for (int k = 1; k <= n; ++k) {  // sampled stopping arc; monotone, so the polyline is exact
      const double tk = t * k / n;
      const double xk = x + v * tk + 0.5 * a * tk * tk;
      len += std::fabs(xk - xp);
      xp = xk;
    }
    x = xp;
  }
  return len + std::fabs(xg - x);
}

// A MinTimeHeuristic / MinDistanceHeuristic acting on the x axis only: m = 1 kg, thrust box
// (a, a, a) N, body aligned, attitude at the goal.
sc::SpacecraftParams unit_mass(double a) {
  sc::SpacecraftParams p;
  p.mass_kg = 1.0;
  p.max_thrust_N.setConstant(a);
  return p;
}
sc::State axis_state(double x, double v) {
  sc::State s = sc::State::Zero();
  s[sc::kPos] = x;
  s[sc::kVel] = v;
  s[sc::kQuat] = 1.0;
  return s;
}

}  // namespace

TEST(ScHeuristic1d, BangBangMatchesSwitchTimeSearch) {
  std::mt19937_64 rng(101);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), vel(-3.0, 3.0), acc(0.2, 3.0);
  int cases = 0;
  for (int i = 0; i < 300; ++i) {
    const double x0 = pos(rng), xf = pos(rng), v0 = vel(rng), a_lo = acc(rng), a_hi = acc(rng);
    const double vf = (i % 3 == 0) ? 0.0 : vel(rng);  // a third with the goal at rest
    const double h = bang_bang_min_time(x0, v0, xf, vf, a_lo, a_hi);
    const double ref = min_time_by_switch_search(x0, v0, xf, vf, a_lo, a_hi);
    ASSERT_TRUE(std::isfinite(ref));
    EXPECT_LE(h, ref + 1e-9 * (1.0 + ref)) << x0 << " " << v0 << " " << xf << " " << vf;
    EXPECT_NEAR(h, ref, 1e-7 * (1.0 + ref)) << x0 << " " << v0 << " " << xf << " " << vf;
    ++cases;
  }
  EXPECT_EQ(cases, 300);
}

TEST(ScHeuristic1d, BangBangNeverExceedsLatticeOptimum) {
  std::mt19937_64 rng(102);
  std::uniform_int_distribution<int> pos(-10, 10), vel(-3, 3), acc(1, 3);
  int checked = 0;
  double ratio_sum = 0.0;
  for (int i = 0; i < 3000 && checked < 200; ++i) {
    const Lattice lat{acc(rng), acc(rng)};
    const int x0 = pos(rng), xf = pos(rng), v0 = vel(rng), vf = (i % 2) ? vel(rng) : 0;
    const int steps = lat.min_steps(x0, v0, xf, vf);
    if (steps < 0) continue;  // unreachable on the lattice (e.g. velocity parity)
    const double h = bang_bang_min_time(x0, v0, xf, vf, lat.a_lo, lat.a_hi);
    EXPECT_LE(h, steps + 1e-12) << x0 << " " << v0 << " -> " << xf << " " << vf << " a=" << lat.a_lo
                                << "," << lat.a_hi;
    if (steps > 0) ratio_sum += h / steps;
    ++checked;
  }
  EXPECT_EQ(checked, 200);
  // Not trivially small: on average above 70 % of the lattice optimum (measured: 0.78).
  EXPECT_GT(ratio_sum / checked, 0.7);
  std::printf("min time: %d lattice cases, mean h / lattice = %.3f\n", checked, ratio_sum / checked);
}

TEST(ScHeuristic1d, MinTimeHeuristicOnOneAxisNeverExceedsLattice) {
  std::mt19937_64 rng(103);
  std::uniform_int_distribution<int> pos(-10, 10), vel(-3, 3), acc(1, 3);
  int checked = 0;
  for (int i = 0; i < 3000 && checked < 100; ++i) {
    const int a = acc(rng);
    const Lattice lat{a, a};
    const int x0 = pos(rng), xf = pos(rng), v0 = vel(rng), vf = (i % 2) ? vel(rng) : 0;
    const int steps = lat.min_steps(x0, v0, xf, vf);
    if (steps < 0) continue;
    sc::MinTimeOptions aligned;
    aligned.assume_aligned = true;
    aligned.attitude = sc::AttitudeBound::PerAxis;
    const sc::MinTimeHeuristic h_aligned(unit_mass(a), axis_state(xf, vf), aligned);
    const sc::MinTimeHeuristic h_any(unit_mass(a), axis_state(xf, vf));
    const double ha = h_aligned(axis_state(x0, v0)), hn = h_any(axis_state(x0, v0));
    EXPECT_NEAR(ha, bang_bang_min_time(x0, v0, xf, vf, a, a), 1e-12);
    EXPECT_LE(ha, steps + 1e-12);
    EXPECT_LE(hn, ha + 1e-12);  // the any-attitude bound is the looser one
    ++checked;
  }
  EXPECT_EQ(checked, 100);
}

TEST(ScHeuristic1d, MinDistanceHandCases) {
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 0, 5, 1, 1), 5.0);      // at rest
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 1, 5, 1, 1), 5.0);      // approaching, stops in 0.5
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 4, 5, 1, 1), 11.0);     // overshoot to 8, back 3
  EXPECT_DOUBLE_EQ(min_distance_1d(0, -1, 5, 1, 1), 6.0);     // away: 0.5 out, 5.5 back
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 2, 0, 1, 1), 4.0);      // at the goal with speed
  EXPECT_DOUBLE_EQ(min_distance_1d(5, -4, 0, 1, 1), 11.0);    // mirror of the overshoot
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 2, 10, 0.5, 2), 10.0);  // brakes with a_lo: s = 4
  EXPECT_DOUBLE_EQ(min_distance_1d(0, 2, 3, 0.5, 2), 5.0);    // s = 4 > 3: 2*4 - 3
  EXPECT_DOUBLE_EQ(min_distance_1d(0, -2, 10, 0.5, 2), 12.0); // brakes with a_hi: s = 1
  EXPECT_TRUE(std::isinf(min_distance_1d(0, 1, 5, 0.0, 1)));
}

TEST(ScHeuristic1d, MinDistanceEqualsBrakeThenReturnTrajectory) {
  std::mt19937_64 rng(104);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), vel(-3.0, 3.0), acc(0.2, 3.0);
  for (int i = 0; i < 500; ++i) {
    const double x = pos(rng), v = vel(rng), a_lo = acc(rng), a_hi = acc(rng);
    const double xg = (i % 10 == 0) ? x : pos(rng);
    const double h = min_distance_1d(x, v, xg, a_lo, a_hi);
    const double feasible = brake_then_return_length(x, v, xg, a_lo, a_hi);
    EXPECT_NEAR(h, feasible, 1e-9 * (1.0 + feasible));
  }
}

TEST(ScHeuristic1d, MinDistanceNeverExceedsLatticeOptimum) {
  std::mt19937_64 rng(105);
  std::uniform_int_distribution<int> pos(-10, 10), vel(-4, 4), acc(1, 3);
  int checked = 0, tight = 0;
  for (int i = 0; i < 3000 && checked < 150; ++i) {
    const Lattice lat{acc(rng), acc(rng)};
    const int x0 = pos(rng), xg = pos(rng), v0 = vel(rng);
    const double best = lat.min_length(x0, v0, xg);
    if (!std::isfinite(best)) continue;
    const double h = min_distance_1d(x0, v0, xg, lat.a_lo, lat.a_hi);
    EXPECT_LE(h, best + 1e-12) << x0 << " " << v0 << " -> " << xg << " a=" << lat.a_lo << ","
                               << lat.a_hi;
    if (best - h < 1e-9) ++tight;
    // The single-axis MinDistanceHeuristic (aligned, symmetric bound) agrees with the 1-D case.
    if (lat.a_lo == lat.a_hi) {
      sc::MinDistanceOptions o;
      o.assume_aligned = true;
      const sc::MinDistanceHeuristic h3(unit_mass(lat.a_lo), axis_state(xg, 0.0), o);
      EXPECT_NEAR(h3(axis_state(x0, v0)), h, 1e-12);
      EXPECT_LE(sc::MinDistanceHeuristic(unit_mass(lat.a_lo), axis_state(xg, 0.0))(
                    axis_state(x0, v0)),
                h + 1e-12);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 150);
  EXPECT_GT(tight, checked / 3);  // the bound is attained on the lattice in many cases
  std::printf("min distance: %d lattice cases, %d attained exactly\n", checked, tight);
}
