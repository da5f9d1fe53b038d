// The geometric lower bound of guidance/obstacle_bound.hpp against true path lengths: the exact
// shortest path around one ball, and collision-free roadmap paths (upper bounds on the shortest
// path) among spheres, rotated boxes and walls with a hole; the 1-D time and fuel conversions
// of obstacle_aware_heuristic.hpp against a brute-force minimum over speed profiles. Each test
// also prints how tight the bound is (mean bound / reference).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "heuristic_backward.hpp"
#include "obstacle_scenes.hpp"
#include "sbmpo/spacecraft/guidance/directional_time.hpp"
#include "sbmpo/spacecraft/guidance/samplers.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_aware_heuristic.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_bound.hpp"

namespace {

namespace sc = sbmpo::spacecraft;
using obs_scene::Roadmap;

sc::ObstacleBound make_bound(const std::vector<sc::Obstacle>& obs, double rho, const Eigen::Vector3d& start,
                             const Eigen::Vector3d& goal, double cell_m = 0.0, int max_cells = 262144) {
  sc::ObstacleBound b;
  sc::ObstacleBoundOptions o;
  o.cell_m = cell_m;
  o.max_cells = max_cells;
  EXPECT_EQ(b.configure(obs, std::vector<double>(obs.size(), rho), o), nullptr);
  b.set_goal(goal);
  b.prepare(start);
  return b;
}

Eigen::Quaterniond random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

struct Tightness {
  double sum = 0.0;
  long n = 0, violations = 0, above_line = 0, blocked = 0;
  double worst_excess = 0.0;
  void add(double bound, double ref) {
    if (bound > ref + 1e-9) {
      ++violations;
      worst_excess = std::max(worst_excess, bound - ref);
    }
    if (ref > 1.0) {
      sum += bound / ref;
      ++n;
    }
  }
  // Where the straight line is blocked (ref > line): how often the bound is above the line.
  void line(double bound, double ref, double straight) {
    if (ref > straight + 1e-6) {
      ++blocked;
      if (bound > straight) ++above_line;
    }
  }
  void print(const char* what) const {
    std::printf("  %-40s n=%6ld violations=%ld worst excess=%.3f m  mean bound/ref=%.3f; line blocked at %ld, bound above it at %ld\n",
                what, n, violations, worst_excess, n ? sum / n : 0.0, blocked, above_line);
  }
};

}  // namespace

TEST(ObstacleBound, ExactAroundOneBall) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Tightness t;
  for (int scene = 0; scene < 12; ++scene) {
    const double R = 3.0 + 9.0 * std::fabs(u(rng)), rho = 0.98;
    const Eigen::Vector3d c(0.0, 0.0, 0.0);
    const Eigen::Vector3d goal = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * (R + rho + 2.0 + 20.0 * std::fabs(u(rng)));
    const Eigen::Vector3d start = -goal.normalized() * (R + 40.0);
    const std::vector<sc::Obstacle> obs{obs_scene::sphere(c, R)};
    const sc::ObstacleBound b = make_bound(obs, rho, start, goal, 1.0);
    ASSERT_TRUE(b.ready());
    if (scene == 0) std::printf("  cells %d x %d x %d of %.2f m, %.1f ms, %lld blocked\n", b.stats().nx, b.stats().ny, b.stats().nz, b.stats().cell_m, 1e3 * b.stats().compute_time_s, (long long)b.stats().blocked_cells);
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d p = start + Eigen::Vector3d(u(rng), u(rng), u(rng)) * (R + 25.0) +
                                (goal - start) * std::fabs(u(rng));
      if ((p - c).norm() < R + rho) continue;
      if (!std::isfinite(b.lattice_value_m(p))) continue;  // outside the field's region
      const double lb = b.path_length_m(p), ref = obs_scene::sphere_geodesic(p, goal, c, R + rho);
      t.add(lb, ref);
      t.line(lb, ref, (p - goal).norm());
    }
  }
  t.print("one ball, exact shortest path");
  EXPECT_EQ(t.violations, 0) << "worst excess " << t.worst_excess;
  EXPECT_GT(t.sum / t.n, 0.85);
}

