// The analytic connector under Hill-Clohessy-Wiltshire dynamics at 400 km
// (RendezvousConnector<Hcw>): seeded random starts at 100 m and 1 km and on the V-bar and the
// R-bar, both vehicles, every objective, each proposal flown through an independent
// SpacecraftModel<NoObstacles, Hcw> and checked at the standard and the docking tolerance; what
// the free-space connector misses in orbit; the holding torque during the translation; the
// min-fuel transfer against the impulsive two-impulse optimum; the facade planning in orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "connector_test_util.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"

using namespace ctu;
using sbmpo::kMaxConnectSegments;

namespace {

const sc::Hcw kOrbit(sc::mean_motion_for_altitude_radps(400.0));
using HcwConnector = sc::RendezvousConnector<sc::Hcw>;
using HcwModel = sc::SpacecraftModel<sc::NoObstacles, sc::Hcw>;
using FreeModel = sc::SpacecraftModel<sc::NoObstacles, sc::FreeSpace>;

Control g_u[kMaxConnectSegments];
double g_dt[kMaxConnectSegments];

enum class Geometry { Random100m, Random1km, VBar, RBar };
const char* name(Geometry g) {
  switch (g) {
    case Geometry::Random100m: return "100 m";
    case Geometry::Random1km: return "1 km";
    case Geometry::VBar: return "V-bar";
    case Geometry::RBar: return "R-bar";
  }
  return "?";
}
const char* name(sc::Objective o) {
  switch (o) {
    case sc::Objective::MinTime: return "min_time";
    case sc::Objective::MinDistance: return "min_distance";
    case sc::Objective::MinFuel: return "min_fuel";
    case sc::Objective::MinPropellant: return "min_propellant";
  }
  return "?";
}

//! A start: at 100 m or 1 km in a random direction, or on the V-bar (±y) / R-bar (±x) at 100 m
//! to 1 km with a lateral offset up to 5 % of the range; speeds up to 0.5 m/s, rates up to
//! 3 deg/s, any attitude. The goal: a port within 5 m of the target, moving up to 0.1 m/s,
//! turning up to 1 deg/s, any attitude.
void random_case(std::mt19937_64& rng, Geometry g, int k, State& start, sc::GoalRegion& goal) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Vec3 r;
  switch (g) {
    case Geometry::Random100m: r = 100.0 * on_sphere(rng); break;
    case Geometry::Random1km: r = 1000.0 * on_sphere(rng); break;
    case Geometry::VBar:
    case Geometry::RBar: {
      const double range = 100.0 + 900.0 * u01(rng);
      r = in_ball(rng, 0.05 * range);
      r[g == Geometry::VBar ? 1 : 0] += (k % 2 ? 1.0 : -1.0) * range;
      break;
    }
  }
  start = make_state(r, in_ball(rng, 0.5), random_quat(rng), in_ball(rng, 3.0 * kDeg));
  goal = sc::GoalRegion{};
  goal.position_m = in_ball(rng, 5.0);
  goal.velocity_mps = in_ball(rng, 0.1);
  goal.attitude = random_quat(rng);
  goal.angular_velocity_radps = in_ball(rng, 1.0 * kDeg);
  goal.tolerance = docking_tolerance();
}

}  // namespace

