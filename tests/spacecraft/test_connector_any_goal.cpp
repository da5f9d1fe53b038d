// The analytic connector (guidance/connector.hpp) in free space: seeded random (start, goal)
// pairs over the whole envelope (any attitudes, drifting and tumbling starts, moving and
// rotating goals, the paper's vehicle and an anisotropic one), each proposal flown through an
// independent SpacecraftModel and checked at the standard and the docking tolerance; the issue
// tracker's cases; the exact time-optimal and straight-line cases; hostile inputs; capacity;
// determinism; no allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "connector_test_util.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"

// ---- allocation counter (this executable only) ---------------------------------------------------
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace ctu;
using sbmpo::kMaxConnectSegments;

namespace {

using Connector = sc::RendezvousConnector<>;  // FreeSpace
using Model = sc::SpacecraftModel<sc::NoObstacles, sc::FreeSpace>;

// Buffers the size the planner passes (static: 512 controls are 24 kB).
Control g_u[kMaxConnectSegments];
double g_dt[kMaxConnectSegments];

struct Pair {
  State start;
  sc::GoalRegion goal;
};

//! The envelope of the brief: start and goal positions within 300 m of the target, start speeds
//! up to 0.5 m/s, start rates up to 3 deg/s, goal velocities up to 0.1 m/s, goal rates up to
//! 1 deg/s, attitudes uniform on SO(3).
Pair random_pair(std::mt19937_64& rng) {
  Pair c;
  c.start = make_state(in_ball(rng, 300.0), in_ball(rng, 0.5), random_quat(rng), in_ball(rng, 3.0 * kDeg));
  c.goal.position_m = in_ball(rng, 300.0);
  c.goal.velocity_mps = in_ball(rng, 0.1);
  c.goal.attitude = random_quat(rng);
  c.goal.angular_velocity_radps = in_ball(rng, 1.0 * kDeg);
  c.goal.tolerance = docking_tolerance();
  return c;
}

const char* objective_name(sc::Objective o) {
  switch (o) {
    case sc::Objective::MinTime: return "min_time";
    case sc::Objective::MinDistance: return "min_distance";
    case sc::Objective::MinFuel: return "min_fuel";
    case sc::Objective::MinPropellant: return "min_propellant";
  }
  return "?";
}

sc::ConnectorOptions options(sc::Objective o) {
  sc::ConnectorOptions co;
  co.objective = o;
  co.verify_goal = false;  // the test flies every proposal itself, at both tolerance grades
  return co;
}

}  // namespace

// Success rates asserted (measured on this seed: 100 % at both grades for every vehicle and
// objective, 6000 pairs): >= 99.5 % at the standard tolerance and >= 99 % at docking grade per
// vehicle and objective; every decline must be for lack of segments or of a feasible transfer
// (the pairs are inside the envelope: no input is invalid, no rate is out of reach); every
// proposal stays inside the boxes and every edge is valid.
TEST(ConnectorAnyGoal, FreeSpaceRandomPairsReachTheGoalAtStandardAndDockingGrade) {
  constexpr int kPairs = 1000;  // per vehicle and objective
  std::printf("free space, %d random pairs per vehicle and objective (segment_s 2 s, capacity %d):\n",
              kPairs, kMaxConnectSegments);
  const struct {
    const char* name;
    sc::SpacecraftParams params;
  } vehicles[] = {{"paper", paper_vehicle()}, {"anisotropic", anisotropic_vehicle()}};
  std::uint64_t seed = 100;
  for (const auto& v : vehicles) {
    const Model model(v.params, sc::NoObstacles{}, sc::ModelOptions{});
    for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
      std::mt19937_64 rng(++seed);
      Tally t;
      t.name = std::string(v.name) + " " + objective_name(o);
      Connector c(v.params, sc::GoalRegion{}, options(o), sc::ModelOptions{});
      for (int k = 0; k < kPairs; ++k) {
        const Pair p = random_pair(rng);
        c.set_goal(p.goal);
        const int n = c(p.start, g_u, g_dt, kMaxConnectSegments);
        ASSERT_LE(n, kMaxConnectSegments);
        Flight f;
        if (n > 0) f = fly(model, p.start, g_u, g_dt, n);
        t.record(c, n, n > 0 ? &f : nullptr, p.goal);
        if (n <= 0) {
          const sc::ConnectStatus s = c.last_report().status;
          EXPECT_TRUE(s == sc::ConnectStatus::ExceedsCapacity || s == sc::ConnectStatus::NoFeasibleTransfer)
              << t.name << " pair " << k << ": " << sc::to_string(s);
        }
      }
      t.print();
      EXPECT_EQ(t.bad_controls, 0) << t.name;
      EXPECT_EQ(t.bad_edges, 0) << t.name;
      EXPECT_GE(t.rate_standard(), 0.995) << t.name;
      EXPECT_GE(t.rate_docking(), 0.99) << t.name;
    }
  }
}

