#pragma once
// Backward-integration property test of the heuristics (shared by the fast unit test in
// tests/spacecraft/test_heuristic_backward.cpp and the 100 000-program run in tests/slow/).
//
// A random piecewise-constant control program (thrust and torque inside the boxes) is integrated
// backwards in time from a random goal state. Flying the same program forwards from the state it
// reaches goes back to the goal, so that start state has a known achievable cost-to-go: the
// program's duration (s), its arc length ∫|v| dt (m) and its delta-v Σ|u| dt / m in the L1 and
// L2 norms (m/s). An admissible heuristic must not exceed them; for the others the worst ratio
// h / achievable is measured.
//
// Integration: classical RK4 on the 13-state plus the arc length (s' = |v|), backwards, with
// sub-steps of at most 1 s (5 s on coasting segments) and 0.02 rad of rotation, quaternion
// renormalised after each. RK4 on |v| loses accuracy where the velocity passes near zero (a
// kink), so there, and on whole FreeSpace segments of zero torque that start at zero body rate
// (constant target-frame acceleration), the arc comes from the closed form
// constant_acceleration_arc_length_m (itself checked against quadrature in
// test_sc_goal_costs.cpp). Programs on which a claimed-admissible heuristic comes within 1e-6
// of its cost are integrated again, finer (evaluate()).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace hb {

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;

constexpr int kMaxSegments = 8;

struct Program {
  int n = 0;
  Control u[kMaxSegments];
  double dur_s[kMaxSegments];
  bool coast[kMaxSegments];  // zero thrust and torque
};

// What flying `program` from `start` achieves, ending at the goal.
struct Outcome {
  State start;
  double time_s = 0.0;
  double arc_m = 0.0;
  double dv_l1_mps = 0.0;
  double dv_l2_mps = 0.0;
  bool finite = true;
};

inline Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
inline Eigen::Vector3d random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}
inline Eigen::Matrix3d random_inertia(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(8.0, 24.0);
  for (;;) {
    const Eigen::Vector3d l(u(rng), u(rng), u(rng));
    if (l.maxCoeff() >= l.sum() - l.maxCoeff()) continue;  // triangle inequality
    const Eigen::Matrix3d r = sc::rotation_matrix(random_quat(rng));
    return r * l.asDiagonal() * r.transpose();
  }
}

// A random goal: position within 50 m of the origin (or the origin), at rest and still in
// `rest_fraction` of the cases, else with a random velocity (|v_i| <= 0.2 m/s) and body rate
// (|w_i| <= 0.02 rad/s); random attitude.
inline State random_goal(std::mt19937_64& rng, double rest_fraction) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  State g = State::Zero();
  if (u01(rng) < 0.7) g.segment<3>(sc::kPos) = random_vec(rng, -50, 50);
  g.segment<4>(sc::kQuat) = random_quat(rng);
  if (u01(rng) >= rest_fraction) {
    g.segment<3>(sc::kVel) = random_vec(rng, -0.2, 0.2);
    g.segment<3>(sc::kOmega) = random_vec(rng, -0.02, 0.02);
  }
  return g;
}

