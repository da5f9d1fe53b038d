// Minimum-fuel planning under HCW against the two-impulse Clohessy-Wiltshire transfer of the
// same duration (issue 11 §4): coplanar and out-of-plane starts at 100 m, 1 km and 5 km, on
// V-bar (along-track) and R-bar (radial), to the target at rest.
//
// The planner is sbmpo::Planner instantiated directly on SpacecraftModel<NoObstacles, Hcw> with
// BasicMinFuelHeuristic<Hcw, L2> and DeltaVL2Cost (L2 delta-v of the thrust). Its samples are
// thrust-only (torque 0: for the L2 fuel objective the attitude is irrelevant, and the Table 2
// cube at rest in T stays at rest). Without a connection a sampled search cannot cross a 5 km,
// hour-long transfer to a 1 m / 5 cm/s goal, so the bench supplies a fuel connector:
// CwFiniteBurnConnector, below, from any vertex takes the two-impulse transfers of a grid of
// durations (0.1 to 1.9 orbits) and turns each into two finite burns at full thrust (the first
// starting now, the second ending at arrival) whose accelerations are solved exactly from the CW
// forced response (cw.hpp), so that the proposal lands under the linear model; it proposes the
// cheapest, the planner integrates it through the real model and keeps the cheapest connection
// within its patience.
//
// Output: a Markdown table of plan delta-v, the impulsive two-impulse delta-v for the plan's
// own duration from the start, and their ratio (target <= 1.2, goal <= 1.05). The plan pays for
// finite burns (0.01 m/s² per axis) and for whatever its sampled prefix spends.
//
//   fuel_transfers [--altitude-km 400] [--seed 1] [--patience 300]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <Eigen/Dense>

#include "sbmpo/planner.hpp"
#include "sbmpo/samplers.hpp"
#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/costs.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sc = sbmpo::spacecraft;
namespace cw = sbmpo::spacecraft::cw;
using sc::Control;
using sc::State;
using sc::TranslationState;

namespace {

constexpr double kPi = 3.14159265358979323846;

//! Two burns of constant target-frame acceleration: a1 over [0, t1], a2 over [T - t2, T].
struct FiniteBurns {
  bool ok = false;
  Eigen::Vector3d a1 = Eigen::Vector3d::Zero(), a2 = Eigen::Vector3d::Zero();
  double t1 = 0.0, t2 = 0.0, T = 0.0;
  double delta_v_mps = 0.0;  // |a1| t1 + |a2| t2
};

//! Largest |a| along unit direction d (T frame) that the thrust box allows at attitude q.
double accel_limit(const sc::SpacecraftParams& p, const sc::Quat& q, const Eigen::Vector3d& d,
                   double authority) {
  const Eigen::Vector3d b = sc::rotation_matrix(q).transpose() * d;
  double s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    if (b[i] != 0.0) s = std::min(s, p.max_thrust_N[i] / std::fabs(b[i]));
  return authority * s / p.mass_kg;
}

//! Finite-burn version of the two-impulse transfer of duration T from x0 to xf: burn durations
//! start from |dv_i| / a_max and are rescaled until both burns fly at full thrust; for given
//! durations the two accelerations solve x(T) = Φ(T) x0 + Φ(T − t1) Γ(t1) a1 + Γ(t2) a2 = xf
//! exactly (6 equations, 6 unknowns).
FiniteBurns finite_burns(const sc::Hcw& hcw, const sc::SpacecraftParams& p, const sc::Quat& q,
                         const TranslationState& x0, const TranslationState& xf, double T) {
  FiniteBurns out;
  const cw::TwoImpulse ti = cw::two_impulse(hcw, x0.head<3>(), x0.tail<3>(), xf.head<3>(), xf.tail<3>(), T);
  // Near a singular duration the burns are huge and the solve ill-conditioned: skip those.
  if (ti.status != cw::TransferStatus::Ok || ti.rcond < 1e-3) return out;
  const double auth = 0.999;
  auto lim = [&](const Eigen::Vector3d& dv) {
    return dv.norm() > 0.0 ? accel_limit(p, q, dv.normalized(), auth) : 1.0;
  };
  double t1 = std::max(1e-3, ti.dv1_mps.norm() / lim(ti.dv1_mps));
  double t2 = std::max(1e-3, ti.dv2_mps.norm() / lim(ti.dv2_mps));
  const TranslationState miss = xf - hcw.transition(T) * x0;
  for (int it = 0; it < 60; ++it) {
    if (t1 + t2 >= T) break;
    Eigen::Matrix<double, 6, 6> m;
    m.leftCols<3>() = hcw.transition(T - t1) * cw::forcing_matrix(hcw, t1);
    m.rightCols<3>() = cw::forcing_matrix(hcw, t2);
    const Eigen::Matrix<double, 6, 1> sol = m.fullPivLu().solve(miss);
    const Eigen::Vector3d a1 = sol.head<3>(), a2 = sol.tail<3>();
    const double l1 = lim(a1), l2 = lim(a2);
    const double r1 = a1.norm() / l1, r2 = a2.norm() / l2;  // > 1: over the box
    const double landing = (m * sol - miss).norm() / (1.0 + x0.norm());
    if (landing > 1e-9) break;
    if (r1 <= 1.0 + 1e-12 && r2 <= 1.0 + 1e-12 && std::fabs(r1 - 1.0) < 1e-6 &&
        std::fabs(r2 - 1.0) < 1e-6) {
      out = FiniteBurns{true, a1, a2, t1, t2, T, a1.norm() * t1 + a2.norm() * t2};
      return out;
    }
    // Inside the box but not yet at full thrust: a valid (if longer-burning) transfer.
    if (r1 <= 1.0 + 1e-12 && r2 <= 1.0 + 1e-12) out = FiniteBurns{true, a1, a2, t1, t2, T, a1.norm() * t1 + a2.norm() * t2};
    // Full thrust keeps the burns short (closest to impulses): rescale each duration by its
    // acceleration ratio, damped.
    t1 *= std::pow(std::max(r1, 1e-6), 0.7);
    t2 *= std::pow(std::max(r2, 1e-6), 0.7);
  }
  return out;
}

//! The Connector (concepts.hpp): finite-burn two-impulse transfers to the goal at rest.
class CwFiniteBurnConnector {
 public:
  CwFiniteBurnConnector() = default;
  CwFiniteBurnConnector(const sc::Hcw& hcw, const sc::SpacecraftParams& p, const State& goal)
      : hcw_(hcw), p_(p), goal_(goal) {}

