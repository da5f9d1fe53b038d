// Consistency of every heuristic / cost pair on random planner edges: h(from) <= cost(edge) +
// h(to), with edges integrated by SpacecraftModel at the planner's step (the model's own RK4
// sub-steps), in free space and under HCW at 400 km. The pairs proven consistent (the relaxation
// arguments of heuristics.hpp) are asserted; for the others the violations and the worst ratio
// (h(from) - h(to)) / cost are printed. A second test takes one-step edges that end exactly at
// the goal (integrated backwards from it): there consistency is admissibility against one edge,
// the situation in which the issue measured the min-distance heuristic at 1.95x the chord cost.

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;

namespace {

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
Eigen::Vector3d random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

struct Tally {
  std::string name;
  bool proven = false;
  long n = 0, violations = 0;
  double worst = 0.0;  // max (h(from) - h(to)) / cost over edges with cost > 1e-9
  void add(double h_from, double c, double h_to) {
    ++n;
    const double scale = std::fmax(c, std::fmax(std::fabs(h_from), std::fabs(h_to)));
    if (!(h_from <= c + h_to + 1e-9 * scale + 1e-12)) ++violations;
    if (c > 1e-9) worst = std::fmax(worst, (h_from - h_to) / c);
  }
  void print() const {
    std::printf("  %-50s edges=%6ld violations=%6ld (%.2f%%)  worst (h_from - h_to)/cost=%7.4f  %s\n",
                name.c_str(), n, violations, 100.0 * violations / std::max(1L, n), worst,
                proven ? "(proven consistent)" : "(measured)");
  }
};

// Random planner-like edge start: far (|r| <= 200 m, |v| <= 1 m/s) or near the goal
// (within 5 m, |v| <= 0.1 m/s), random attitude, |w_i| <= 0.05 rad/s.
State random_from(std::mt19937_64& rng, const State& goal) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  State x;
  const bool near = u01(rng) < 0.5;
  x.segment<3>(sc::kPos) = near ? Eigen::Vector3d(goal.segment<3>(sc::kPos) + random_vec(rng, -5, 5))
                                : random_vec(rng, -200, 200);
  x.segment<3>(sc::kVel) = near ? random_vec(rng, -0.1, 0.1) : random_vec(rng, -1, 1);
  x.segment<4>(sc::kQuat) = random_quat(rng);
  x.segment<3>(sc::kOmega) = u01(rng) < 0.3 ? Eigen::Vector3d::Zero() : random_vec(rng, -0.05, 0.05);
  return x;
}
Control random_control(std::mt19937_64& rng, const sc::SpacecraftParams& p) {
  std::uniform_real_distribution<double> u01(0.0, 1.0), sym(-1.0, 1.0);
  Control u;
  const double kind = u01(rng);
  for (int i = 0; i < 3; ++i) {
    u[i] = (kind < 0.5 ? sym(rng) : (u01(rng) < 0.5 ? -1.0 : 1.0)) * p.max_thrust_N[i];
    u[3 + i] = kind < 0.75 ? sym(rng) * p.max_torque_Nm[i] : 0.0;
  }
  return u;
}
State random_goal(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  State g = State::Zero();
  g.segment<3>(sc::kPos) = random_vec(rng, -20, 20);
  g.segment<4>(sc::kQuat) = random_quat(rng);
  if (u01(rng) < 0.4) {
    g.segment<3>(sc::kVel) = random_vec(rng, -0.1, 0.1);
    g.segment<3>(sc::kOmega) = random_vec(rng, -0.01, 0.01);
  }
  return g;
}

sc::MinTimeOptions mt(sc::AttitudeBound b, bool aligned = false) {
  sc::MinTimeOptions o;
  o.attitude = b;
  o.assume_aligned = aligned;
  return o;
}

}  // namespace