// A random program. Kinds: uniform in the boxes; box corners (bang-bang thrust, torque at a
// corner or zero); held attitude (random thrust, zero torque); single body axis at full thrust,
// zero torque (straight 1-D motion when the goal is at rest and still: where MinDistance is
// tight); burn - coast - burn with a long coast (what HCW drifts exploit). `max_coast_s` sets
// the coast length.
inline Program random_program(std::mt19937_64& rng, const sc::SpacecraftParams& p, double max_coast_s) {
  std::uniform_real_distribution<double> u01(0.0, 1.0), sym(-1.0, 1.0);
  std::uniform_int_distribution<int> nseg(1, 6), axis(0, 2);
  Program prog;
  const double kind = u01(rng);
  auto thrust_uniform = [&]() -> Eigen::Vector3d { return Eigen::Vector3d(sym(rng), sym(rng), sym(rng)).cwiseProduct(p.max_thrust_N); };
  auto thrust_corner = [&]() -> Eigen::Vector3d {
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) t[i] = (u01(rng) < 0.5 ? -1.0 : 1.0) * p.max_thrust_N[i];
    return t;
  };
  auto torque_uniform = [&]() -> Eigen::Vector3d { return Eigen::Vector3d(sym(rng), sym(rng), sym(rng)).cwiseProduct(p.max_torque_Nm); };
  auto torque_corner = [&]() -> Eigen::Vector3d {
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) t[i] = (u01(rng) < 0.5 ? -1.0 : 1.0) * p.max_torque_Nm[i];
    return t;
  };
  if (kind < 0.8) {
    prog.n = nseg(rng);
    const int k = kind < 0.25 ? 0 : kind < 0.5 ? 1 : kind < 0.65 ? 2 : 3;
    const int ax = axis(rng);
    const double sgn = u01(rng) < 0.5 ? -1.0 : 1.0;
    for (int s = 0; s < prog.n; ++s) {
      Control c = Control::Zero();
      switch (k) {
        case 0:
          c << thrust_uniform(), torque_uniform();
          break;
        case 1:
          c.head<3>() = thrust_corner();
          if (u01(rng) < 0.6) c.tail<3>() = torque_corner();
          break;
        case 2:
          c.head<3>() = thrust_uniform();
          break;
        default:
          // One body axis, the sign flipping now and then: accelerate, brake, reverse.
          c[ax] = (u01(rng) < 0.7 ? sgn : -sgn) * p.max_thrust_N[ax];
          break;
      }
      prog.u[s] = c;
      prog.dur_s[s] = 1.0 + 39.0 * u01(rng);
      prog.coast[s] = false;
    }
  } else {
    prog.n = 3;
    Control b1 = Control::Zero(), b2 = Control::Zero();
    b1.head<3>() = thrust_uniform();
    b2.head<3>() = thrust_uniform();
    prog.u[0] = b1;
    prog.dur_s[0] = 1.0 + 29.0 * u01(rng);
    prog.u[1] = Control::Zero();
    prog.dur_s[1] = max_coast_s * u01(rng) + 1.0;
    prog.u[2] = b2;
    prog.dur_s[2] = 1.0 + 29.0 * u01(rng);
    prog.coast[0] = prog.coast[2] = false;
    prog.coast[1] = true;
  }
  return prog;
}

