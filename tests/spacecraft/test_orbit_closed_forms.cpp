// The closed forms the orbit guidance uses instead of integrating (issue 19 section 1), each
// against integration: the policy members of dynamics/traits.hpp, the two-piece correction of
// the zero-order-hold transfer, the connector's closed-form flight of held-attitude segments
// under HCW (replayed segment by segment through the model's own RK4) and the drift-back of
// the spin-up design (Φ(−T) = Φ(T)⁻¹).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "connector_test_util.hpp"
#include "orbit_test_util.hpp"
#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "sbmpo/spacecraft/dynamics/traits.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/guidance/detail/zoh_transfer.hpp"

using namespace ctu;
using sbmpo::kMaxConnectSegments;
using sc::TranslationMatrix;
using sc::TranslationState;
namespace cw = sbmpo::spacecraft::cw;

namespace {

const sc::Hcw kOrbit = sc::Hcw::for_altitude_km(400.0);

// Hcw without the optional members (orbit_test_util.hpp).
using BareLinear = otu::WrappedHcw;

static_assert(sc::kClosedFormTranslation<sc::Hcw>, "Hcw has its forced response in closed form");
static_assert(sc::kClosedFormTranslation<sc::FreeSpace>, "so has FreeSpace");
static_assert(!sc::kClosedFormTranslation<BareLinear>, "a policy without forcing_matrix() has not");
static_assert(sc::detail::has_delta_v_lower_bound<sc::Hcw>::value && sc::detail::has_natural_torque_bound<sc::Hcw>::value,
              "Hcw provides the bounds the heuristics read");
static_assert(!sc::detail::has_delta_v_lower_bound<BareLinear>::value, "the bare policy does not");

Control g_u[kMaxConnectSegments];
double g_dt[kMaxConnectSegments];

}  // namespace

// The member forcing_matrix() is what cw::forcing_matrix() returns for a policy that has it,
// and the generic quadrature (taken for a policy without it) agrees with it.
TEST(OrbitClosedForms, ForcingMatrixMemberAgainstQuadrature) {
  const BareLinear bare{kOrbit};
  for (double t : {0.5, 5.0, 600.0, 5554.0, 3.0 * 5554.0}) {
    const cw::ForcingMatrix a = cw::forcing_matrix(kOrbit, t);
    EXPECT_EQ((a - kOrbit.forcing_matrix(t)).norm(), 0.0);
    const cw::ForcingMatrix b = cw::forcing_matrix(bare, t, 64);
    EXPECT_LT((a - b).norm() / a.norm(), 1e-11) << "t=" << t;
  }
}

// Φ(−t) Φ(t) = I: the drift-back of the spin-up design.
TEST(OrbitClosedForms, TransitionBackwardInvertsForward) {
  for (double t : {1.0, 100.0, 2000.0, 17000.0}) {
    const TranslationMatrix p = kOrbit.transition(t) * kOrbit.transition(-t);
    EXPECT_LT((p - TranslationMatrix::Identity()).norm(), 1e-9 * (1.0 + kOrbit.mean_motion_radps * t)) << t;
  }
}

// The two-piece correction of ZohTransfer lands the predicted end state on the target to
// rounding, with O(1) work after the prediction.
TEST(OrbitClosedForms, TwoPieceCorrectionLands) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tried = 0;
  for (int k = 0; k < 50; ++k) {
    sc::detail::ZohTransfer<sc::Hcw> tr;
    ASSERT_TRUE(tr.add_piece(40.0 + 30.0 * (u(rng) + 1.0), 5.0, 512));
    ASSERT_TRUE(tr.add_piece(20.0 + 10.0 * (u(rng) + 1.0), 3.0, 512));
    for (int s = 0; s < tr.segments(); ++s) tr.accel_T_mps2(s) = 1e-3 * Vec3(u(rng), u(rng), u(rng));
    tr.discretize(kOrbit);
    tr.set_attitude(Eigen::Matrix3d::Identity());
    double x0[6], xf[6], xn[6];
    for (int i = 0; i < 3; ++i) {
      x0[i] = 200.0 * u(rng);
      x0[3 + i] = 0.2 * u(rng);
    }
    tr.predict(x0, xn);
    for (int i = 0; i < 6; ++i) xf[i] = xn[i] + (i < 3 ? 0.5 : 0.002) * u(rng);
    ASSERT_TRUE(tr.correct_two_piece(kOrbit, x0, xf, 1e-12, 1e-15));
    tr.predict(x0, xn);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(xn[i], xf[i], 1e-9 * (1.0 + std::fabs(xf[i])));
    for (int i = 3; i < 6; ++i) EXPECT_NEAR(xn[i], xf[i], 1e-12);
    ++tried;
  }
  EXPECT_EQ(tried, 50);
}