// With verify_goal (the default) the connector declines exactly the proposals whose own flight
// misses, and a Connected report is a flight that lands: its claim is the independent model's.
TEST(ConnectorAnyGoal, ConnectedMeansTheIndependentFlightLands) {
  std::mt19937_64 rng(7);
  const sc::SpacecraftParams p = anisotropic_vehicle();
  const Model model(p, sc::NoObstacles{}, sc::ModelOptions{});
  int connected = 0;
  for (int k = 0; k < 300; ++k) {
    Pair c = random_pair(rng);
    sc::ConnectorOptions co;
    co.objective = static_cast<sc::Objective>(k % 3);
    Connector conn(p, c.goal, co, sc::ModelOptions{});
    const int n = conn(c.start, g_u, g_dt, kMaxConnectSegments);
    if (n <= 0) {
      EXPECT_NE(conn.last_report().status, sc::ConnectStatus::Connected);
      continue;
    }
    ++connected;
    EXPECT_EQ(conn.last_report().status, sc::ConnectStatus::Connected);
    EXPECT_EQ(conn.last_report().segments, n);
    const Flight f = fly(model, c.start, g_u, g_dt, n);
    EXPECT_TRUE(f.edges_valid && f.controls_ok);
    EXPECT_TRUE(c.goal.contains(f.end)) << k;
    EXPECT_NEAR(f.duration_s, conn.last_report().duration_s, 1e-9 * (1.0 + f.duration_s));
    EXPECT_NEAR(f.delta_v_mps, conn.last_report().delta_v_mps, 1e-9 * (1.0 + f.delta_v_mps));
  }
  EXPECT_GE(connected, 297);
}

// The issue tracker: a goal attitude off the target's axes (yaw 90 deg, pitch 30 deg), a rotating
// goal (a port turning at 1 deg/s about an oblique axis), a goal velocity off the approach line.
// Each failed before; each connects now for every objective and both vehicles, at docking grade.
TEST(ConnectorAnyGoal, IssueTrackerCasesConnect) {
  const State start = make_state(Vec3(-101.0, -87.5, -111.2), Vec3::Zero(),
                                 sc::quat_from_euler_zyx_rad(-45 * kDeg, -25 * kDeg, 0.0), Vec3::Zero());
  sc::GoalRegion yaw_pitch;
  yaw_pitch.attitude = sc::quat_from_euler_zyx_rad(90 * kDeg, 30 * kDeg, 0.0);
  sc::GoalRegion spinning = yaw_pitch;
  spinning.angular_velocity_radps = Vec3(0.3, -0.5, 0.8).normalized() * 1.0 * kDeg;
  sc::GoalRegion off_line;
  off_line.velocity_mps = Vec3(0.05, -0.03, 0.02);  // not along the line from the start
  const sc::GoalRegion* goals[] = {&yaw_pitch, &spinning, &off_line};
  const char* names[] = {"yaw 90 pitch 30", "rotating port", "velocity off the line"};
  for (const sc::SpacecraftParams& p : {paper_vehicle(), anisotropic_vehicle()}) {
    const Model model(p, sc::NoObstacles{}, sc::ModelOptions{});
    for (int g = 0; g < 3; ++g) {
      sc::GoalRegion goal = *goals[g];
      goal.tolerance = docking_tolerance();
      for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
        sc::ConnectorOptions co;
        co.objective = o;
        Connector c(p, goal, co, sc::ModelOptions{});
        const int n = c(start, g_u, g_dt, kMaxConnectSegments);
        ASSERT_GT(n, 0) << names[g] << " " << objective_name(o) << ": " << sc::to_string(c.last_report().status);
        const Flight f = fly(model, start, g_u, g_dt, n);
        EXPECT_TRUE(f.edges_valid && f.controls_ok);
        EXPECT_TRUE(goal.contains(f.end)) << names[g] << " " << objective_name(o);
      }
    }
  }
}