// Fly `prog` backwards from `goal` under `dyn`.
// Sub-steps: at most `max_turn_rad` of rotation and `max_step_s` seconds (5x that on coasts).
template <class Dynamics>
Outcome integrate_backward(const sc::SpacecraftParams& p, const Dynamics& dyn, const State& goal,
                           const Program& prog, double max_turn_rad = 0.02, double max_step_s = 1.0) {
  const Eigen::Matrix3d jinv = p.inertia_kgm2.inverse();
  const double inv_m = 1.0 / p.mass_kg;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia_kgm2, Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues()[0], lmax = eig.eigenvalues()[2];
  const double kappa = lmax / lmin;
  const double n = dyn.frame_rate_T_radps().norm();
  const double gg = 1.5 * n * n * (lmax - lmin) / lmin;  // bound on the gravity-gradient rate change
  Outcome out;
  State x = goal;
  for (int s = prog.n - 1; s >= 0; --s) {
    const Control& u = prog.u[s];
    const double T = prog.dur_s[s];
    out.time_s += T;
    out.dv_l1_mps += u.head<3>().cwiseAbs().sum() * T * inv_m;
    out.dv_l2_mps += u.head<3>().norm() * T * inv_m;
    const bool held = !Dynamics::kRotatingFrame && u.tail<3>().isZero(0.0) &&
                      x.segment<3>(sc::kOmega).isZero(0.0);
    // Bound on the rotation over the segment: |J omega_I| changes only by the torques, so
    // |omega| <= kappa (|omega0| + n) + n + (|tau| / lambda_min + gg) T.
    const double w = x.segment<3>(sc::kOmega).norm();
    const double rate = kappa * (w + n) + n + (u.tail<3>().norm() / lmin + gg) * T;
    const double turn = rate * T;
    const double hmax = prog.coast[s] ? 5.0 * max_step_s : max_step_s;
    const int m = std::max(1, static_cast<int>(std::ceil(std::max(T / hmax, turn / max_turn_rad))));
    const double h = T / m;
    const Eigen::Vector3d v_end = x.segment<3>(sc::kVel);
    auto f = [&](const State& y) {
      return State(-sc::spacecraft_derivative<Dynamics>(y, u, inv_m, p.inertia_kgm2, jinv, dyn));
    };
    double arc = 0.0;
    for (int k = 0; k < m; ++k) {
      const State k1 = f(x);
      const State x2 = x + 0.5 * h * k1;
      const State k2 = f(x2);
      const State x3 = x + 0.5 * h * k2;
      const State k3 = f(x3);
      const State x4 = x + h * k3;
      const State k4 = f(x4);
      const double rk4_arc = h / 6.0 *
                             (x.segment<3>(sc::kVel).norm() + 2.0 * x2.segment<3>(sc::kVel).norm() +
                              2.0 * x3.segment<3>(sc::kVel).norm() + x4.segment<3>(sc::kVel).norm());
      const Eigen::Vector3d vb = x.segment<3>(sc::kVel);  // forward: the sub-step's end
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      sc::normalize_quaternion(x);
      // Where the speed dips below the velocity change of the sub-step, |v| has a kink that RK4
      // resolves poorly; the linear-velocity closed form is exact there up to the (small)
      // change of the acceleration within the sub-step.
      const Eigen::Vector3d va = x.segment<3>(sc::kVel);  // forward: the sub-step's start
      const Eigen::Vector3d dv = vb - va;
      double vmin = std::min(va.norm(), vb.norm());
      const double dv2 = dv.squaredNorm();
      if (dv2 > 0.0) {
        const double ts = -va.dot(dv) / dv2;
        if (ts > 0.0 && ts < 1.0) vmin = std::min(vmin, (va + ts * dv).norm());
      }
      arc += vmin < 2.0 * std::sqrt(dv2) ? sc::constant_acceleration_arc_length_m(va, dv / h, h) : rk4_arc;
    }
    if (held) {
      // Constant acceleration a = R(q) u / m over the whole segment (flown forwards from x).
      const Eigen::Vector3d a = sc::rotate(x.segment<4>(sc::kQuat), u.head<3>()) * inv_m;
      arc = sc::constant_acceleration_arc_length_m(v_end - a * T, a, T);
    }
    out.arc_m += arc;
  }
  out.start = x;
  out.finite = x.allFinite();
  return out;
}

// Running statistics of h / achievable for one heuristic.
struct Stat {
  std::string name;
  bool admissible = true;  // claimed admissible: violations are failures
  long n = 0;
  long violations = 0;
  double worst_ratio = 0.0;
  double sum_ratio = 0.0;
  long ratio_n = 0;
  double worst_excess = 0.0;  // max of h - achievable (units of the cost)

  // h <= c (1 + 1e-9) + 1e-10 counts as no violation (rounding of the integration).
  void add(double h, double c) {
    ++n;
    if (!(h <= c * (1.0 + 1e-9) + 1e-10)) {
      ++violations;
      worst_excess = std::max(worst_excess, h - c);
    }
    if (c > 1e-6) {
      const double r = h / c;
      worst_ratio = std::max(worst_ratio, r);
      sum_ratio += r;
      ++ratio_n;
    }
  }
  void print() const {
    std::printf("  %-46s n=%7ld  violations=%6ld  worst h/c=%7.4f  mean h/c=%6.4f  %s\n",
                name.c_str(), n, violations, worst_ratio, ratio_n ? sum_ratio / ratio_n : 0.0,
                admissible ? "(claimed admissible)" : "(measured only)");
  }
};