// Under HCW the connector flies its held-attitude translation segments in closed form (and its
// rotations through the model). Its proposal, flown by an independent model (the same RK4 as
// the planner's), ends on the exact goal state (the connector aims at it, not at the edge of the
// tolerance) to 1e-8 of the distance flown: the closed form and the integration agree (the
// aligned burns of min fuel land to ~4e-9: the residual body rate left by a tracked slew,
// ~1e-9 rad/s, turns the held burns by ~1e-8 rad in the replay; the other transfers ~1e-11).
TEST(OrbitClosedForms, ProposalsReplayedByTheModelLandExactly) {
  std::mt19937_64 rng(77);
  double worst_rel = 0.0;
  for (const sc::SpacecraftParams& craft : {paper_vehicle(), anisotropic_vehicle()}) {
    const sc::SpacecraftModel<sc::NoObstacles, sc::Hcw> model(craft, sc::NoObstacles{}, sc::ModelOptions{}, kOrbit);
    for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
      sc::ConnectorOptions co;
      co.objective = o;
      co.segment_s = 5.0;
      sc::RendezvousConnector<sc::Hcw> c(craft, sc::GoalRegion{}, co, sc::ModelOptions{}, kOrbit);
      for (int k = 0; k < 20; ++k) {
        const State start = make_state(300.0 * on_sphere(rng), in_ball(rng, 0.3), random_quat(rng), in_ball(rng, 2.0 * kDeg));
        sc::GoalRegion goal;
        goal.position_m = in_ball(rng, 5.0);
        goal.velocity_mps = in_ball(rng, 0.05);
        goal.attitude = random_quat(rng);
        goal.tolerance = docking_tolerance();
        c.set_goal(goal);
        const int n = c(start, g_u, g_dt, kMaxConnectSegments);
        if (n <= 0) continue;
        const Flight f = fly(model, start, g_u, g_dt, n);
        ASSERT_TRUE(f.edges_valid && f.controls_ok);
        EXPECT_TRUE(goal.contains(f.end));
        const double dist = (start.segment<3>(sc::kPos) - goal.position_m).norm();
        const double e = (f.end.segment<3>(sc::kPos) - goal.position_m).norm();
        worst_rel = std::fmax(worst_rel, e / dist);
        EXPECT_LT(e, 1e-8 * dist) << "transfer kind " << static_cast<int>(c.last_report().transfer) << " case " << k;
        EXPECT_LT((f.end.segment<3>(sc::kVel) - goal.velocity_mps).norm(), 1e-8);
      }
    }
  }
  std::printf("HCW proposals replayed by the model: worst end-position error / distance %.2e\n", worst_rel);
}

// min_propellant: the aligned-burn transfer fires every burn along one body axis, so the six
// thrusters' L1 delta-v equals the L2 one (to the finite-burn correction's off-axis part), and
// it is close to the impulsive two-impulse transfer of its duration; the proposal lands.
TEST(OrbitClosedForms, MinPropellantBurnsAlongOneBodyAxis) {
  std::mt19937_64 rng(91);
  const sc::SpacecraftParams craft = paper_vehicle();
  const sc::SpacecraftModel<sc::NoObstacles, sc::Hcw> model(craft, sc::NoObstacles{}, sc::ModelOptions{}, kOrbit);
  sc::ConnectorOptions co;
  co.objective = sc::Objective::MinPropellant;
  co.segment_s = 5.0;
  co.fuel_time_weight_mps2 = 1e-5;
  sc::GoalRegion goal;
  goal.tolerance = docking_tolerance();
  sc::RendezvousConnector<sc::Hcw> c(craft, goal, co, sc::ModelOptions{}, kOrbit);
  double worst_l1_l2 = 1.0, worst_ratio = 0.0;
  for (int k = 0; k < 10; ++k) {
    const Vec3 r0 = (100.0 + 900.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng)) * on_sphere(rng);
    const State start = make_state(r0, Vec3::Zero(), sc::quat_identity(), Vec3::Zero());
    const int n = c(start, g_u, g_dt, kMaxConnectSegments);
    ASSERT_GT(n, 0) << sc::to_string(c.last_report().status);
    EXPECT_EQ(c.last_report().transfer, sc::TransferKind::AlignedBurns);
    const Flight f = fly(model, start, g_u, g_dt, n);
    ASSERT_TRUE(f.edges_valid && f.controls_ok);
    EXPECT_TRUE(goal.contains(f.end));
    double l1 = 0.0;
    for (int i = 0; i < n; ++i) l1 += g_u[i].head<3>().cwiseAbs().sum() * g_dt[i] / craft.mass_kg;
    const sc::cw::TwoImpulse ti = sc::cw::two_impulse(kOrbit, r0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), f.duration_s);
    worst_l1_l2 = std::fmax(worst_l1_l2, l1 / f.delta_v_mps);
    worst_ratio = std::fmax(worst_ratio, l1 / ti.total_mps);
    EXPECT_LT(l1, 1.01 * f.delta_v_mps);
    // Finite burns and the serial slews between them cost the short (~0.3 orbit) transfers up to
    // ~17 % over the impulsive two-impulse transfer of the same duration (measured 1.165 worst).
    EXPECT_LT(l1, 1.20 * ti.total_mps);
  }
  std::printf("min_propellant connections: worst L1 / L2 %.4f, worst L1 / impulsive two-impulse of the "
              "same duration %.3f\n", worst_l1_l2, worst_ratio);
}