TEST(HeuristicConsistency, RandomEdgesFreeSpaceAndHcw) {
  std::mt19937_64 rng(31);
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(400.0);
  std::vector<Tally> t = {
      {"MinTime/None + ElapsedTime", true},
      {"MinTime/Geodesic + ElapsedTime", true},
      {"MinTime/PerAxis + ElapsedTime", false},
      {"MinTime/Geodesic assume_aligned + ElapsedTime", false},
      {"MinDistance + PathLength arc", false},
      {"MinDistance + PathLength chord", false},
      {"MinDistance + PathLength polyline(8)", false},
      {"MinFuelL2 + DeltaVL2", true},
      {"MinFuelL1 + DeltaVL1", true},
      {"HCW BasicMinTime<Hcw>/Geodesic + ElapsedTime", false},
      {"HCW BasicMinDistance<Hcw> + PathLength arc", false},
      {"HCW BasicMinFuel<Hcw, L2> + DeltaVL2", true},
      {"HCW BasicMinFuel<Hcw, L1> + DeltaVL1", true},
  };
  const sc::PathLengthCost arc, chord = sc::PathLengthCost::chord(), poly(8);
  const sc::ElapsedTimeCost et;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int kEdges = 20000;
  for (int k = 0; k < kEdges; ++k) {
    sc::SpacecraftParams p;
    if (k % 2) {
      // anisotropic, physical
      const Eigen::Matrix3d r = sc::rotation_matrix(random_quat(rng));
      p.inertia_kgm2 = r * Eigen::Vector3d(12.0, 16.0, 20.0).asDiagonal() * r.transpose();
    }
    const sc::SpacecraftModel<> fs_model(p);
    const sc::SpacecraftModel<sc::NoObstacles, sc::Hcw> hcw_model(p, sc::NoObstacles{}, sc::ModelOptions{}, hcw);
    const State goal = random_goal(rng);
    const State from = random_from(rng, goal);
    const Control u = random_control(rng, p);
    const double dt = u01(rng) < 0.5 ? 1.0 : 5.0;
    // 256 RK4 sub-steps: the property is the heuristics', so the edge is integrated far more
    // finely than the planner's default (whose own error, ~5e-6 m/s of delta-v for a 5 s step
    // at full torque from rest, would otherwise show as violations of the tight pairs).
    const State to = fs_model.step(from, u, dt, 256);
    const State to_h = hcw_model.step(from, u, dt, 256);
    auto add = [&](int i, const auto& h, double c, const State& end) { t[i].add(h(from), c, h(end)); };
    const sc::AttitudeBound b3[3] = {sc::AttitudeBound::None, sc::AttitudeBound::Geodesic, sc::AttitudeBound::PerAxis};
    for (int i = 0; i < 3; ++i) add(i, sc::MinTimeHeuristic(p, goal, mt(b3[i])), dt, to);
    add(3, sc::MinTimeHeuristic(p, goal, mt(sc::AttitudeBound::Geodesic, true)), dt, to);
    const sc::MinDistanceHeuristic md(p, goal);
    add(4, md, arc(from, u, to, dt), to);
    add(5, md, chord(from, u, to, dt), to);
    add(6, md, poly(from, u, to, dt), to);
    add(7, sc::MinFuelL2Heuristic(goal), sc::DeltaVL2Cost(p.mass_kg)(from, u, to, dt), to);
    add(8, sc::MinFuelL1Heuristic(goal), sc::DeltaVL1Cost(p.mass_kg)(from, u, to, dt), to);
    add(9, sc::BasicMinTimeHeuristic<sc::Hcw>(p, goal, sc::MinTimeOptions{}, hcw), dt, to_h);
    add(10, sc::BasicMinDistanceHeuristic<sc::Hcw>(p, goal, sc::MinDistanceOptions{}, hcw), arc(from, u, to_h, dt), to_h);
    add(11, sc::BasicMinFuelHeuristic<sc::Hcw, sc::DeltaVNorm::L2>(goal, hcw),
        sc::DeltaVL2Cost(p.mass_kg)(from, u, to_h, dt), to_h);
    add(12, sc::BasicMinFuelHeuristic<sc::Hcw, sc::DeltaVNorm::L1>(goal, hcw),
        sc::DeltaVL1Cost(p.mass_kg)(from, u, to_h, dt), to_h);
    (void)et;
  }
  std::printf("consistency h(from) <= cost + h(to) on %d random edges (1 s and 5 s steps):\n", kEdges);
  for (const Tally& x : t) {
    x.print();
    if (x.proven) {
      EXPECT_EQ(x.violations, 0) << x.name;
    }
  }
}

