// The obstacle-aware time bound against an exhaustive search, on a small case where the optimum
// is known exactly: the 2-D double integrator on its lattice (dt = 1 s, accelerations in
// {-1, 0, 1} per axis, positions in half metres) in a 20 m box with a wall and a gap; the
// chaser's centre keeps 0.5 m from the wall. A backward breadth-first search from the goal gives
// the least number of steps from every lattice state (the same graph as the planner's, since a
// grid finer than the lattice gives every state its own cell). The bound
// min_time_along_path_s(L, |v|, 0, √2) with L from ObstacleBound must never exceed it, and A*
// with max(per-axis bang-bang, that bound) must find the same optimum as Dijkstra.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <queue>
#include <vector>

#include "obstacle_scenes.hpp"
#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/sbmpo.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_aware_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_bound.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using DI2 = sbmpo::models::DoubleIntegrator<2>;

constexpr int kBox2 = 20;  // |2x| <= 20: positions within 10 m
constexpr int kVmax = 3;
constexpr double kRho = 0.5;

const std::vector<sc::Obstacle>& walls() {
  // A wall across y in [-10, 4] at x = 0 (1 m thick), open above y = 4.
  static const std::vector<sc::Obstacle> w{obs_scene::box(Eigen::Vector3d(0.0, -3.0, 0.0), Eigen::Vector3d(1.0, 14.0, 100.0))};
  return w;
}

// The continuous edge from (2x, v) under a keeps kRho (+ slack) from the wall: 64 samples, the
// centre moves < 0.07 m between them, so 0.04 m above kRho at every sample keeps it above kRho.
bool edge_clear(double x0, double y0, double vx, double vy, double ax, double ay) {
  for (int k = 0; k <= 64; ++k) {
    const double t = k / 64.0;
    const Eigen::Vector3d p(x0 + vx * t + 0.5 * ax * t * t, y0 + vy * t + 0.5 * ay * t * t, 0.0);
    if (!obs_scene::free_point(walls(), kRho + 0.04, p)) return false;
  }
  return true;
}

// The planner's model: the lattice double integrator in the box, with the wall.
struct WalledDI2 : DI2 {
  WalledDI2() {
    pos_min << -0.5 * kBox2, -0.5 * kBox2;
    pos_max << 0.5 * kBox2, 0.5 * kBox2;
  }
  bool is_valid(const State& x) const noexcept {
    return DI2::is_valid(x) && std::fabs(x[2]) <= kVmax && std::fabs(x[3]) <= kVmax &&
           obs_scene::free_point(walls(), kRho + 0.04, Eigen::Vector3d(x[0], x[1], 0.0));
  }
  bool propagate(const State& x, const Control& u, double dt, State& next) const noexcept {
    if (!DI2::propagate(x, u, dt, next) || !is_valid(next)) return false;
    return edge_clear(x[0], x[1], x[2], x[3], u[0], u[1]);
  }
};

using Key = std::array<int, 4>;  // 2x, 2y, vx, vy

// Least steps to the goal from every lattice state (backward breadth-first search).
std::map<Key, int> steps_to_goal(const Key& goal) {
  std::map<Key, int> dist;
  std::queue<Key> q;
  dist[goal] = 0;
  q.push(goal);
  while (!q.empty()) {
    const Key k = q.front();
    q.pop();
    for (int ax = -1; ax <= 1; ++ax)
      for (int ay = -1; ay <= 1; ++ay) {
        // predecessor p with p + step(a) = k: v_p = v - a, 2x_p = 2x - 2 v_p - a
        const int vx = k[2] - ax, vy = k[3] - ay;
        const Key p{k[0] - 2 * vx - ax, k[1] - 2 * vy - ay, vx, vy};
        if (std::abs(p[0]) > kBox2 || std::abs(p[1]) > kBox2 || std::abs(vx) > kVmax || std::abs(vy) > kVmax) continue;
        if (dist.count(p)) continue;
        WalledDI2 m;
        DI2::State s, n;
        s << 0.5 * p[0], 0.5 * p[1], vx, vy;
        if (!m.is_valid(s) || !m.propagate(s, DI2::Control(ax, ay), 1.0, n)) continue;
        dist[p] = dist[k] + 1;
        q.push(p);
      }
  }
  return dist;
}

struct Bounded {
  const sc::ObstacleBound* bound;
  sbmpo::models::DoubleIntegratorMinTime<2> base;
  double operator()(const DI2::State& x) const noexcept {
    const double L = bound->path_length_m(Eigen::Vector3d(x[0], x[1], 0.0));
    const double t = sc::min_time_along_path_s(L, std::hypot(x[2], x[3]), 0.0, std::sqrt(2.0));
    return std::fmax(base(x), t);
  }
};

