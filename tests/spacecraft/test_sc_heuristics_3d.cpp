// Three-dimensional checks of MinTimeHeuristic and MinDistanceHeuristic: on random cases they
// never exceed the cost of an actual feasible trajectory, flown through SpacecraftModel where
// the controls are piecewise constant (per-axis bang-bang of the aligned vehicle, the same with
// a fixed rotated body, eigen-axis slews, brake-then-go-straight); they are zero at the goal.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sbmpo/models/bang_bang.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;

namespace {

constexpr double kPi = 3.14159265358979323846;

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
Eigen::Vector3d random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}
State make_state(const Eigen::Vector3d& r, const Eigen::Vector3d& v, const Quat& q,
                 const Eigen::Vector3d& w) {
  State x;
  x << r, v, q, w;
  return x;
}
Eigen::Matrix3d random_inertia(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(10.0, 18.0);  // 10 + 10 > 18: physical
  const Eigen::Matrix3d r = sc::rotation_matrix(random_quat(rng));
  return r * Eigen::Vector3d(u(rng), u(rng), u(rng)).asDiagonal() * r.transpose();
}

// Rest-to-rest... or rather (x0, v0) -> rest at xf, symmetric bound a: the time-optimal
// two-arc profile, derived here independently of bang_bang.hpp. First arc: acceleration s*a up
// to the peak velocity vm, then -s*a down to 0. d = (2 vm^2 - v0^2) / (2 s a).
struct Profile {
  double sign = 0.0, t1 = 0.0, t2 = 0.0;
  double total() const { return t1 + t2; }
  double accel(double t, double a) const {
    if (t < t1) return sign * a;
    if (t < t1 + t2) return -sign * a;
    return 0.0;
  }
};
Profile to_rest_profile(double x0, double v0, double xf, double a) {
  Profile best;
  double best_t = std::numeric_limits<double>::infinity();
  const double d = xf - x0;
  for (double s : {1.0, -1.0}) {
    const double vm2 = s * a * d + 0.5 * v0 * v0;
    if (vm2 < 0.0) continue;
    const double vm = s * std::sqrt(vm2);
    const double t1 = (vm - v0) / (s * a);
    if (t1 < -1e-12) continue;
    const double t2 = std::fabs(vm) / a;
    if (t1 + t2 < best_t) {
      best_t = t1 + t2;
      best = Profile{s, std::fmax(0.0, t1), t2};
    }
  }
  return best;
}

// Flies three per-axis profiles (target-frame accelerations a_axis[i]) with a fixed attitude q
// through the model; the body thrust is m R(q)^T a_T, which must lie inside the thrust box.
// Returns the final state and the flown path length (polyline of fine model steps).
struct Flight {
  State end;
  double length_m = 0.0;
  double time_s = 0.0;
  bool thrust_in_box = true;
};
Flight fly_axes(const sc::SpacecraftModel<>& model, const State& x0, const Profile prof[3],
                const Eigen::Vector3d& a_axis) {
  const sc::SpacecraftParams& p = model.params();
  std::vector<double> events = {0.0};
  for (int i = 0; i < 3; ++i) {
    events.push_back(prof[i].t1);
    events.push_back(prof[i].total());
  }
  std::sort(events.begin(), events.end());
  Flight f;
  f.time_s = events.back();
  State x = x0;
  const Eigen::Matrix3d rt = sc::rotation_matrix(x0.segment<4>(sc::kQuat)).transpose();
  for (std::size_t k = 0; k + 1 < events.size(); ++k) {
    const double t0 = events[k], t1 = events[k + 1];
    if (t1 - t0 <= 0.0) continue;
    const double mid = 0.5 * (t0 + t1);
    Eigen::Vector3d a_t;
    for (int i = 0; i < 3; ++i) a_t[i] = prof[i].accel(mid, a_axis[i]);
    Control u = Control::Zero();
    u.head<3>() = p.mass_kg * rt * a_t;
    for (int i = 0; i < 3; ++i)
      if (std::fabs(u[i]) > p.max_thrust_N[i] * (1.0 + 1e-12)) f.thrust_in_box = false;
    const int n = 64;
    for (int j = 0; j < n; ++j) {
      const State nx = model.step(x, u, (t1 - t0) / n, 1);
      f.length_m += (nx.head<3>() - x.head<3>()).norm();
      x = nx;
    }
  }
  f.end = x;
  return f;
}