  int operator()(const State& from, Control* u, double* dt, int capacity) noexcept {
    if (!from.segment<3>(sc::kOmega).isZero(1e-12)) return 0;  // attitude must be held
    TranslationState x0 = from.head<6>(), xf = goal_.head<6>();
    const double period = 2.0 * kPi / hcw_.mean_motion_radps;
    // Every duration of the grid (0.1 to 1.9 orbits in steps of 0.05) whose two-impulse
    // transfer is regular gets the finite-burn solve; the cheapest landing one is proposed.
    FiniteBurns chosen;
    for (int k = 2; k <= 38; ++k) {
      const FiniteBurns fb = finite_burns(hcw_, p_, from.segment<4>(sc::kQuat), x0, xf, 0.05 * k * period);
      if (fb.ok && (!chosen.ok || fb.delta_v_mps < chosen.delta_v_mps)) chosen = fb;
    }
    if (!chosen.ok) return 0;
    const Eigen::Matrix3d rt = sc::rotation_matrix(from.segment<4>(sc::kQuat)).transpose();
    int n = 0;
    auto emit = [&](const Eigen::Vector3d& a_T, double T) {
      if (!(T > 0.0)) return true;
      const int pieces = std::max(1, static_cast<int>(std::ceil(T / 60.0)));
      if (n + pieces > capacity) return false;
      Control c = Control::Zero();
      c.head<3>() = p_.mass_kg * (rt * a_T);
      for (int i = 0; i < pieces; ++i) {
        u[n] = c;
        dt[n] = T / pieces;
        ++n;
      }
      return true;
    };
    if (!emit(chosen.a1, chosen.t1)) return 0;
    if (!emit(Eigen::Vector3d::Zero(), chosen.T - chosen.t1 - chosen.t2)) return 0;
    if (!emit(chosen.a2, chosen.t2)) return 0;
    return n;
  }

 private:
  sc::Hcw hcw_;
  sc::SpacecraftParams p_;
  State goal_ = State::Zero();
};

using Model = sc::SpacecraftModel<sc::NoObstacles, sc::Hcw>;
using Heuristic = sc::BasicMinFuelHeuristic<sc::Hcw, sc::DeltaVNorm::L2>;
using Sampler = sbmpo::UniformBoxSampler<Control>;
using PlannerT = sbmpo::Planner<State, Control, Model, Heuristic, sc::GoalRegion, sc::DeltaVL2Cost,
                                Sampler, CwFiniteBurnConnector>;

struct Case {
  const char* name;
  Eigen::Vector3d r0_m;
};

}  // namespace