// Rest to rest with the body already at the goal attitude: the min-time connection is the
// body-axis time-optimal bang-bang, so its duration is max_i 2 sqrt(|d_i| / b_i) with d the
// displacement in body axes and b_i = authority u_max,i / m (exact, to rounding).
TEST(ConnectorAnyGoal, MinTimeRestToRestIsTheBodyAxisBangBang) {
  std::mt19937_64 rng(11);
  for (const sc::SpacecraftParams& p : {paper_vehicle(), anisotropic_vehicle()}) {
    for (int k = 0; k < 50; ++k) {
      const Quat q = random_quat(rng);
      sc::GoalRegion goal;
      goal.attitude = q;
      goal.position_m = in_ball(rng, 50.0);
      goal.tolerance = docking_tolerance();
      const State start = make_state(in_ball(rng, 300.0), Vec3::Zero(), q, Vec3::Zero());
      Connector c(p, goal, sc::ConnectorOptions{}, sc::ModelOptions{});
      c.reset(0);  // first attempt: synchronised axes
      const int n = c(start, g_u, g_dt, kMaxConnectSegments);
      ASSERT_GT(n, 0);
      const Vec3 dB = sc::rotation_matrix(q).transpose() * (goal.position_m - start.head<3>());
      const Vec3 b = p.max_thrust_N * c.options().authority / p.mass_kg;
      double T = 0.0;
      for (int i = 0; i < 3; ++i) T = std::fmax(T, 2.0 * std::sqrt(std::fabs(dB[i]) / b[i]));
      EXPECT_NEAR(c.last_report().duration_s, T, 1e-9 * T);
      EXPECT_EQ(c.last_report().transfer, sc::TransferKind::BodyAxisBangBang);
      // synchronised: a straight line
      const Model model(p, sc::NoObstacles{}, sc::ModelOptions{});
      State x = start;
      const Vec3 dir = (goal.position_m - start.head<3>()).normalized();
      for (int i = 0; i < n; ++i) {
        x = model.step(x, g_u[i], g_dt[i]);
        const Vec3 rel = x.head<3>() - start.head<3>();
        EXPECT_LT((rel - rel.dot(dir) * dir).norm(), 1e-8);
      }
    }
  }
}

// Min-distance from rest to a goal at rest: a straight line (every segment end on the segment
// from start to goal, within 1e-8 m), flown accelerate-brake.
TEST(ConnectorAnyGoal, MinDistanceIsAStraightLine) {
  std::mt19937_64 rng(12);
  const sc::SpacecraftParams p = anisotropic_vehicle();
  const Model model(p, sc::NoObstacles{}, sc::ModelOptions{});
  for (int k = 0; k < 50; ++k) {
    sc::GoalRegion goal;
    goal.attitude = random_quat(rng);
    goal.position_m = in_ball(rng, 20.0);
    goal.tolerance = docking_tolerance();
    const State start = make_state(in_ball(rng, 300.0), in_ball(rng, 0.3), random_quat(rng), in_ball(rng, 2 * kDeg));
    sc::ConnectorOptions co;
    co.objective = sc::Objective::MinDistance;
    Connector c(p, goal, co, sc::ModelOptions{});
    const int n = c(start, g_u, g_dt, kMaxConnectSegments);
    ASSERT_GT(n, 0) << sc::to_string(c.last_report().status);
    EXPECT_EQ(c.last_report().transfer, sc::TransferKind::StraightLine);
    // Fly; the straight part starts where the translation starts (after de-spin, brake, slew).
    State x = start;
    const double t_line = c.last_report().duration_s - c.last_report().translation_s;
    double t = 0.0;
    State line_start = x;
    bool on_line = false;
    for (int i = 0; i < n; ++i) {
      x = model.step(x, g_u[i], g_dt[i]);
      t += g_dt[i];
      if (!on_line && t >= t_line - 1e-9) {
        on_line = true;
        line_start = x;
        continue;
      }
      if (on_line) {
        const Vec3 dir = (goal.position_m - line_start.head<3>()).normalized();
        const Vec3 rel = x.head<3>() - line_start.head<3>();
        EXPECT_LT((rel - rel.dot(dir) * dir).norm(), 1e-8);
        EXPECT_GE(rel.dot(dir), -1e-8);
      }
    }
    EXPECT_TRUE(goal.contains(x));
  }
}