// Walls with a hole (the detour families), in random orientations, and random clutter: the
// bound never exceeds a collision-free roadmap path from the same point.
TEST(ObstacleBound, BelowRoadmapPaths) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double rho = 0.98;
  Tightness t;
  for (int scene = 0; scene < 6; ++scene) {
    const Eigen::Quaterniond q = random_rotation(rng);
    std::vector<sc::Obstacle> obs;
    const Eigen::Vector3d goal = Eigen::Vector3d::Zero();
    const Eigen::Vector3d start = q * Eigen::Vector3d(-40.0, 2.0 * u(rng), 2.0 * u(rng));
    if (scene % 3 == 0) {
      obs = obs_scene::wall(q, -15.0, 20.0, 8.0 * u(rng), 8.0 * u(rng), 6.0);
    } else if (scene % 3 == 1) {
      obs = obs_scene::wall(q, -12.0, 18.0, 10.0, 0.0, 5.0);
      const auto w2 = obs_scene::wall(q, -25.0, 18.0, -10.0, 0.0, 5.0);
      obs.insert(obs.end(), w2.begin(), w2.end());
    } else {
      for (int k = 0; k < 6; ++k) {
        const Eigen::Vector3d c = start * (0.2 + 0.6 * std::fabs(u(rng))) + 6.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        if (k % 2) obs.push_back(obs_scene::sphere(c, 2.0 + 4.0 * std::fabs(u(rng))));
        else obs.push_back(obs_scene::box(c, Eigen::Vector3d(1.0 + 8.0 * std::fabs(u(rng)), 1.0 + 8.0 * std::fabs(u(rng)), 1.0 + 3.0 * std::fabs(u(rng))), random_rotation(rng)));
      }
    }
    if (!obs_scene::free_point(obs, rho + 0.1, start)) continue;
    const sc::ObstacleBound b = make_bound(obs, rho, start, goal, 1.0);
    ASSERT_TRUE(b.ready());
    const Eigen::Vector3d lo = start.cwiseMin(goal).array() - 22.0, hi = start.cwiseMax(goal).array() + 22.0;
    const Roadmap r = obs_scene::roadmap(obs, rho, lo, hi, 1500, 9.0, {goal, start}, 100 + scene);
    for (std::size_t i = 1; i < r.nodes.size(); ++i)
      if (std::isfinite(r.dist[i]) && std::isfinite(b.lattice_value_m(r.nodes[i]))) {
        const double lb = b.path_length_m(r.nodes[i]);
        t.add(lb, r.dist[i]);
        t.line(lb, r.dist[i], (r.nodes[i] - goal).norm());
      }
  }
  t.print("walls and clutter, roadmap paths");
  EXPECT_EQ(t.violations, 0) << "worst excess " << t.worst_excess;
}