int main(int argc, char** argv) {
  double altitude_km = 400.0;
  std::uint64_t seed = 1;
  int patience = 300;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--altitude-km")) altitude_km = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--patience")) patience = std::atoi(argv[i + 1]);
  }
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(altitude_km);
  const sc::SpacecraftParams craft;  // Table 2: 100 kg, ±1 N per axis
  sc::GoalRegion goal;               // the target origin, at rest
  goal.tolerance.position_m = 1.0;
  goal.tolerance.velocity_mps = 0.05;
  goal.tolerance.attitude_rad = kPi;         // any attitude: fuel only
  goal.tolerance.angular_velocity_radps = 1.0;
  const State g = goal.state();

  Control lo = Control::Zero(), hi = Control::Zero();
  lo.head<3>() = -craft.max_thrust_N;
  hi.head<3>() = craft.max_thrust_N;

  const Case cases[] = {
      {"V-bar 100 m, coplanar", {0, -100, 0}},        {"V-bar 100 m, out-of-plane", {0, -100, 30}},
      {"V-bar 1 km, coplanar", {0, -1000, 0}},        {"V-bar 1 km, out-of-plane", {0, -1000, 300}},
      {"V-bar 5 km, coplanar", {0, -5000, 0}},        {"V-bar 5 km, out-of-plane", {0, -5000, 1500}},
      {"R-bar 100 m, coplanar", {-100, 0, 0}},        {"R-bar 100 m, out-of-plane", {-100, 0, 30}},
      {"R-bar 1 km, coplanar", {-1000, 0, 0}},        {"R-bar 1 km, out-of-plane", {-1000, 0, 300}},
      {"R-bar 5 km, coplanar", {-5000, 0, 0}},        {"R-bar 5 km, out-of-plane", {-5000, 0, 1500}},
  };

  std::printf("Minimum-fuel plans under HCW (%.0f km, n = %.4e rad/s, period %.0f s), Table 2 "
              "vehicle, seed %llu, improve_iterations %d\n\n",
              altitude_km, hcw.mean_motion_radps, 2 * kPi / hcw.mean_motion_radps,
              static_cast<unsigned long long>(seed), patience);
  std::printf("| case | status | plan duration (s) | plan Δv (m/s) | two-impulse Δv, same duration (m/s) | "
              "ratio | best two-impulse Δv, 0.1-1.9 orbits (m/s) | ratio to best | sampled edges | "
              "planning time (s) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Case& c : cases) {
    sbmpo::Params prm;
    prm.step_s = 20.0;
    prm.samples_per_expansion = 16;
    prm.seed = seed;
    prm.max_iterations = 5000;
    prm.max_nodes = 100000;
    prm.connect_every = 1;
    prm.improve_iterations = patience;
    prm.restart_on_improvement = false;
    prm.goal_check_on_generation = true;
    const double cell = std::max(2.0, 0.01 * c.r0_m.norm());
    for (int i = 0; i < 3; ++i) {
      prm.grid(i, sc::kPos + i, cell);
      prm.grid(3 + i, sc::kVel + i, 0.02);
    }
    State start = State::Zero();
    start.head<3>() = c.r0_m;
    start[sc::kQuat] = 1.0;
    PlannerT planner(Model(craft, sc::NoObstacles{}, sc::ModelOptions{}, hcw), Heuristic(g, hcw),
                     sc::DeltaVL2Cost(craft.mass_kg), Sampler(lo, hi), prm,
                     CwFiniteBurnConnector(hcw, craft, g));
    const auto& r = planner.plan(start, goal);
    double dv = 0.0;
    for (std::size_t i = 0; i < r.controls.size(); ++i)
      dv += r.controls[i].head<3>().norm() * (r.times_s[i + 1] - r.times_s[i]) / craft.mass_kg;
    const double T = r.times_s.empty() ? 0.0 : r.times_s.back();
    const cw::TwoImpulse ti = cw::two_impulse(hcw, c.r0_m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                              Eigen::Vector3d::Zero(), T);
    const int sampled = static_cast<int>(r.controls.size()) - r.connected_segments;
    // The cheapest two-impulse transfer over the same duration grid (finer: 0.01 orbit).
    double best = std::numeric_limits<double>::infinity(), best_T = 0.0;
    const double period = 2.0 * kPi / hcw.mean_motion_radps;
    for (int k = 10; k <= 190; ++k) {
      const cw::TwoImpulse b = cw::two_impulse(hcw, c.r0_m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero(), 0.01 * k * period);
      if (b.status == cw::TransferStatus::Ok && b.total_mps < best) {
        best = b.total_mps;
        best_T = 0.01 * k * period;
      }
    }
    if (r.solved() && ti.status == cw::TransferStatus::Ok)
      std::printf("| %s | %s | %.0f | %.4f | %.4f | %.3f | %.4f (T = %.0f s) | %.3f | %d | %.3f |\n", c.name,
                  sbmpo::to_string(r.status), T, dv, ti.total_mps, dv / ti.total_mps, best, best_T, dv / best,
                  sampled, r.planning_time_s);
    else
      std::printf("| %s | %s | %.0f | %.4f | %s | - | %.4f | - | %d | %.3f |\n", c.name, sbmpo::to_string(r.status),
                  T, dv, sbmpo::spacecraft::cw::to_string(ti.status), best, sampled, r.planning_time_s);
  }
  return 0;
}