// A port spinning about a non-principal axis of the anisotropic body (the gyroscopic torque
// s² e × J e is fed forward), and tumbling starts at 5 deg/s; docking grade.
TEST(ConnectorAnyGoal, NonPrincipalSpinAndTumblingStart) {
  const sc::SpacecraftParams p = anisotropic_vehicle();
  const Model model(p, sc::NoObstacles{}, sc::ModelOptions{});
  std::mt19937_64 rng(13);
  int landed = 0;
  const int trials = 100;
  for (int k = 0; k < trials; ++k) {
    sc::GoalRegion goal;
    goal.attitude = random_quat(rng);
    goal.angular_velocity_radps = on_sphere(rng) * 1.0 * kDeg;
    const Vec3 e = goal.angular_velocity_radps.normalized();
    ASSERT_GT((e.cross(p.inertia_kgm2 * e)).norm(), 0.1);  // really not a principal axis
    goal.tolerance = docking_tolerance();
    const State start = make_state(in_ball(rng, 100.0), in_ball(rng, 0.2), random_quat(rng),
                                   on_sphere(rng) * 5.0 * kDeg);
    sc::ConnectorOptions co;
    co.objective = static_cast<sc::Objective>(k % 3);
    Connector c(p, goal, co, sc::ModelOptions{});
    const int n = c(start, g_u, g_dt, kMaxConnectSegments);
    if (n <= 0) continue;
    const Flight f = fly(model, start, g_u, g_dt, n);
    EXPECT_TRUE(f.edges_valid && f.controls_ok);
    // never faster than the start or than 90 % of the model's 0.2 rad/s limit
    EXPECT_LE(f.max_rate_radps, std::fmax(5.0 * kDeg, 0.18) + 1e-9);
    if (goal.contains(f.end)) ++landed;
  }
  std::printf("non-principal 1 deg/s goal spin, 5 deg/s tumbling starts: %d / %d at docking grade\n",
              landed, trials);
  EXPECT_EQ(landed, trials);
}

// A goal rate the model's body-rate limit (0.2 rad/s) rules out, and one the torque box cannot
// hold: declined, with that reason.
TEST(ConnectorAnyGoal, UnreachableGoalRateIsDeclined) {
  const State start = make_state(Vec3(50, 0, 0), Vec3::Zero(), sc::quat_identity(), Vec3::Zero());
  sc::GoalRegion goal;
  goal.angular_velocity_radps = Vec3(0, 0, 0.25);
  Connector c(paper_vehicle(), goal, sc::ConnectorOptions{}, sc::ModelOptions{});
  EXPECT_EQ(c(start, g_u, g_dt, kMaxConnectSegments), 0);
  EXPECT_EQ(c.last_report().status, sc::ConnectStatus::GoalRateUnreachable);
  // 0.15 rad/s about a non-principal axis of a very anisotropic body: s² |e × J e| >> 0.04 N m.
  sc::SpacecraftParams p = anisotropic_vehicle();
  p.inertia_kgm2 = Eigen::Vector3d(10.0, 60.0, 65.0).asDiagonal();
  goal.angular_velocity_radps = Vec3(1, 1, 0).normalized() * 0.15;
  Connector c2(p, goal, sc::ConnectorOptions{}, sc::ModelOptions{});
  EXPECT_EQ(c2(start, g_u, g_dt, kMaxConnectSegments), 0);
  EXPECT_EQ(c2.last_report().status, sc::ConnectStatus::GoalRateUnreachable);
}