// Rest-to-rest slew by angle theta about the fixed body axis e (unit), bang-bang with angular
// acceleration alpha; requires e to be a principal axis of J (no gyroscopic torque).
State fly_slew(const sc::SpacecraftModel<>& model, const State& x0, const Eigen::Vector3d& e,
               double theta, double alpha) {
  const double lambda = e.dot(model.params().inertia_kgm2 * e);
  const double half = std::sqrt(theta / alpha);
  Control u = Control::Zero();
  u.segment<3>(sc::kTorque) = alpha * lambda * e;
  State x = model.step(x0, u, half, 200);
  u.segment<3>(sc::kTorque) *= -1.0;
  return model.step(x, u, half, 200);
}

// Largest scale c such that c * e fits in the box |tau_i| <= box_i.
double box_scale(const Eigen::Vector3d& e, const Eigen::Vector3d& box) {
  double c = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    if (e[i] != 0.0) c = std::fmin(c, box[i] / std::fabs(e[i]));
  return c;
}

sc::MinTimeOptions opts(bool aligned, sc::AttitudeBound att) {
  sc::MinTimeOptions o;
  o.assume_aligned = aligned;
  o.attitude = att;
  return o;
}

}  // namespace

TEST(ScHeuristic3d, ZeroAtTheGoal) {
  std::mt19937_64 rng(201);
  for (int i = 0; i < 100; ++i) {
    sc::SpacecraftParams p;
    if (i % 2) p.inertia_kgm2 = random_inertia(rng);
    const State goal = make_state(random_vec(rng, -50, 50), random_vec(rng, -0.2, 0.2),
                                  random_quat(rng), random_vec(rng, -0.05, 0.05));
    for (bool aligned : {false, true})
      for (auto att : {sc::AttitudeBound::None, sc::AttitudeBound::PerAxis,
                       sc::AttitudeBound::Geodesic}) {
        const sc::MinTimeHeuristic h(p, goal, opts(aligned, att));
        EXPECT_LT(h(goal), 1e-12);  // bang_bang_min_time rounds to ~1e-15 for a moving goal
        EXPECT_GE(h(make_state(goal.head<3>() + Eigen::Vector3d(1, 0, 0), goal.segment<3>(3),
                               goal.segment<4>(6), goal.tail<3>())),
                  0.0);
      }
    State rest_goal = goal;
    rest_goal.segment<3>(sc::kVel).setZero();
    for (bool aligned : {false, true}) {
      sc::MinDistanceOptions o;
      o.assume_aligned = aligned;
      EXPECT_EQ(sc::MinDistanceHeuristic(p, rest_goal, o)(rest_goal), 0.0);
    }
    // A moving goal: min distance falls back to the straight-line distance.
    const sc::MinDistanceHeuristic hm(p, goal);
    const State probe = make_state(goal.head<3>() + Eigen::Vector3d(3, 4, 0),
                                   Eigen::Vector3d(1, 0, 0), sc::quat_identity(),
                                   Eigen::Vector3d::Zero());
    EXPECT_NEAR(hm(probe), 5.0, 1e-12);
  }
}