// The 1-D conversions against a brute-force minimum over profiles: speed s0 -> peak -> sg
// (and, for fuel, a coast at the peak), on a fine grid of peaks.
TEST(ObstacleBound, TimeAndFuelConversions) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double A = 0.005 + 0.03 * u(rng), L = 200.0 * u(rng), s0 = 0.5 * u(rng), sg = k % 3 ? 0.0 : 0.2 * u(rng);
    const double w = 1e-5 + 1e-3 * u(rng);
    const double t = sc::min_time_along_path_s(L, s0, sg, A);
    const double f = sc::min_fuel_time_price_bound(L, s0, sg, w);
    // Brute force: a profile that goes from s0 to a peak p (>= s0, sg) and down to sg at the
    // full acceleration, covering (p² - s0²)/2A + (p² - sg²)/2A, with a coast at p for the rest.
    double t_best = 1e300, f_best = 1e300;
    for (int i = 0; i <= 20000; ++i) {
      const double p = std::max(s0, sg) + (std::sqrt(A * L) + 0.5) * i / 20000.0;
      const double ramp = (2.0 * p * p - s0 * s0 - sg * sg) / (2.0 * A);
      const double tr = (2.0 * p - s0 - sg) / A;
      if (ramp > L + 1e-12) {  // this peak already covers more than L: time of the ramps alone
        t_best = std::min(t_best, tr);
        f_best = std::min(f_best, 2.0 * p - s0 - sg + w * tr);
        continue;
      }
      if (p <= 0.0) continue;
      const double tt = tr + (L - ramp) / p;
      t_best = std::min(t_best, tt);
      f_best = std::min(f_best, 2.0 * p - s0 - sg + w * tt);
    }
    EXPECT_LE(t, t_best * (1.0 + 1e-9) + 1e-9) << "L " << L << " s0 " << s0 << " sg " << sg;
    EXPECT_GE(t, 0.99 * t_best - 1e-6);  // and it is tight (the optimum is a ramp-ramp profile)
    EXPECT_LE(f, f_best * (1.0 + 1e-9) + 1e-9) << "L " << L << " s0 " << s0 << " w " << w;
  }
  // Rest to rest: 2 sqrt(L / A).
  EXPECT_NEAR(sc::min_time_along_path_s(100.0, 0.0, 0.0, 0.01), 200.0, 1e-9);
  EXPECT_NEAR(sc::min_fuel_time_price_bound(100.0, 0.0, 0.0, 1e-4), 2.0 * std::sqrt(0.02), 1e-12);
}

// ---- backward-integrated programs flown beside obstacles ---------------------------------------

namespace {

// Centre positions of `prog` flown forwards from `start` (RK4, 0.1 s steps).
template <class Dynamics>
std::vector<Eigen::Vector3d> fly(const sc::SpacecraftParams& p, const Dynamics& dyn, const sc::State& start,
                                 const hb::Program& prog) {
  const Eigen::Matrix3d jinv = p.inertia_kgm2.inverse();
  const double inv_m = 1.0 / p.mass_kg;
  std::vector<Eigen::Vector3d> out{start.segment<3>(sc::kPos)};
  sc::State x = start;
  for (int s = 0; s < prog.n; ++s) {
    const int m = std::max(1, static_cast<int>(std::ceil(prog.dur_s[s] / 0.1)));
    const double h = prog.dur_s[s] / m;
    auto f = [&](const sc::State& y) { return sc::State(sc::spacecraft_derivative<Dynamics>(y, prog.u[s], inv_m, p.inertia_kgm2, jinv, dyn)); };
    for (int k = 0; k < m; ++k) {
      const sc::State k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      sc::normalize_quaternion(x);
      out.push_back(x.segment<3>(sc::kPos));
    }
  }
  return out;
}

// Spheres on or near the chord from the start to the goal, as large as the flown path allows
// (it clears them by rho + 0.3 m; the samples are < 0.2 m apart), radius 3 m or more: obstacles
// the path goes around.
std::vector<sc::Obstacle> beside(std::mt19937_64& rng, const std::vector<Eigen::Vector3d>& path, double rho) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  std::vector<sc::Obstacle> obs;
  const Eigen::Vector3d a = path.front(), b = path.back();
  for (int tries = 0; tries < 40 && obs.size() < 3; ++tries) {
    const Eigen::Vector3d c = a + (b - a) * (0.2 + 0.6 * u01(rng)) + 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    double clear = 1e300;
    for (const Eigen::Vector3d& q : path) clear = std::min(clear, (q - c).norm());
    for (const sc::Obstacle& o : obs) clear = std::min(clear, obs_scene::sd(o, c));
    const double r = std::min(12.0, clear - rho - 0.3);
    if (r >= 3.0) obs.push_back(obs_scene::sphere(c, r));
  }
  return obs;
}