// Success rates asserted (segment_s 5 s, the facade's step, capacity 512; measured on these
// seeds and printed): >= 99 % per vehicle over all geometries and objectives at both grades,
// and >= 97 % for each (vehicle, geometry, objective). The declines measured are all
// no_feasible_transfer for the anisotropic vehicle far out (its weak axis gives 0.004 m/s²:
// with 0.5 m/s of drift at up to 1 km no translation fits 512 x 5 s); every decline must be
// for lack of segments or of a feasible transfer.
TEST(ConnectorHcw, RandomStartsReachTheGoalAtStandardAndDockingGrade) {
  constexpr int kCases = 100;  // per vehicle, geometry and objective
  std::printf("HCW at 400 km (n = %.4e rad/s), %d cases per vehicle, geometry and objective "
              "(segment_s 5 s, capacity %d):\n",
              kOrbit.mean_motion_radps, kCases, kMaxConnectSegments);
  const struct {
    const char* name;
    sc::SpacecraftParams params;
  } vehicles[] = {{"paper", paper_vehicle()}, {"anisotropic", anisotropic_vehicle()}};
  std::uint64_t seed = 200;
  for (const auto& v : vehicles) {
    const HcwModel model(v.params, sc::NoObstacles{}, sc::ModelOptions{}, kOrbit);
    int trials = 0, standard = 0, docking = 0;
    for (Geometry g : {Geometry::Random100m, Geometry::Random1km, Geometry::VBar, Geometry::RBar}) {
      for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
        std::mt19937_64 rng(++seed);
        Tally t;
        t.name = std::string(v.name) + " " + name(g) + " " + name(o);
        sc::ConnectorOptions co;
        co.objective = o;
        co.segment_s = 5.0;
        co.verify_goal = false;  // flown here at both grades
        HcwConnector c(v.params, sc::GoalRegion{}, co, sc::ModelOptions{}, kOrbit);
        for (int k = 0; k < kCases; ++k) {
          State start;
          sc::GoalRegion goal;
          random_case(rng, g, k, start, goal);
          c.set_goal(goal);
          const int n = c(start, g_u, g_dt, kMaxConnectSegments);
          ASSERT_LE(n, kMaxConnectSegments);
          Flight f;
          if (n > 0) f = fly(model, start, g_u, g_dt, n);
          t.record(c, n, n > 0 ? &f : nullptr, goal);
          if (n <= 0) {
            const sc::ConnectStatus s = c.last_report().status;
            EXPECT_TRUE(s == sc::ConnectStatus::ExceedsCapacity || s == sc::ConnectStatus::NoFeasibleTransfer)
                << t.name << " case " << k << ": " << sc::to_string(s);
          }
        }
        t.print();
        EXPECT_EQ(t.bad_controls, 0) << t.name;
        EXPECT_EQ(t.bad_edges, 0) << t.name;
        EXPECT_GE(t.rate_standard(), 0.97) << t.name;
        EXPECT_GE(t.rate_docking(), 0.97) << t.name;
        trials += t.trials;
        standard += t.landed_standard;
        docking += t.landed_docking;
      }
    }
    std::printf("  %s overall: standard %.2f %%, docking %.2f %% of %d\n", v.name,
                100.0 * standard / trials, 100.0 * docking / trials, trials);
    EXPECT_GE(standard, 0.99 * trials) << v.name;
    EXPECT_GE(docking, 0.99 * trials) << v.name;
  }
}

// The issue: a connection made without the CW terms misses in orbit. The free-space
// connector's proposal from the paper's start (and from 1 km on the V-bar) flown through the
// HCW model ends metres to tens of metres off; the HCW connector's lands at docking grade.
TEST(ConnectorHcw, FreeSpaceConnectionMissesInOrbitTheHcwOneLands) {
  const HcwModel orbit(paper_vehicle(), sc::NoObstacles{}, sc::ModelOptions{}, kOrbit);
  sc::GoalRegion goal;
  goal.tolerance = docking_tolerance();
  const State starts[] = {sc::paper_start_state(),
                          make_state(Vec3(0, 1000, 0), Vec3::Zero(), sc::quat_identity(), Vec3::Zero())};
  const char* names[] = {"paper start (174 m)", "1 km V-bar"};
  for (int s = 0; s < 2; ++s) {
    for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance}) {
      sc::ConnectorOptions co;
      co.objective = o;
      co.segment_s = 5.0;
      sc::RendezvousConnector<> free(paper_vehicle(), goal, co, sc::ModelOptions{});
      const int nf = free(starts[s], g_u, g_dt, kMaxConnectSegments);
      ASSERT_GT(nf, 0);
      const Flight ff = fly(orbit, starts[s], g_u, g_dt, nf);
      const sc::GoalErrors ef = goal.errors(ff.end);
      HcwConnector hcw(paper_vehicle(), goal, co, sc::ModelOptions{}, kOrbit);
      const int nh = hcw(starts[s], g_u, g_dt, kMaxConnectSegments);
      ASSERT_GT(nh, 0) << sc::to_string(hcw.last_report().status);
      const Flight fh = fly(orbit, starts[s], g_u, g_dt, nh);
      const sc::GoalErrors eh = goal.errors(fh.end);
      std::printf("%s, %s: free-space connection flown in orbit misses by %.2f m, %.4f m/s (%.0f s); "
                  "HCW connection %.1e m, %.1e m/s (%.0f s)\n",
                  names[s], name(o), ef.position_m, ef.velocity_mps, ff.duration_s, eh.position_m,
                  eh.velocity_mps, fh.duration_s);
      EXPECT_GT(ef.position_m, s == 0 ? 5.0 : 50.0);
      EXPECT_TRUE(goal.contains(fh.end));
    }
  }
}