TEST(ScHeuristic3d, MinTimeBelowFlownAlignedBangBang) {
  std::mt19937_64 rng(202);
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  const Eigen::Vector3d a_axis = p.max_thrust_N / p.mass_kg;
  const State goal = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                sc::quat_identity(), Eigen::Vector3d::Zero());
  double tight_sum = 0.0;
  const int n_cases = 60;
  for (int c = 0; c < n_cases; ++c) {
    const State x0 = make_state(random_vec(rng, -100, 100), random_vec(rng, -0.5, 0.5),
                                sc::quat_identity(), Eigen::Vector3d::Zero());
    Profile prof[3];
    for (int i = 0; i < 3; ++i) prof[i] = to_rest_profile(x0[i], x0[3 + i], 0.0, a_axis[i]);
    const Flight f = fly_axes(model, x0, prof, a_axis);
    ASSERT_TRUE(f.thrust_in_box);
    ASSERT_LT(f.end.head<6>().norm(), 1e-7) << "the flown trajectory must reach the goal";
    for (bool aligned : {false, true})
      for (auto att : {sc::AttitudeBound::PerAxis, sc::AttitudeBound::Geodesic}) {
        const double h = sc::MinTimeHeuristic(p, goal, opts(aligned, att))(x0);
        EXPECT_LE(h, f.time_s * (1.0 + 1e-9));
        if (aligned && att == sc::AttitudeBound::PerAxis) {
          EXPECT_NEAR(h, f.time_s, 1e-7 * f.time_s);  // exact for the aligned vehicle
          tight_sum += h / f.time_s;
        }
      }
    // The profile time agrees with bang_bang.hpp.
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(prof[i].total(),
                  sbmpo::bang_bang_min_time(x0[i], x0[3 + i], 0.0, 0.0, a_axis[i], a_axis[i]),
                  1e-9 * (1.0 + prof[i].total()));
  }
  EXPECT_NEAR(tight_sum / n_cases, 1.0, 1e-7);
}

TEST(ScHeuristic3d, MinTimeBelowFlownRotatedBodyTrajectory) {
  // A fixed, arbitrary attitude: the set {R u : u in the box} contains the ball of radius
  // min_i u_max_i, so per-axis target-frame accelerations of u_min / (m sqrt 3) are feasible.
  std::mt19937_64 rng(203);
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  const double a_c = p.max_thrust_N.minCoeff() / (p.mass_kg * std::sqrt(3.0));
  const Eigen::Vector3d a_axis = Eigen::Vector3d::Constant(a_c);
  for (int c = 0; c < 40; ++c) {
    const Quat q = random_quat(rng);
    const State x0 = make_state(random_vec(rng, -60, 60), random_vec(rng, -0.3, 0.3), q,
                                Eigen::Vector3d::Zero());
    const State goal = make_state(random_vec(rng, -5, 5), Eigen::Vector3d::Zero(), q,
                                  Eigen::Vector3d::Zero());
    Profile prof[3];
    for (int i = 0; i < 3; ++i) prof[i] = to_rest_profile(x0[i], x0[3 + i], goal[i], a_c);
    const Flight f = fly_axes(model, x0, prof, a_axis);
    ASSERT_TRUE(f.thrust_in_box);
    ASSERT_LT((f.end.head<6>() - goal.head<6>()).norm(), 1e-7);
    for (auto att : {sc::AttitudeBound::PerAxis, sc::AttitudeBound::Geodesic}) {
      EXPECT_LE(sc::MinTimeHeuristic(p, goal, opts(false, att))(x0), f.time_s * (1.0 + 1e-9));
    }
  }
}

TEST(ScHeuristic3d, AttitudeBoundsBelowFlownEigenAxisSlews) {
  std::mt19937_64 rng(204);
  std::uniform_real_distribution<double> ang(0.05, kPi - 0.05);
  int per_axis_tight = 0;
  for (int c = 0; c < 40; ++c) {
    sc::SpacecraftParams p;
    const bool isotropic = c % 2 == 0;
    Eigen::Vector3d e;
    if (isotropic) {
      e = random_vec(rng, -1, 1).normalized();  // every axis is principal
    } else {
      p.inertia_kgm2 = random_inertia(rng);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia_kgm2);
      e = eig.eigenvectors().col(c % 3);
    }
    ASSERT_EQ(p.validate(), nullptr);
    const sc::SpacecraftModel<> model(p);
    const double theta = ang(rng);
    const double lambda = e.dot(p.inertia_kgm2 * e);
    const double alpha = box_scale(e, p.max_torque_Nm) / lambda;
    // Start rotated by theta about e from the goal attitude, at rest; slew back about -e.
    const Quat qg = random_quat(rng);
    const Quat q0 = sc::quat_multiply(qg, sc::quat_from_rotation_vector_rad(theta * e));
    const State x0 = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), q0,
                                Eigen::Vector3d::Zero());
    const State goal = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), qg,
                                  Eigen::Vector3d::Zero());
    const State end = fly_slew(model, x0, -e, theta, alpha);
    const double t_slew = 2.0 * std::sqrt(theta / alpha);
    ASSERT_LT(sc::attitude_angle_rad(end.segment<4>(sc::kQuat), qg), 1e-7) << "case " << c << " theta " << theta << " alpha " << alpha;
    ASSERT_LT(end.segment<3>(sc::kOmega).norm(), 1e-9);

    const sc::MinTimeHeuristic per_axis(p, goal, opts(false, sc::AttitudeBound::PerAxis));
    const sc::MinTimeHeuristic geodesic(p, goal, opts(false, sc::AttitudeBound::Geodesic));
    const double hp = per_axis.attitude_time_s(x0), hg = geodesic.attitude_time_s(x0);
    EXPECT_LE(hp, t_slew * (1.0 + 1e-9));
    EXPECT_LE(hg, t_slew * (1.0 + 1e-9));
    // For the cube, the geodesic bound is the looser one on rest-to-rest slews.
    if (isotropic) {
      EXPECT_LE(hg, hp * (1.0 + 1e-9));
    }
    EXPECT_GT(hg, 0.0);
    // Documented: for the isotropic cube the per-axis bound equals the eigen-axis slew time.
    if (isotropic && std::fabs(hp - t_slew) < 1e-9 * t_slew) ++per_axis_tight;
  }
  EXPECT_EQ(per_axis_tight, 20);
}