struct Counts {
  hb::Stat time{"obstacle time bound T(L)", true}, dist{"L + 0.01 T(L) vs arc + 0.01 s", true},
      fuel{"max(J(L), 1e-4 T(L)) vs delta-v + 1e-4 s", true};
  long active = 0, programs = 0;
};

template <class Dynamics>
void run_programs(Counts& c, const Dynamics& dyn, long programs, std::uint64_t seed) {
  const sc::SpacecraftParams p;
  const double rho = 0.5 * p.size_m.minCoeff() + 0.48;
  std::mt19937_64 rng(seed);
  using Dir = sc::BasicDirectionalMinTimeHeuristic<Dynamics>;
  using Dist = sc::TimeRegularizedHeuristic<sc::BasicMinDistanceHeuristic<Dynamics>, sc::BasicMinTimeHeuristic<Dynamics>>;
  using Fuel = sc::TimeRegularizedHeuristic<sc::BasicMinFuelHeuristic<Dynamics, sc::DeltaVNorm::L2>, sc::BasicMinTimeHeuristic<Dynamics>>;
  for (long i = 0; i < programs; ++i) {
    const sc::State goal = hb::random_goal(rng, 0.8);
    const hb::Program prog = hb::random_program(rng, p, Dynamics::kRotatingFrame ? 600.0 : 200.0);
    const hb::Outcome o = hb::integrate_backward(p, dyn, goal, prog, 0.002, 0.25);
    if (!o.finite) continue;
    const std::vector<Eigen::Vector3d> path = fly(p, dyn, o.start, prog);
    const std::vector<sc::Obstacle> obs = beside(rng, path, rho);
    if (obs.empty()) continue;
    auto bound = std::make_shared<sc::ObstacleBound>();
    sc::ObstacleBoundOptions bo;
    bo.max_cells = 40000;
    bo.cell_m = 1.0;  // small spheres: no field by default
    ASSERT_EQ(bound->configure(obs, std::vector<double>(obs.size(), rho), bo), nullptr);
    sc::GoalRegion g;
    g.position_m = goal.segment<3>(sc::kPos);
    g.velocity_mps = goal.segment<3>(sc::kVel);
    g.attitude = goal.segment<4>(sc::kQuat);
    g.angular_velocity_radps = goal.segment<3>(sc::kOmega);
    bound->set_goal(g.position_m);
    const sc::BasicMinTimeHeuristic<Dynamics> tb(p, goal, sc::MinTimeOptions{}, dyn);
    sc::ObstacleAwareHeuristic<Dir, Dynamics> ht(Dir(p, g, sc::AttitudeBound::Geodesic, dyn), bound, p, g, dyn);
    sc::ObstacleAwareHeuristic<Dist, Dynamics> hd(Dist{sc::BasicMinDistanceHeuristic<Dynamics>(p, goal, sc::MinDistanceOptions{}, dyn), tb, 0.01}, bound, p, g, dyn);
    sc::ObstacleAwareHeuristic<Fuel, Dynamics> hf(Fuel{sc::BasicMinFuelHeuristic<Dynamics, sc::DeltaVNorm::L2>(goal, dyn), tb, 1e-4}, bound, p, g, dyn);
    ht.prepare(o.start);
    if (!bound->ready()) continue;
    ++c.programs;
    // The obstacle parts alone (the base heuristics have their own tests): each must stay below
    // the program's cost; the wrapper is the max of them and the base.
    const sc::State& x = o.start;
    const double L = bound->path_length_m(x.segment<3>(sc::kPos));
    const double s0 = x.segment<3>(sc::kVel).norm();
    const double tg = ht.time_s(x, L, s0);
    if (ht(x) > ht.base()(x) + 1e-9) ++c.active;
    c.time.add(tg, o.time_s);
    c.dist.add(L + 0.01 * tg, o.arc_m + 0.01 * o.time_s);
    const double jf = Dynamics::kRotatingFrame ? 0.0 : sc::min_fuel_time_price_bound(L, s0, g.velocity_mps.norm(), 1e-4);
    c.fuel.add(std::fmax(jf, 1e-4 * tg), o.dv_l2_mps + 1e-4 * o.time_s);
    EXPECT_LE(ht(x), std::fmax(ht.base()(x), tg) + 1e-12);
    EXPECT_LE(hd(x), std::fmax(hd.base().base(x), L) + 0.01 * std::fmax(hd.base().time(x), tg) + 1e-12);
    (void)hf(x);
  }
}

}  // namespace