// Hostile inputs return 0 without undefined behaviour (this test is run under
// -fsanitize=address,undefined,float-cast-overflow in the sanitizer build) and never write a
// segment beyond the capacity.
template <class Dynamics>
void hostile_inputs(const Dynamics& dyn, bool usable_dynamics) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const State ok = make_state(Vec3(50, -20, 10), Vec3(0.1, 0, 0), sc::quat_identity(), Vec3(0, 0, 0.01));
  std::vector<State> bad;
  for (int i = 0; i < 13; ++i) {
    State s = ok;
    s[i] = nan;
    bad.push_back(s);
    s[i] = inf;
    bad.push_back(s);
  }
  {
    State s = ok;
    s.segment<4>(sc::kQuat).setZero();  // zero-norm quaternion
    bad.push_back(s);
    s.segment<4>(sc::kQuat) = Quat(0.9, 0.1, 0.1, 0.1);  // not unit
    bad.push_back(s);
  }
  std::vector<State> huge;
  for (double big : {1e12, -1e12, 1e300}) {
    State s = ok;
    s.segment<3>(sc::kVel).setConstant(big);  // 1e12 m/s (the UBSan report)
    huge.push_back(s);
    s = ok;
    s.segment<3>(sc::kPos).setConstant(big);
    huge.push_back(s);
    s = ok;
    s.segment<3>(sc::kOmega).setConstant(big);
    huge.push_back(s);
  }
  using C = sc::RendezvousConnector<Dynamics>;
  sc::GoalRegion goal;
  goal.angular_velocity_radps = Vec3(0, 0.01, 0);
  for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    sc::ConnectorOptions co;
    co.objective = o;
    C c(paper_vehicle(), goal, co, sc::ModelOptions{}, dyn);
    for (const State& s : bad) {
      EXPECT_EQ(c(s, g_u, g_dt, kMaxConnectSegments), 0);
      EXPECT_EQ(c.last_report().status, sc::ConnectStatus::InvalidInput);
    }
    for (const State& s : huge) {
      EXPECT_EQ(c(s, g_u, g_dt, kMaxConnectSegments), 0);
      EXPECT_NE(c.last_report().status, sc::ConnectStatus::Connected);
    }
    // capacity 1 (and 0, negative, null buffers); sentinels beyond the capacity stay untouched
    for (int cap : {-5, 0, 1, 2, 3}) {
      Control u[8];
      double dt[8];
      for (int i = 0; i < 8; ++i) {
        u[i].setConstant(-7.0);
        dt[i] = -7.0;
      }
      EXPECT_EQ(c(ok, u, dt, cap), 0);
      for (int i = cap > 0 ? cap : 0; i < 8; ++i) {
        EXPECT_EQ(dt[i], -7.0);
        EXPECT_EQ(u[i][0], -7.0);
      }
    }
    EXPECT_EQ(c(ok, nullptr, g_dt, kMaxConnectSegments), 0);
    EXPECT_EQ(c(ok, g_u, nullptr, kMaxConnectSegments), 0);
    EXPECT_EQ(c.last_report().status, sc::ConnectStatus::InvalidInput);
    // an unusable goal
    sc::GoalRegion g2 = goal;
    g2.position_m[1] = nan;
    c.set_goal(g2);
    EXPECT_EQ(c(ok, g_u, g_dt, kMaxConnectSegments), 0);
    EXPECT_EQ(c.last_report().status, sc::ConnectStatus::InvalidInput);
    c.set_goal(goal);
    if (usable_dynamics) {
      EXPECT_GT(c(ok, g_u, g_dt, kMaxConnectSegments), 0) << "the usable case connects";
    }
  }
  // unusable vehicle parameters
  sc::SpacecraftParams p = paper_vehicle();
  p.mass_kg = -1.0;
  C c(p, goal, sc::ConnectorOptions{}, sc::ModelOptions{}, dyn);
  EXPECT_EQ(c(ok, g_u, g_dt, kMaxConnectSegments), 0);
  EXPECT_EQ(c.last_report().status, sc::ConnectStatus::InvalidInput);
  // absurd options: never UB, never out of the box
  sc::ConnectorOptions wild;
  wild.segment_s = 1e-300;
  wild.rotation_segment_s = nan;
  wild.authority = 5.0;
  wild.rotation_authority = -1.0;
  wild.cruise_speed_mps = 1e300;
  wild.fuel_time_weight_mps2 = inf;
  for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    wild.objective = o;
    C cw(paper_vehicle(), goal, wild, sc::ModelOptions{}, dyn);
    const int n = cw(ok, g_u, g_dt, kMaxConnectSegments);
    EXPECT_GE(n, 0);
    EXPECT_LE(n, kMaxConnectSegments);
  }
}

