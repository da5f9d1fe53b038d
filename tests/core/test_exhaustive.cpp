// The planner against an independent exhaustive search (Dijkstra over the same sampled graph).
// The 1-D and 2-D double integrators with a fixed control set {-a_lo, 0, a_hi} and dt = 1 s stay
// on an exact lattice (positions in half-metres), so a grid finer than the lattice gives every
// lattice state its own cell: the planner's graph is then exactly the lattice graph, and with
// h = 0 (Dijkstra) or with the admissible bang-bang heuristic its cost must equal Dijkstra's.
#include <gtest/gtest.h>

#include <map>
#include <queue>
#include <tuple>
#include <vector>

#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/sbmpo.hpp"

namespace {

using DI1 = sbmpo::models::DoubleIntegrator<1>;
using DI2 = sbmpo::models::DoubleIntegrator<2>;

// Exhaustive Dijkstra over the lattice graph, written independently of the planner: integer
// coordinates (2x, v) per axis, unit time per edge, same bounds. Returns the minimum number of
// steps from start to the exact goal, or -1.
template <int N>
int lattice_dijkstra(const std::array<int, 2 * N>& start, const std::array<int, 2 * N>& goal,
                     const std::vector<std::array<int, N>>& controls, int box2) {
  using Key = std::array<int, 2 * N>;
  std::map<Key, int> dist;
  std::queue<Key> q;  // unit edge costs: Dijkstra reduces to breadth-first search
  dist[start] = 0;
  q.push(start);
  while (!q.empty()) {
    const Key k = q.front();
    q.pop();
    if (k == goal) return dist[k];
    for (const auto& a : controls) {
      Key n = k;
      bool ok = true;
      for (int i = 0; i < N; ++i) {
        n[i] = k[i] + 2 * k[N + i] + a[i];  // 2x' = 2x + 2v + a (dt = 1)
        n[N + i] = k[N + i] + a[i];
        if (n[i] < -box2 || n[i] > box2) ok = false;
        // the parabola's vertex inside the step must stay inside the box too
        if (a[i] != 0) {
          const double tv = -static_cast<double>(k[N + i]) / a[i];
          if (tv > 0 && tv < 1) {
            const double pv = k[i] + 2.0 * k[N + i] * tv + a[i] * tv * tv;
            if (pv < -box2 || pv > box2) ok = false;
          }
        }
      }
      if (!ok || dist.count(n)) continue;
      dist[n] = dist[k] + 1;
      q.push(n);
    }
  }
  return -1;
}

template <class Heuristic>
double plan_1d(double x0, double v0, double xg, Heuristic h, double a_lo, double a_hi) {
  DI1 m;
  m.a_lo << a_lo;
  m.a_hi << a_hi;
  m.pos_min << -10.0;
  m.pos_max << 10.0;
  sbmpo::Params p;
  p.step_s = 1.0;
  p.samples_per_expansion = 3;
  p.max_nodes = 200000;
  p.max_iterations = 200000;
  p.grid(0, 0, 0.25).grid(1, 1, 0.25);
  sbmpo::ComponentToleranceGoal<DI1::State> goal;
  goal.require(0, xg, 1e-9).require(1, 0.0, 1e-9);
  sbmpo::FixedSetSampler<DI1::Control> s({DI1::Control(-a_lo), DI1::Control(0.0), DI1::Control(a_hi)});
  sbmpo::Planner<DI1::State, DI1::Control, DI1, Heuristic, sbmpo::ComponentToleranceGoal<DI1::State>,
                 sbmpo::ElapsedTimeCost, sbmpo::FixedSetSampler<DI1::Control>>
      planner(m, h, {}, s, p);
  const auto& r = planner.plan(DI1::State(x0, v0), goal);
  if (!r.solved()) return -1.0;
  return r.cost;
}

}  // namespace