TEST(ScHeuristic3d, CombinedMinTimeBelowSimultaneousManoeuvre) {
  // Translation with target-frame accelerations of u_min/(m sqrt 3) per axis stays feasible
  // whatever the attitude does, so it can be flown while an eigen-axis slew runs; the manoeuvre
  // takes max(T_translation, T_slew).
  std::mt19937_64 rng(205);
  std::uniform_real_distribution<double> ang(0.05, kPi - 0.05);
  const sc::SpacecraftParams p;
  const double a_c = p.max_thrust_N.minCoeff() / (p.mass_kg * std::sqrt(3.0));
  for (int c = 0; c < 200; ++c) {
    const Eigen::Vector3d e = random_vec(rng, -1, 1).normalized();
    const double theta = ang(rng);
    const Quat qg = random_quat(rng);
    const State x0 = make_state(random_vec(rng, -30, 30), random_vec(rng, -0.2, 0.2),
                                sc::quat_multiply(qg, sc::quat_from_rotation_vector_rad(theta * e)),
                                Eigen::Vector3d::Zero());
    const State goal = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), qg,
                                  Eigen::Vector3d::Zero());
    double t_trans = 0.0;
    for (int i = 0; i < 3; ++i) t_trans = std::fmax(t_trans, to_rest_profile(x0[i], x0[3 + i], 0.0, a_c).total());
    const double alpha = box_scale(e, p.max_torque_Nm) / p.inertia_kgm2(0, 0);
    const double t_feasible = std::fmax(t_trans, 2.0 * std::sqrt(theta / alpha));
    for (auto att : {sc::AttitudeBound::PerAxis, sc::AttitudeBound::Geodesic})
      EXPECT_LE(sc::MinTimeHeuristic(p, goal, opts(false, att))(x0), t_feasible * (1.0 + 1e-9));
  }
}