// Every heuristic of heuristics.hpp for one vehicle, evaluated on backward programs.
struct Suite {
  std::deque<Stat> stats;  // a deque: Samples keep pointers to its elements
  Stat& get(const std::string& name, bool admissible) {
    for (Stat& s : stats)
      if (s.name == name) return s;
    stats.push_back(Stat{});
    stats.back().name = name;
    stats.back().admissible = admissible;
    return stats.back();
  }
  void print(const char* title) const {
    std::printf("%s\n", title);
    for (const Stat& s : stats) s.print();
  }
};

inline sc::MinTimeOptions mt_opts(sc::AttitudeBound b, bool aligned) {
  sc::MinTimeOptions o;
  o.attitude = b;
  o.assume_aligned = aligned;
  return o;
}

// One heuristic's value against one achievable cost, before it is recorded.
struct Sample {
  Stat* stat;
  double h, c;
};

// Evaluates `fill(outcome, samples)` on the coarse integration; when a claimed-admissible
// heuristic comes within 1e-6 of its cost (or above it), the program is integrated again ten
// times finer in rotation and four times finer in time (RK4 error ~1e4 times smaller) and that
// outcome is used, so that the 1e-9 slack tests the heuristic and not the integration.
template <class Dynamics, class Fill>
void evaluate(const sc::SpacecraftParams& p, const Dynamics& dyn, const State& goal,
              const Program& prog, const Fill& fill, long& refined) {
  std::vector<Sample> samples;
  Outcome o = integrate_backward(p, dyn, goal, prog);
  if (!o.finite) return;
  fill(o, samples);
  bool tight = false;
  for (const Sample& sm : samples)
    if (sm.stat->admissible && sm.h > sm.c * (1.0 - 1e-6) - 1e-10) tight = true;
  if (tight) {
    ++refined;
    o = integrate_backward(p, dyn, goal, prog, 0.002, 0.25);
    samples.clear();
    fill(o, samples);
  }
  for (const Sample& sm : samples) sm.stat->add(sm.h, sm.c);
}

// Free space: `programs` programs with the vehicle `p`. Returns how many were refined.
inline long run_free_space(Suite& suite, const sc::SpacecraftParams& p, const char* tag,
                           long programs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const sc::FreeSpace fs;
  const std::string t = tag;
  const char* names[9] = {" MinTime/None",
                          " MinTime/Geodesic",
                          " MinTime/PerAxis",
                          " MinTime/Geodesic assume_aligned",
                          " MinDistance (goal at rest)",
                          " MinDistance (moving goal: |d|)",
                          " MinDistance assume_aligned",
                          " MinFuelL2 vs L2 delta-v",
                          " MinFuelL1 vs L1 delta-v"};
  const bool claimed[9] = {true, true, false, false, true, true, false, true, true};
  Stat* st[9];
  for (int k = 0; k < 9; ++k) st[k] = &suite.get(t + names[k], claimed[k]);
  sc::MinDistanceOptions al;
  al.assume_aligned = true;
  long refined = 0;
  for (long i = 0; i < programs; ++i) {
    const State goal = random_goal(rng, 0.5);
    const Program prog = random_program(rng, p, 200.0);
    const bool rest = goal.segment<3>(sc::kVel).isZero(0.0);
    auto fill = [&](const Outcome& o, std::vector<Sample>& out) {
      const State& x = o.start;
      out.push_back({st[0], sc::MinTimeHeuristic(p, goal, mt_opts(sc::AttitudeBound::None, false))(x), o.time_s});
      out.push_back({st[1], sc::MinTimeHeuristic(p, goal, mt_opts(sc::AttitudeBound::Geodesic, false))(x), o.time_s});
      out.push_back({st[2], sc::MinTimeHeuristic(p, goal, mt_opts(sc::AttitudeBound::PerAxis, false))(x), o.time_s});
      out.push_back({st[3], sc::MinTimeHeuristic(p, goal, mt_opts(sc::AttitudeBound::Geodesic, true))(x), o.time_s});
      out.push_back({rest ? st[4] : st[5], sc::MinDistanceHeuristic(p, goal)(x), o.arc_m});
      out.push_back({st[6], sc::MinDistanceHeuristic(p, goal, al)(x), o.arc_m});
      out.push_back({st[7], sc::MinFuelL2Heuristic(goal)(x), o.dv_l2_mps});
      out.push_back({st[8], sc::MinFuelL1Heuristic(goal)(x), o.dv_l1_mps});
    };
    evaluate(p, fs, goal, prog, fill, refined);
  }
  return refined;
}