TEST(ConnectorAnyGoal, HostileInputsReturnZeroWithoutUndefinedBehaviour) {
  hostile_inputs(sc::FreeSpace{}, true);
  hostile_inputs(sc::Hcw::for_altitude_km(400.0), true);
  hostile_inputs(sc::Hcw{}, false);  // n = 0: an invalid policy makes every call InvalidInput
  sc::RendezvousConnector<sc::Hcw> c(paper_vehicle(), sc::GoalRegion{}, sc::ConnectorOptions{},
                                     sc::ModelOptions{}, sc::Hcw{});
  EXPECT_EQ(c(make_state(Vec3(10, 0, 0), Vec3::Zero(), sc::quat_identity(), Vec3::Zero()), g_u, g_dt,
              kMaxConnectSegments),
            0);
  EXPECT_EQ(c.last_report().status, sc::ConnectStatus::InvalidInput);
}

// Every capacity from 1 to beyond what the manoeuvre needs: either 0 (ExceedsCapacity or, when
// the duration search has too few segments left, NoFeasibleTransfer) or a proposal of at most
// `capacity` segments that lands; nothing is written beyond the capacity.
TEST(ConnectorAnyGoal, CapacityIsNeverExceeded) {
  const State start = make_state(Vec3(-60, 40, 20), Vec3(0.1, 0.2, 0), sc::quat_from_euler_zyx_rad(1, 0.5, -0.3),
                                 Vec3(0.01, 0, 0.02));
  sc::GoalRegion goal;
  goal.attitude = sc::quat_from_euler_zyx_rad(90 * kDeg, 30 * kDeg, 0);
  goal.angular_velocity_radps = Vec3(0, 0, 0.5 * kDeg);
  goal.velocity_mps = Vec3(-0.02, 0, 0);
  goal.tolerance = docking_tolerance();
  const Model model(paper_vehicle(), sc::NoObstacles{}, sc::ModelOptions{});
  for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    sc::ConnectorOptions co;
    co.objective = o;
    Connector c(paper_vehicle(), goal, co, sc::ModelOptions{});
    c.reset(0);  // every call below is a first attempt (the same min-time profile)
    const int need = c(start, g_u, g_dt, kMaxConnectSegments);
    ASSERT_GT(need, 0);
    int smallest = 0;
    for (int cap = 1; cap <= need + 2; ++cap) {
      if (cap > 40 && cap < need - 40 && cap % 10 != 0) continue;  // every capacity near the ends
      static Control u[kMaxConnectSegments + 8];
      static double dt[kMaxConnectSegments + 8];
      for (int i = 0; i < cap + 8; ++i) dt[i] = -1.0;
      c.reset(0);
      const int n = c(start, u, dt, cap);
      EXPECT_LE(n, cap);
      for (int i = cap; i < cap + 8; ++i) EXPECT_EQ(dt[i], -1.0) << cap;
      if (n == 0) {
        const sc::ConnectStatus s = c.last_report().status;
        EXPECT_TRUE(s == sc::ConnectStatus::ExceedsCapacity || s == sc::ConnectStatus::NoFeasibleTransfer)
            << cap << " " << sc::to_string(s);
        continue;
      }
      if (smallest == 0) smallest = cap;
      const Flight f = fly(model, start, u, dt, n);
      EXPECT_TRUE(f.edges_valid && f.controls_ok && goal.contains(f.end)) << cap;
    }
    std::printf("%s: %d segments with the full capacity, connects from a capacity of %d\n",
                objective_name(o), need, smallest);
    EXPECT_GT(smallest, 0);
    EXPECT_LE(smallest, need);
  }
}