// Under HCW an anisotropic body at rest in the rotating frame needs the torque ω_I × J ω_I,
// ω_I = R(q)ᵀ c. During the connector's translation the body rate stays at zero, the attitude
// stays put, and the torque applied is that holding torque.
TEST(ConnectorHcw, TranslationHoldsTheAttitudeWithTheHoldingTorque) {
  const sc::SpacecraftParams p = anisotropic_vehicle();
  const HcwModel model(p, sc::NoObstacles{}, sc::ModelOptions{}, kOrbit);
  std::mt19937_64 rng(21);
  for (int k = 0; k < 10; ++k) {
    sc::GoalRegion goal;
    goal.attitude = random_quat(rng);
    goal.tolerance = docking_tolerance();
    const State start = make_state(Vec3(0, 300 + 50 * k, 0), Vec3::Zero(), random_quat(rng), Vec3::Zero());
    sc::ConnectorOptions co;
    co.segment_s = 5.0;
    HcwConnector c(p, goal, co, sc::ModelOptions{}, kOrbit);
    const int n = c(start, g_u, g_dt, kMaxConnectSegments);
    ASSERT_GT(n, 0);
    const double t_translate = c.last_report().duration_s - c.last_report().translation_s;
    State x = start;
    double t = 0.0, worst_rate = 0.0, worst_angle = 0.0, worst_torque = 0.0;
    Quat q_hold = Quat::Zero();
    int held = 0;
    for (int i = 0; i < n; ++i) {
      if (t >= t_translate - 1e-9) {
        if (held == 0) q_hold = x.segment<4>(sc::kQuat);
        const Vec3 wI = sc::rotation_matrix(x.segment<4>(sc::kQuat)).transpose() * kOrbit.frame_rate_T_radps();
        const Vec3 hold = wI.cross(p.inertia_kgm2 * wI);
        worst_torque = std::fmax(worst_torque, (g_u[i].tail<3>() - hold).norm());
        ++held;
      }
      x = model.step(x, g_u[i], g_dt[i]);
      t += g_dt[i];
      if (held > 0) {
        worst_rate = std::fmax(worst_rate, x.segment<3>(sc::kOmega).norm());
        worst_angle = std::fmax(worst_angle, sc::attitude_angle_rad(x.segment<4>(sc::kQuat), q_hold));
      }
    }
    ASSERT_GT(held, 10);
    EXPECT_LT(worst_rate, 1e-12);
    EXPECT_LT(worst_angle, 1e-9);
    EXPECT_LT(worst_torque, 1e-10);  // the holding torque is ~1e-5 N m
    EXPECT_TRUE(goal.contains(x));
  }
}