double plan(const DI2::State& s0, const Key& goal, const Bounded* h) {
  sbmpo::Params p;
  p.step_s = 1.0;
  p.samples_per_expansion = 9;
  p.max_nodes = 400000;
  p.max_iterations = 400000;
  for (int i = 0; i < 4; ++i) p.grid(i, i, 0.25);
  std::vector<DI2::Control> set;
  for (int ax = -1; ax <= 1; ++ax)
    for (int ay = -1; ay <= 1; ++ay) set.push_back(DI2::Control(ax, ay));
  sbmpo::ComponentToleranceGoal<DI2::State> g;
  g.require(0, 0.5 * goal[0], 1e-9).require(1, 0.5 * goal[1], 1e-9).require(2, 0, 1e-9).require(3, 0, 1e-9);
  using S = sbmpo::FixedSetSampler<DI2::Control>;
  if (h == nullptr) {
    sbmpo::Planner<DI2::State, DI2::Control, WalledDI2, sbmpo::models::ZeroHeuristic,
                   sbmpo::ComponentToleranceGoal<DI2::State>, sbmpo::ElapsedTimeCost, S>
        pl(WalledDI2{}, {}, {}, S(set), p);
    const auto& r = pl.plan(s0, g);
    return r.solved() ? r.cost : -1.0;
  }
  sbmpo::Planner<DI2::State, DI2::Control, WalledDI2, Bounded, sbmpo::ComponentToleranceGoal<DI2::State>,
                 sbmpo::ElapsedTimeCost, S>
      pl(WalledDI2{}, *h, {}, S(set), p);
  const auto& r = pl.plan(s0, g);
  return r.solved() ? r.cost : -1.0;
}

// The field of the wall for the goal (6, 0) m, 0.5 m cells.
void make_field(sc::ObstacleBound& b) {
  sc::ObstacleBoundOptions o;
  o.cell_m = 0.5;
  ASSERT_EQ(b.configure(walls(), {kRho}, o), nullptr);
  b.set_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  b.prepare(Eigen::Vector3d(-9.0, 0.0, 0.0));
}

}  // namespace

TEST(ObstacleBoundExhaustive, NeverAboveTheLatticeOptimum) {
  const Key goal{12, 0, 0, 0};  // (6, 0) m at rest
  const std::map<Key, int> opt = steps_to_goal(goal);
  sc::ObstacleBound b;
  make_field(b);
  ASSERT_TRUE(b.ready());
  Bounded h{&b, {}};
  h.base.goal << 6.0, 0.0, 0.0, 0.0;
  const Bounded base_only = h;
  long n = 0, tighter = 0, violations = 0;
  for (const auto& [k, steps] : opt) {
    DI2::State x;
    x << 0.5 * k[0], 0.5 * k[1], k[2], k[3];
    const double hb = h(x);
    ++n;
    if (hb > steps + 1e-9) ++violations;
    if (hb > base_only.base(x) + 1e-9) ++tighter;
  }
  std::printf("  %ld lattice states reach the goal; the obstacle bound raises the estimate on %ld; violations %ld\n", n,
              tighter, violations);
  EXPECT_GT(n, 1000);
  EXPECT_GT(tighter, n / 100);  // the test exercises the obstacle part
  EXPECT_EQ(violations, 0);
}

TEST(ObstacleBoundExhaustive, AStarWithTheBoundIsStillOptimal) {
  const Key goal{12, 0, 0, 0};
  sc::ObstacleBound b;
  make_field(b);
  Bounded h{&b, {}};
  h.base.goal << 6.0, 0.0, 0.0, 0.0;
  const std::map<Key, int> opt = steps_to_goal(goal);
  long left = 0;
  for (const auto& kv : opt) left += kv.first[0] < 0;
  std::printf("  %ld states left of the wall reach the goal\n", left);
  // Starts behind the wall: at rest, and moving, the first few of the search's order.
  std::vector<Key> starts;
  for (const auto& [k, steps] : opt)
    if (k[0] <= -6 && steps >= 8 && (starts.size() < 2 ? (k[2] == 0 && k[3] == 0) : (k[2] != 0 || k[3] != 0)) &&
        (k[0] + 3 * k[1]) % 7 == 0 && starts.size() < 5)
      starts.push_back(k);
  ASSERT_EQ(starts.size(), 5u);
  for (const Key& k : starts) {
    const DI2::State s0(0.5 * k[0], 0.5 * k[1], k[2], k[3]);
    const double dij = plan(s0, goal, nullptr);
    const double astar = plan(s0, goal, &h);
    EXPECT_DOUBLE_EQ(dij, opt.at(k));
    EXPECT_DOUBLE_EQ(astar, opt.at(k));
  }
}