// HCW: the Hcw-aware heuristics (claimed admissible) and, measured only, the free-space
// heuristics used unchanged in orbit. Coasts up to 6000 s (about one orbit at 400 km).
inline long run_hcw(Suite& suite, const sc::SpacecraftParams& p, const char* tag, const sc::Hcw& hcw,
                    long programs, std::uint64_t seed) {
  using sc::Hcw;
  std::mt19937_64 rng(seed);
  const std::string t = tag;
  const char* names[10] = {" BasicMinTime<Hcw>/None",
                           " BasicMinTime<Hcw>/Geodesic",
                           " BasicMinTime<Hcw>/Geodesic, 1 refinement",
                           " MinTime (free space) flown in HCW",
                           " BasicMinDistance<Hcw> (goal at rest)",
                           " BasicMinDistance<Hcw> (moving goal: |d|)",
                           " MinDistance (free space) flown in HCW",
                           " BasicMinFuel<Hcw, L2> vs L2 delta-v",
                           " BasicMinFuel<Hcw, L1> vs L1 delta-v",
                           " MinFuelL2 (free space) flown in HCW"};
  const bool claimed[10] = {true, true, true, false, true, true, false, true, true, false};
  Stat* st[10];
  for (int k = 0; k < 10; ++k) st[k] = &suite.get(t + names[k], claimed[k]);
  sc::MinTimeOptions one = mt_opts(sc::AttitudeBound::Geodesic, false);
  one.natural_refinements = 1;
  long refined = 0;
  for (long i = 0; i < programs; ++i) {
    const State goal = random_goal(rng, 0.5);
    const Program prog = random_program(rng, p, 6000.0);
    const bool rest = goal.segment<3>(sc::kVel).isZero(0.0);
    auto fill = [&](const Outcome& o, std::vector<Sample>& out) {
      const State& x = o.start;
      out.push_back({st[0], sc::BasicMinTimeHeuristic<Hcw>(p, goal, mt_opts(sc::AttitudeBound::None, false), hcw)(x), o.time_s});
      out.push_back({st[1], sc::BasicMinTimeHeuristic<Hcw>(p, goal, mt_opts(sc::AttitudeBound::Geodesic, false), hcw)(x), o.time_s});
      out.push_back({st[2], sc::BasicMinTimeHeuristic<Hcw>(p, goal, one, hcw)(x), o.time_s});
      out.push_back({st[3], sc::MinTimeHeuristic(p, goal)(x), o.time_s});
      out.push_back({rest ? st[4] : st[5], sc::BasicMinDistanceHeuristic<Hcw>(p, goal, sc::MinDistanceOptions{}, hcw)(x), o.arc_m});
      out.push_back({st[6], sc::MinDistanceHeuristic(p, goal)(x), o.arc_m});
      out.push_back({st[7], sc::BasicMinFuelHeuristic<Hcw, sc::DeltaVNorm::L2>(goal, hcw)(x), o.dv_l2_mps});
      out.push_back({st[8], sc::BasicMinFuelHeuristic<Hcw, sc::DeltaVNorm::L1>(goal, hcw)(x), o.dv_l1_mps});
      out.push_back({st[9], sc::MinFuelL2Heuristic(goal)(x), o.dv_l2_mps});
    };
    evaluate(p, hcw, goal, prog, fill, refined);
  }
  return refined;
}

}  // namespace hb