// The same call gives the same bits; the alternation between the straight and the curved
// min-time profile restarts with reset().
TEST(ConnectorAnyGoal, DeterministicAndResettable) {
  std::mt19937_64 rng(14);
  Pair p = random_pair(rng);
  p.goal.velocity_mps.setZero();  // axes that end at rest: the curved profile differs
  p.goal.angular_velocity_radps.setZero();
  p.start.segment<3>(sc::kVel).setZero();
  Connector c(anisotropic_vehicle(), p.goal, sc::ConnectorOptions{}, sc::ModelOptions{});
  static Control u1[kMaxConnectSegments], u2[kMaxConnectSegments];
  static double d1[kMaxConnectSegments], d2[kMaxConnectSegments];
  c.reset(1);
  const int n1 = c(p.start, u1, d1, kMaxConnectSegments);
  const sc::TransferKind k1 = c.last_report().transfer;
  const double T1 = c.last_report().duration_s;
  ASSERT_GT(c(p.start, u2, d2, kMaxConnectSegments), 0);  // second attempt: the other profile
  const sc::TransferKind k2 = c.last_report().transfer;
  EXPECT_EQ(k1, sc::TransferKind::BodyAxisBangBang);
  EXPECT_EQ(k2, sc::TransferKind::CurvedBangBang);
  EXPECT_NEAR(c.last_report().duration_s, T1, 1e-9 * T1);  // the same minimum time, another path
  c.reset(1);
  const int n2 = c(p.start, u2, d2, kMaxConnectSegments);
  ASSERT_EQ(n1, n2);
  ASSERT_GT(n1, 0);
  for (int i = 0; i < n1; ++i) {
    EXPECT_EQ(std::memcmp(u1[i].data(), u2[i].data(), sizeof(double) * 6), 0);
    EXPECT_EQ(d1[i], d2[i]);
  }
}

// No allocation in the planning path: a connector call allocates nothing, for every objective,
// in free space and under HCW.
TEST(ConnectorAnyGoal, CallsDoNotAllocate) {
  std::mt19937_64 rng(15);
  std::vector<Pair> pairs;
  for (int k = 0; k < 30; ++k) pairs.push_back(random_pair(rng));
  auto hcw = std::make_unique<sc::RendezvousConnector<sc::Hcw>>(
      anisotropic_vehicle(), sc::GoalRegion{}, sc::ConnectorOptions{}, sc::ModelOptions{},
      sc::Hcw::for_altitude_km(400.0));
  auto free = std::make_unique<Connector>(anisotropic_vehicle(), sc::GoalRegion{}, sc::ConnectorOptions{},
                                          sc::ModelOptions{});
  int connected = 0;
  (void)std::make_unique<int>(1);
  EXPECT_GT(g_allocations.load(), 0) << "the replaced operator new must be in effect";
  const long before = g_allocations.load();
  for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    hcw->options().objective = o;
    free->options().objective = o;
    for (const Pair& p : pairs) {
      hcw->set_goal(p.goal);
      free->set_goal(p.goal);
      connected += (*hcw)(p.start, g_u, g_dt, kMaxConnectSegments) > 0;
      connected += (*free)(p.start, g_u, g_dt, kMaxConnectSegments) > 0;
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(connected, 150);
}
