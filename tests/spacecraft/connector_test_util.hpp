// Shared pieces of the connector tests (test_connector_any_goal.cpp, test_connector_hcw.cpp):
// random states and goals, the two test vehicles, the two tolerance grades, an independent
// flight of a proposal through SpacecraftModel, and a tally of outcomes.
#pragma once

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <Eigen/Core>

#include "sbmpo/params.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace ctu {

namespace sc = sbmpo::spacecraft;
using sc::Control;
using sc::Quat;
using sc::State;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

inline Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q[0] < 0.0 ? Quat(-q) : q;
}
//! Uniform in the ball of radius r.
inline Vec3 in_ball(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 v;
  do v = Vec3(u(rng), u(rng), u(rng));
  while (v.squaredNorm() > 1.0);
  return r * v;
}
//! Uniform direction.
inline Vec3 on_sphere(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

//! Table 2 of the paper: 100 kg cube, isotropic J, ±1 N, ±0.055 N m.
inline sc::SpacecraftParams paper_vehicle() { return sc::SpacecraftParams{}; }
//! An anisotropic vehicle: full inertia with products of inertia (principal axes off the body
//! axes), unequal thrust and torque boxes; its weak axis gives 0.004 m/s².
inline sc::SpacecraftParams anisotropic_vehicle() {
  sc::SpacecraftParams p;
  p.mass_kg = 150.0;
  p.inertia_kgm2 << 12.0, 1.5, -0.8, 1.5, 18.0, 0.6, -0.8, 0.6, 22.0;
  p.size_m << 1.2, 0.9, 1.5;
  p.max_thrust_N << 0.6, 1.0, 1.4;
  p.max_torque_Nm << 0.04, 0.06, 0.05;
  return p;
}

//! The standard tolerance of the brief: 1 m, 0.05 m/s, 5 deg, 0.5 deg/s.
inline sc::GoalRegion::Tolerance standard_tolerance() {
  sc::GoalRegion::Tolerance t;
  t.position_m = 1.0;
  t.velocity_mps = 0.05;
  t.attitude_rad = 5.0 * kDeg;
  t.angular_velocity_radps = 0.5 * kDeg;
  return t;
}
//! Docking grade: 0.1 m, 0.01 m/s, 1 deg, 0.01 deg/s.
inline sc::GoalRegion::Tolerance docking_tolerance() {
  sc::GoalRegion::Tolerance t;
  t.position_m = 0.1;
  t.velocity_mps = 0.01;
  t.attitude_rad = 1.0 * kDeg;
  t.angular_velocity_radps = 0.01 * kDeg;
  return t;
}

inline State make_state(const Vec3& r, const Vec3& v, const Quat& q, const Vec3& w) {
  State x;
  x << r, v, q, w;
  return x;
}

//! A proposal flown through an independent model (not the connector's own).
struct Flight {
  bool edges_valid = true;    //!< every propagate() accepted
  bool controls_ok = true;    //!< finite, inside the thrust and torque boxes, durations > 0
  State end = State::Zero();
  double duration_s = 0.0;
  double delta_v_mps = 0.0;
  double max_rate_radps = 0.0;
};

template <class Dynamics>
Flight fly(const sc::SpacecraftModel<sc::NoObstacles, Dynamics>& model, const State& start,
           const Control* u, const double* dt, int n) {
  Flight f;
  const sc::SpacecraftParams& p = model.params();
  State x = start;
  for (int i = 0; i < n; ++i) {
    const bool finite = u[i].allFinite() && std::isfinite(dt[i]) && dt[i] > 0.0;
    bool in_box = true;
    for (int j = 0; j < 3; ++j) {
      if (!(std::fabs(u[i][sc::kThrust + j]) <= p.max_thrust_N[j])) in_box = false;
      if (!(std::fabs(u[i][sc::kTorque + j]) <= p.max_torque_Nm[j])) in_box = false;
    }
    if (!finite || !in_box) f.controls_ok = false;
    State next;
    if (!model.propagate(x, u[i], dt[i], next)) {
      f.edges_valid = false;
      break;
    }
    f.duration_s += dt[i];
    f.delta_v_mps += u[i].head<3>().norm() * dt[i] / p.mass_kg;
    x = next;
    f.max_rate_radps = std::fmax(f.max_rate_radps, x.segment<3>(sc::kOmega).norm());
  }
  f.end = x;
  return f;
}

//! Outcome counts of one group of trials at the two tolerance grades.
struct Tally {
  std::string name;
  int trials = 0;
  int proposals = 0;
  int landed_standard = 0, landed_docking = 0;
  int bad_controls = 0, bad_edges = 0;
  std::map<std::string, int> declines;   //!< by ConnectStatus name
  std::map<std::string, int> transfers;  //!< by TransferKind
  sc::GoalErrors worst{};                //!< over the proposals
  double sum_duration_s = 0.0, sum_delta_v_mps = 0.0;

  double rate_standard() const { return trials ? double(landed_standard) / trials : 0.0; }
  double rate_docking() const { return trials ? double(landed_docking) / trials : 0.0; }

  template <class Dynamics>
  void record(const sc::RendezvousConnector<Dynamics>& c, int n, const Flight* f,
              const sc::GoalRegion& goal) {
    ++trials;
    const sc::ConnectReport& r = c.last_report();
    if (n <= 0) {
      ++declines[sc::to_string(r.status)];
      return;
    }
    ++proposals;
    static const char* kinds[] = {"none", "body_axis_bang_bang", "curved_bang_bang", "straight_line",
                                  "finite_burn_two_impulse", "minimum_energy", "aligned_burns"};
    static_assert(sizeof(kinds) / sizeof(kinds[0]) == static_cast<std::size_t>(sc::TransferKind::AlignedBurns) + 1,
                  "one name per TransferKind");
    ++transfers[kinds[static_cast<int>(r.transfer)]];
    if (!f->controls_ok) ++bad_controls;
    if (!f->edges_valid) ++bad_edges;
    sc::GoalRegion g = goal;
    const sc::GoalErrors e = g.errors(f->end);
    worst.position_m = std::fmax(worst.position_m, e.position_m);
    worst.velocity_mps = std::fmax(worst.velocity_mps, e.velocity_mps);
    worst.attitude_rad = std::fmax(worst.attitude_rad, e.attitude_rad);
    worst.angular_velocity_radps = std::fmax(worst.angular_velocity_radps, e.angular_velocity_radps);
    sum_duration_s += f->duration_s;
    sum_delta_v_mps += f->delta_v_mps;
    if (!f->edges_valid || !f->controls_ok) return;
    g.tolerance = standard_tolerance();
    if (g.contains(f->end)) ++landed_standard;
    g.tolerance = docking_tolerance();
    if (g.contains(f->end)) ++landed_docking;
  }

  void print() const {
    std::printf("  %-34s %5d trials: standard %6.2f %%  docking %6.2f %%  mean %6.0f s  %5.2f m/s"
                "  worst %.1e m %.1e m/s %.1e deg %.1e deg/s",
                name.c_str(), trials, 100.0 * rate_standard(), 100.0 * rate_docking(),
                proposals ? sum_duration_s / proposals : 0.0,
                proposals ? sum_delta_v_mps / proposals : 0.0, worst.position_m,
                worst.velocity_mps, worst.attitude_rad / kDeg, worst.angular_velocity_radps / kDeg);
    for (const auto& kv : declines) std::printf("  [declined %s: %d]", kv.first.c_str(), kv.second);
    std::printf("\n   transfers:");
    for (const auto& kv : transfers) std::printf(" %s %d", kv.first.c_str(), kv.second);
    std::printf("\n");
  }
};

}  // namespace ctu