TEST(ScHeuristic3d, MinDistanceBelowFlownTrajectories) {
  std::mt19937_64 rng(206);
  const sc::SpacecraftParams p;
  const sc::SpacecraftModel<> model(p);
  const Eigen::Vector3d a_axis = p.max_thrust_N / p.mass_kg;
  const State goal = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                sc::quat_identity(), Eigen::Vector3d::Zero());
  sc::MinDistanceOptions aligned_opt;
  aligned_opt.assume_aligned = true;
  const sc::MinDistanceHeuristic h_any(p, goal), h_aligned(p, goal, aligned_opt);
  for (int c = 0; c < 60; ++c) {
    const State x0 = make_state(random_vec(rng, -40, 40), random_vec(rng, -0.8, 0.8),
                                sc::quat_identity(), Eigen::Vector3d::Zero());
    const double ha = h_any(x0), hl = h_aligned(x0);
    EXPECT_GE(ha, x0.head<3>().norm() * (1.0 - 1e-12));  // never below the straight line
    EXPECT_GE(hl, ha * (1.0 - 1e-12));                   // aligned bound is the tighter one

    // (1) The aligned per-axis bang-bang trajectory.
    Profile prof[3];
    for (int i = 0; i < 3; ++i) prof[i] = to_rest_profile(x0[i], x0[3 + i], 0.0, a_axis[i]);
    const Flight f = fly_axes(model, x0, prof, a_axis);
    ASSERT_LT(f.end.head<6>().norm(), 1e-7);
    EXPECT_LE(hl, f.length_m * (1.0 + 1e-9));

    // (2) Brake along the velocity at the largest aligned deceleration, then go straight.
    const Eigen::Vector3d v = x0.segment<3>(sc::kVel);
    const Eigen::Vector3d e = v.normalized();
    const double a_b = box_scale(e, a_axis);
    Control u = Control::Zero();
    u.head<3>() = -p.mass_kg * a_b * e;
    const double t_stop = v.norm() / a_b;
    State x = x0;
    double len = 0.0;
    for (int j = 0; j < 64; ++j) {
      const State nx = model.step(x, u, t_stop / 64, 1);
      len += (nx.head<3>() - x.head<3>()).norm();
      x = nx;
    }
    ASSERT_LT(x.segment<3>(sc::kVel).norm(), 1e-12);
    len += x.head<3>().norm();  // straight leg, flown slowly with no excess path
    EXPECT_LE(hl, len * (1.0 + 1e-9));
    EXPECT_LE(ha, len * (1.0 + 1e-9));
  }
}

TEST(ScHeuristic3d, MinDistanceReducesToAlgorithm1AlongTheVelocity) {
  std::mt19937_64 rng(207);
  const sc::SpacecraftParams p;
  const double a_iso = p.max_thrust_N.norm() / p.mass_kg;
  const State goal = make_state(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(),
                                sc::quat_identity(), Eigen::Vector3d::Zero());
  const sc::MinDistanceHeuristic h(p, goal);
  std::uniform_real_distribution<double> sd(-50, 50), sv(-0.6, 0.6);
  for (int c = 0; c < 200; ++c) {
    const Eigen::Vector3d dir = random_vec(rng, -1, 1).normalized();
    const double s = sd(rng), w = sv(rng);  // position goal + s dir, velocity w dir
    const State x = make_state(goal.head<3>() + s * dir, w * dir, random_quat(rng),
                               Eigen::Vector3d::Zero());
    EXPECT_NEAR(h(x), sc::min_distance_1d(s, w, 0.0, a_iso, a_iso), 1e-9 * (1.0 + std::fabs(s)));
  }
}

TEST(ScHeuristic3d, MinTimeEarlyOutKeepsTheValue) {
  // operator() skips the attitude bound when the translation bound dominates a cheap upper bound
  // on it; the result must equal max(translation, attitude) exactly, near and far from the goal.
  std::mt19937_64 rng(208);
  std::uniform_real_distribution<double> scale(-4.0, 2.0);
  int skipped = 0, computed = 0;
  for (int c = 0; c < 3000; ++c) {
    sc::SpacecraftParams p;
    if (c % 3 == 0) p.inertia_kgm2 = random_inertia(rng);
    const State goal = make_state(Eigen::Vector3d::Zero(), (c % 2) * random_vec(rng, -0.05, 0.05),
                                  random_quat(rng), (c % 2) * random_vec(rng, -0.01, 0.01));
    const double k = std::pow(10.0, scale(rng));
    const State x = make_state(k * random_vec(rng, -10, 10), random_vec(rng, -0.3, 0.3),
                               random_quat(rng), random_vec(rng, -0.05, 0.05));
    for (auto att : {sc::AttitudeBound::PerAxis, sc::AttitudeBound::Geodesic}) {
      const sc::MinTimeHeuristic h(p, goal, opts(c % 4 == 1, att));
      const double tr = h.translation_time_s(x), at = h.attitude_time_s(x);
      EXPECT_LE(at, h.attitude_upper_bound_s(x));
      EXPECT_EQ(h(x), std::fmax(tr, at));
      (tr >= h.attitude_upper_bound_s(x) ? skipped : computed)++;
    }
  }
  EXPECT_GT(skipped, 100);
  EXPECT_GT(computed, 100);
}