TEST(ObstacleBound, BackwardProgramsBesideObstacles) {
  Counts c;
  run_programs(c, sc::FreeSpace{}, 600, 21);
  std::printf("free space: %ld programs with obstacles beside them, the obstacle part active on %ld\n", c.programs, c.active);
  for (const hb::Stat* s : {&c.time, &c.dist, &c.fuel}) {
    s->print();
    EXPECT_EQ(s->violations, 0) << s->name << " worst excess " << s->worst_excess;
  }
  EXPECT_GT(c.programs, 200);
  Counts h;
  run_programs(h, sc::Hcw::for_altitude_km(400.0), 300, 22);
  std::printf("HCW 400 km: %ld programs, the obstacle part active on %ld\n", h.programs, h.active);
  for (const hb::Stat* s : {&h.time, &h.dist, &h.fuel}) {
    s->print();
    EXPECT_EQ(s->violations, 0) << s->name << " worst excess " << s->worst_excess;
  }
}

// The detour samples follow the geometric path: in front of a wall whose gap is 12 m off the
// line, the waypoint lies toward the gap, and the guided samples thrust toward it.
TEST(ObstacleBound, SamplesFollowThePath) {
  const std::vector<sc::Obstacle> obs = obs_scene::wall(Eigen::Quaterniond::Identity(), -15.0, 30.0, 12.0, 0.0, 8.0);
  auto bound = std::make_shared<sc::ObstacleBound>();
  ASSERT_EQ(bound->configure(obs, std::vector<double>(obs.size(), 0.98), sc::ObstacleBoundOptions{}), nullptr);
  bound->set_goal(Eigen::Vector3d::Zero());
  bound->prepare(Eigen::Vector3d(-45.0, 0.0, 0.0));
  ASSERT_TRUE(bound->ready());
  sc::SamplerOptions so;
  so.guided = 10;
  sc::RendezvousSampler sampler(sc::SpacecraftParams{}, so);
  sampler.set_goal(sc::GoalRegion{});
  sampler.set_path_field(bound);
  sc::State x = sc::State::Zero();
  x.segment<3>(sc::kPos) = Eigen::Vector3d(-22.0, 0.0, 0.0);
  x[sc::kQuat] = 1.0;  // aligned: body thrust = target-frame thrust
  Eigen::Vector3d wp;
  ASSERT_TRUE(sampler.laws().path_waypoint(x, so.path_lookahead_m, wp));
  EXPECT_GT(wp.y(), 4.0) << "the waypoint lies toward the gap";
  EXPECT_GT(bound->path_length_m(x.segment<3>(sc::kPos)), x.segment<3>(sc::kPos).norm()) << "the wall lengthens the way";
  for (int k = 0; k < 2 + so.path_samples; ++k) {
    sc::Control u;
    double dt = 0.0;
    sampler(x, 7, k, 12, u, dt);
    EXPECT_GT(u[sc::kThrust + 1], 0.0) << "sample " << k << " thrusts toward the gap";
  }
  // Without the field, the first sample is the objective's own law, straight at the goal.
  sc::RendezvousSampler plain(sc::SpacecraftParams{}, so);
  plain.set_goal(sc::GoalRegion{});
  sc::Control u;
  double dt = 0.0;
  plain(x, 7, 0, 12, u, dt);
  EXPECT_NEAR(u[sc::kThrust + 1], 0.0, 1e-12);
}