TEST(HeuristicConsistency, OneStepEdgesIntoTheGoal) {
  // from = a state integrated one planning step backwards from `to`, so the edge from -> to is
  // real. (a) `to` = the goal at rest: consistency is admissibility against one edge, h(from)
  // <= cost(edge), proven for the arc cost when the attitude is held. (b) `to` anywhere inside
  // the standard goal tolerance (1 m, 0.05 m/s): the last edge of a plan, where the issue saw
  // the min-distance heuristic drop by up to 1.95x the chord cost.
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Tally arc_held{"(a) MinDistance + arc, attitude held", true};
  Tally arc_turn{"(a) MinDistance + arc, body turning", false};
  Tally chord_a{"(a) MinDistance + chord", false};
  Tally time_a{"(a) MinTime/Geodesic + ElapsedTime", true};
  Tally fuel_a{"(a) MinFuelL2 + DeltaVL2", true};
  Tally arc_b{"(b) MinDistance + arc, attitude held", false};
  Tally chord_b{"(b) MinDistance + chord, attitude held", false};
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  for (int k = 0; k < 20000; ++k) {
    State goal = State::Zero();
    goal.segment<3>(sc::kPos) = random_vec(rng, -20, 20);
    goal.segment<4>(sc::kQuat) = random_quat(rng);
    const bool held = u01(rng) < 0.5;
    Control u = random_control(rng, p);
    if (held) u.tail<3>().setZero();  // at rest and still: the attitude stays put
    const double dt = 5.0 * (0.2 + 0.8 * u01(rng));
    const State from = model.step(goal, u, -dt, 256);
    const sc::MinDistanceHeuristic md(p, goal);
    (held ? arc_held : arc_turn).add(md(from), sc::PathLengthCost{}(from, u, goal, dt), md(goal));
    chord_a.add(md(from), sc::PathLengthCost::chord()(from, u, goal, dt), md(goal));
    const sc::MinTimeHeuristic mth(p, goal);
    time_a.add(mth(from), dt, mth(goal));
    const sc::MinFuelL2Heuristic mf(goal);
    fuel_a.add(mf(from), sc::DeltaVL2Cost(p.mass_kg)(from, u, goal, dt), mf(goal));
    // (b): the edge ends inside the tolerance, with a velocity that the step reversed.
    State to = goal;
    to.segment<3>(sc::kPos) += random_vec(rng, -0.57, 0.57);
    to.segment<3>(sc::kVel) = random_vec(rng, -0.028, 0.028);
    Control ub = Control::Zero();
    ub.head<3>() = random_control(rng, p).head<3>();
    const State from_b = model.step(to, ub, -5.0, 256);
    arc_b.add(md(from_b), sc::PathLengthCost{}(from_b, ub, to, 5.0), md(to));
    chord_b.add(md(from_b), sc::PathLengthCost::chord()(from_b, ub, to, 5.0), md(to));
  }
  std::printf("one-step edges (20000, step 1-5 s; (b) 5 s):\n");
  for (const Tally* x : {&arc_held, &arc_turn, &chord_a, &time_a, &fuel_a, &arc_b, &chord_b}) {
    x->print();
    if (x->proven) {
      EXPECT_EQ(x->violations, 0) << x->name;
    }
  }
  // The chord pairing drops by more than the edge's cost near the goal; the arc pairing much less.
  EXPECT_GT(chord_b.worst, 1.2);
  EXPECT_LT(arc_b.worst, chord_b.worst);
}