// Min-fuel in orbit: the connector's Δv (finite burns, duration chosen for Δv + 1e-4 T)
// against the impulsive two-impulse transfer of the same duration and against the best
// impulsive one over its scan, and against the min-time connection. Rest-to-rest transfers
// from the V-bar and R-bar; the body already at the goal attitude, so only the translation
// counts.
TEST(ConnectorHcw, MinFuelAgainstTheImpulsiveTwoImpulse) {
  std::printf("min-fuel under HCW, rest to rest, body at the goal attitude:\n");
  double worst_ratio = 0.0;
  for (const Vec3& r0 : {Vec3(0, 200, 0), Vec3(0, -1000, 0), Vec3(300, 0, 0), Vec3(-800, 0, 50)}) {
    sc::GoalRegion goal;
    goal.tolerance = docking_tolerance();
    const State start = make_state(r0, Vec3::Zero(), sc::quat_identity(), Vec3::Zero());
    sc::ConnectorOptions co;
    co.segment_s = 5.0;
    co.objective = sc::Objective::MinFuel;
    HcwConnector fuel(paper_vehicle(), goal, co, sc::ModelOptions{}, kOrbit);
    ASSERT_GT(fuel(start, g_u, g_dt, kMaxConnectSegments), 0) << sc::to_string(fuel.last_report().status);
    const sc::ConnectReport rf = fuel.last_report();
    co.objective = sc::Objective::MinTime;
    HcwConnector timed(paper_vehicle(), goal, co, sc::ModelOptions{}, kOrbit);
    ASSERT_GT(timed(start, g_u, g_dt, kMaxConnectSegments), 0);
    const sc::ConnectReport rt = timed.last_report();
    const sc::cw::TwoImpulse same =
        sc::cw::two_impulse(kOrbit, r0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), rf.duration_s);
    double best = 1e9, best_T = 0.0;
    for (double T = 100.0; T <= 3.0 * 5554.0; T += 10.0) {  // up to three orbits
      const sc::cw::TwoImpulse ti = sc::cw::two_impulse(kOrbit, r0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), T);
      if (ti.status == sc::cw::TransferStatus::Ok && ti.total_mps + 1e-4 * T < best) {
        best = ti.total_mps + 1e-4 * T;
        best_T = T;
      }
    }
    const double ratio = rf.delta_v_mps / same.total_mps;
    worst_ratio = std::fmax(worst_ratio, ratio);
    std::printf("  r0 (%5.0f %5.0f %4.0f) m: min-fuel %.4f m/s in %4.0f s (%s); impulsive, same T: "
                "%.4f m/s (x%.3f); best impulsive Δv + 1e-4 T: %.4f at %4.0f s; min-time %.4f m/s "
                "in %4.0f s\n",
                r0[0], r0[1], r0[2], rf.delta_v_mps, rf.duration_s,
                rf.transfer == sc::TransferKind::AlignedBurns ? "aligned burns" : "other",
                same.total_mps, ratio, best, best_T, rt.delta_v_mps, rt.duration_s);
    EXPECT_EQ(rf.transfer, sc::TransferKind::AlignedBurns);  // the rotating-frame min-fuel transfer
    EXPECT_LT(rf.delta_v_mps, rt.delta_v_mps);
    EXPECT_LT(ratio, 1.25);  // finite burns cost a little more than impulses
    EXPECT_LT(rf.delta_v_mps + 1e-4 * rf.duration_s, 1.25 * best);
  }
  std::printf("  worst finite-burn / impulsive ratio %.3f\n", worst_ratio);
}

// The facade in orbit (RendezvousPlanner<NoObstacles, Hcw>, with the two facade lines that
// construct the connector with the planner's dynamics): a 200 m V-bar approach to a port at
// yaw 90 deg, pitch 30 deg turning at 0.5 deg/s is solved by the connection, and the plan
// replayed through an independent HCW model ends in the goal.
TEST(ConnectorHcw, FacadePlansInOrbitThroughTheConnection) {
  sc::RendezvousPlanner<sc::NoObstacles, sc::Hcw> planner;
  sc::GoalRegion goal;
  goal.attitude = sc::quat_from_euler_zyx_rad(90 * kDeg, 30 * kDeg, 0.0);
  goal.angular_velocity_radps = Vec3(0, 0, 0.5 * kDeg);
  goal.tolerance = standard_tolerance();
  sc::RendezvousSettings s;
  s.time_budget_s = 0.0;
  s.max_iterations = 2000;
  ASSERT_EQ(planner.configure(paper_vehicle(), goal, sc::NoObstacles{}, s, kOrbit), sbmpo::Status::Ok);
  const State start = make_state(Vec3(5, 200, -3), Vec3(0, -0.05, 0), sc::quat_identity(), Vec3::Zero());
  const auto& r = planner.plan(start);
  ASSERT_TRUE(r.solved()) << sbmpo::to_string(r.status);
  EXPECT_GT(r.connected_segments, 0);
  const HcwModel model(paper_vehicle(), sc::NoObstacles{}, s.model, kOrbit);
  State x = r.states.front();
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    State next;
    ASSERT_TRUE(model.propagate(x, r.controls[i], r.times_s[i + 1] - r.times_s[i], next));
    x = next;
  }
  EXPECT_TRUE(goal.contains(x));
  std::printf("facade under HCW: solved in %lld iterations, %.0f s, %d connected segments of %zu\n",
              static_cast<long long>(r.iterations), r.times_s.back(), r.connected_segments, r.controls.size());
}