TEST(Exhaustive, OneAxisDijkstraMatchesLatticeSearch) {
  sbmpo::Rng rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    const int a_lo = 1 + static_cast<int>(rng() % 2), a_hi = 1 + static_cast<int>(rng() % 2);
    const int x2 = static_cast<int>(rng() % 17) - 8;  // 2x in [-8, 8]
    const int v = static_cast<int>(rng() % 5) - 2;
    const int g2 = 2 * (static_cast<int>(rng() % 9) - 4);
    const int expect = lattice_dijkstra<1>({x2, v}, {g2, 0}, {{-a_lo}, {0}, {a_hi}}, 20);
    const double got = plan_1d(0.5 * x2, v, 0.5 * g2, sbmpo::models::ZeroHeuristic{}, a_lo, a_hi);
    ASSERT_EQ(expect >= 0, got >= 0) << "trial " << trial;
    if (expect >= 0) {
      EXPECT_DOUBLE_EQ(got, expect) << "trial " << trial;
    }
  }
}

TEST(Exhaustive, OneAxisAStarWithBangBangHeuristicIsStillOptimal) {
  sbmpo::Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int a_lo = 1 + static_cast<int>(rng() % 2), a_hi = 1 + static_cast<int>(rng() % 2);
    const int x2 = static_cast<int>(rng() % 17) - 8;
    const int v = static_cast<int>(rng() % 5) - 2;
    const int g2 = 2 * (static_cast<int>(rng() % 9) - 4);
    sbmpo::models::DoubleIntegratorMinTime<1> h;
    h.goal << 0.5 * g2, 0.0;
    h.a_lo << a_lo;
    h.a_hi << a_hi;
    const int expect = lattice_dijkstra<1>({x2, v}, {g2, 0}, {{-a_lo}, {0}, {a_hi}}, 20);
    const double got = plan_1d(0.5 * x2, v, 0.5 * g2, h, a_lo, a_hi);
    ASSERT_EQ(expect >= 0, got >= 0) << "trial " << trial;
    if (expect >= 0) {
      EXPECT_DOUBLE_EQ(got, expect) << "trial " << trial;
    }
  }
}

TEST(Exhaustive, TwoAxisDijkstraMatchesLatticeSearch) {
  sbmpo::Rng rng(3);
  std::vector<std::array<int, 2>> ctrl;
  std::vector<DI2::Control> set;
  for (int ax = -1; ax <= 1; ++ax)
    for (int ay = -1; ay <= 1; ++ay) {
      ctrl.push_back({ax, ay});
      set.push_back(DI2::Control(ax, ay));
    }
  for (int trial = 0; trial < 12; ++trial) {
    const int x2 = static_cast<int>(rng() % 9) - 4, y2 = static_cast<int>(rng() % 9) - 4;
    const int gx2 = 2 * (static_cast<int>(rng() % 5) - 2), gy2 = 2 * (static_cast<int>(rng() % 5) - 2);
    const int expect = lattice_dijkstra<2>({x2, y2, 0, 0}, {gx2, gy2, 0, 0}, ctrl, 8);
    DI2 m;
    m.pos_min << -4.0, -4.0;
    m.pos_max << 4.0, 4.0;
    sbmpo::Params p;
    p.step_s = 1.0;
    p.samples_per_expansion = 9;
    p.max_nodes = 400000;
    p.max_iterations = 400000;
    for (int i = 0; i < 4; ++i) p.grid(i, i, 0.25);
    sbmpo::ComponentToleranceGoal<DI2::State> goal;
    goal.require(0, 0.5 * gx2, 1e-9).require(1, 0.5 * gy2, 1e-9).require(2, 0, 1e-9).require(3, 0, 1e-9);
    sbmpo::Planner<DI2::State, DI2::Control, DI2, sbmpo::models::ZeroHeuristic,
                   sbmpo::ComponentToleranceGoal<DI2::State>, sbmpo::ElapsedTimeCost,
                   sbmpo::FixedSetSampler<DI2::Control>>
        planner(m, {}, {}, sbmpo::FixedSetSampler<DI2::Control>(set), p);
    DI2::State s0;
    s0 << 0.5 * x2, 0.5 * y2, 0.0, 0.0;
    const auto& r = planner.plan(s0, goal);
    ASSERT_EQ(expect >= 0, r.solved()) << "trial " << trial;
    if (expect >= 0) {
      EXPECT_DOUBLE_EQ(r.cost, expect) << "trial " << trial;
    }
  }
}
