// Conformance suite: what every Model, Heuristic and Checker plugged into the planner must do,
// run as typed tests over each implementation the library ships (the manif habit: one suite,
// every type). A new model, heuristic or checker joins by adding one Case below.
//
// Model:     propagate() is a function of its arguments (bit-identical on repeat, no hidden
//            state); it rejects a non-finite state; for a flow (a model of a differential
//            equation, not a one-step map such as eq. (1)'s unicycle) one step of dt lands
//            where two steps of dt/2 do.
// Heuristic: finite and >= 0 on random states, and 0 at the goal state itself.
// Checker:   an edge never ends in a state the checker rejects; states far from every obstacle
//            are valid; state and edge checks are functions of their arguments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "sbmpo/constraints.hpp"
#include "sbmpo/models/double_integrator.hpp"
#include "sbmpo/models/unicycle.hpp"
#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/guidance/directional_time.hpp"
#include "sbmpo/spacecraft/guidance/heuristics.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
namespace md = sbmpo::models;

namespace {

constexpr int kTrials = 500;

sc::State random_sc_state(std::mt19937_64& rng, double range_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sc::State x = sc::State::Zero();
  for (int i = 0; i < 3; ++i) x[sc::kPos + i] = range_m * u(rng);
  for (int i = 0; i < 3; ++i) x[sc::kVel + i] = 0.3 * u(rng);
  Eigen::Vector4d q(u(rng), u(rng), u(rng), u(rng));
  q /= q.norm();
  if (q[0] < 0.0) q = -q;
  x.segment<4>(sc::kQuat) = q;
  for (int i = 0; i < 3; ++i) x[sc::kOmega + i] = 0.02 * u(rng);
  return x;
}
sc::Control random_sc_control(std::mt19937_64& rng, const sc::SpacecraftParams& p) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sc::Control c;
  for (int i = 0; i < 3; ++i) c[i] = p.max_thrust_N[i] * u(rng);
  for (int i = 0; i < 3; ++i) c[3 + i] = p.max_torque_Nm[i] * u(rng);
  return c;
}

// ---- the cases --------------------------------------------------------------------------------

struct DoubleIntegratorCase {
  using Model = md::DoubleIntegrator<3>;
  using State = Model::State;
  using Control = Model::Control;
  static constexpr bool kFlow = true;
  static constexpr double kStep = 1.0;
  static Model model() { return Model{}; }
  static State state(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    State x;
    for (int i = 0; i < 6; ++i) x[i] = u(rng);
    return x;
  }
  static Control control(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return Control(u(rng), u(rng), u(rng));
  }
  static double split_tolerance() { return 1e-12; }
};

struct UnicycleCase {
  using Model = md::Unicycle;
  using State = Model::State;
  using Control = Model::Control;
  static constexpr bool kFlow = false;  // eq. (1) is a one-step map
  static constexpr double kStep = 0.5;
  static Model model() { return Model{}; }
  static State state(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    return State(u(rng), u(rng), 0.3 * u(rng));
  }
  static Control control(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return Control(u(rng), u(rng));
  }
  static double split_tolerance() { return 0.0; }
};

template <class Dynamics>
struct SpacecraftCase {
  using Model = sc::SpacecraftModel<sc::NoObstacles, Dynamics>;
  using State = sc::State;
  using Control = sc::Control;
  static constexpr bool kFlow = true;
  static constexpr double kStep = 2.0;
  static Dynamics dynamics() {
    if constexpr (std::is_same<Dynamics, sc::Hcw>::value) return Dynamics(0.00113, false);
    else return Dynamics{};
  }
  static Model model() { return Model(sc::SpacecraftParams{}, sc::NoObstacles{}, sc::ModelOptions{}, dynamics()); }
  static State state(std::mt19937_64& rng) { return random_sc_state(rng, 200.0); }
  static Control control(std::mt19937_64& rng) { return random_sc_control(rng, sc::SpacecraftParams{}); }
  // RK4 with sub-steps: one step of dt and two of dt/2 differ by the integrator's own error.
  static double split_tolerance() { return 1e-6; }
};

template <class C>
class ModelConformance : public ::testing::Test {};
using ModelCases = ::testing::Types<DoubleIntegratorCase, UnicycleCase, SpacecraftCase<sc::FreeSpace>,
                                    SpacecraftCase<sc::Hcw>>;
TYPED_TEST_SUITE(ModelConformance, ModelCases);

template <class S>
bool same_bits(const S& a, const S& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

TYPED_TEST(ModelConformance, PropagateIsAFunctionOfItsArguments) {
  using C = TypeParam;
  const auto m = C::model();
  std::mt19937_64 rng(11);
  for (int k = 0; k < kTrials; ++k) {
    const auto x = C::state(rng);
    const auto u = C::control(rng);
    typename C::State a, b;
    const bool ra = m.propagate(x, u, C::kStep, a);
    const auto other = C::state(rng);  // another call in between must not matter
    typename C::State junk;
    (void)m.propagate(other, u, C::kStep, junk);
    const bool rb = m.propagate(x, u, C::kStep, b);
    ASSERT_EQ(ra, rb);
    if (ra) {
      ASSERT_TRUE(same_bits(a, b)) << "trial " << k;
    }
  }
}

TYPED_TEST(ModelConformance, RejectsANonFiniteState) {
  using C = TypeParam;
  const auto m = C::model();
  std::mt19937_64 rng(12);
  for (int k = 0; k < 50; ++k) {
    auto x = C::state(rng);
    x[k % 2] = k % 3 == 0 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    typename C::State next;
    EXPECT_FALSE(m.propagate(x, C::control(rng), C::kStep, next)) << "trial " << k;
  }
}

TYPED_TEST(ModelConformance, AFlowSplitsIntoHalfSteps) {
  using C = TypeParam;
  if constexpr (!C::kFlow) {
    GTEST_SKIP() << "a one-step map, not a flow";
  } else {
    const auto m = C::model();
    std::mt19937_64 rng(13);
    int compared = 0;
    for (int k = 0; k < kTrials; ++k) {
      const auto x = C::state(rng);
      const auto u = C::control(rng);
      typename C::State one, half, two;
      if (!m.propagate(x, u, C::kStep, one)) continue;
      if (!m.propagate(x, u, 0.5 * C::kStep, half) || !m.propagate(half, u, 0.5 * C::kStep, two)) continue;
      ++compared;
      const double scale = 1.0 + one.template lpNorm<Eigen::Infinity>();
      ASSERT_LE((one - two).template lpNorm<Eigen::Infinity>(), C::split_tolerance() * scale) << "trial " << k;
    }
    EXPECT_GT(compared, kTrials / 2);
  }
}

// ---- heuristics ---------------------------------------------------------------------------------

namespace {

struct DiMinTimeCase {
  using State = md::DoubleIntegrator<3>::State;
  static md::DoubleIntegratorMinTime<3> make() { return {}; }
  static State goal() { return State::Zero(); }
  static State state(std::mt19937_64& rng) { return DoubleIntegratorCase::state(rng); }
};
template <class H>
struct ScHeuristicCase {
  using State = sc::State;
  static H make() {
    H h(sc::SpacecraftParams{}, sc::paper_goal(sc::standard_tolerance()));
    return h;
  }
  static State goal() { return sc::paper_goal().state(); }
  static State state(std::mt19937_64& rng) { return random_sc_state(rng, 300.0); }
};

template <class C>
class HeuristicConformance : public ::testing::Test {};
using HeuristicCases = ::testing::Types<DiMinTimeCase, ScHeuristicCase<sc::MinTimeHeuristic>,
                                        ScHeuristicCase<sc::DirectionalMinTimeHeuristic>,
                                        ScHeuristicCase<sc::MinDistanceHeuristic>>;
TYPED_TEST_SUITE(HeuristicConformance, HeuristicCases);

}  // namespace

TYPED_TEST(HeuristicConformance, FiniteNonNegativeAndZeroAtTheGoal) {
  using C = TypeParam;
  const auto h = C::make();
  EXPECT_EQ(h(C::goal()), 0.0);
  std::mt19937_64 rng(21);
  for (int k = 0; k < kTrials; ++k) {
    const double v = h(C::state(rng));
    ASSERT_TRUE(std::isfinite(v)) << "trial " << k;
    ASSERT_GE(v, 0.0) << "trial " << k;
  }
}

// ---- checkers -----------------------------------------------------------------------------------

namespace {

sc::ObstacleField sphere_field() {
  sc::Problem p;
  sc::Obstacle o;
  o.shape = sc::obstacles::Sphere{Eigen::Vector3d(40.0, 0.0, 0.0), 10.0};
  p.obstacles.push_back(o);
  sc::ObstacleField f;
  (void)sc::make_obstacle_field(p, f);
  return f;
}

struct NoObstaclesCase {
  static sc::NoObstacles make() { return {}; }
};
struct FieldCase {
  static sc::ObstacleField make() { return sphere_field(); }
};
struct AllOfCase {
  static sbmpo::AllOf<sc::ObstacleField, sc::NoObstacles> make() {
    return sbmpo::AllOf<sc::ObstacleField, sc::NoObstacles>(sphere_field(), sc::NoObstacles{});
  }
};

template <class C>
class CheckerConformance : public ::testing::Test {};
using CheckerCases = ::testing::Types<NoObstaclesCase, FieldCase, AllOfCase>;
TYPED_TEST_SUITE(CheckerConformance, CheckerCases);

}  // namespace

TYPED_TEST(CheckerConformance, EdgesNeverEndInARejectedStateAndFarStatesAreValid) {
  const auto c = TypeParam::make();
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int rejected_states = 0;
  for (int k = 0; k < kTrials; ++k) {
    sc::State a = random_sc_state(rng, 60.0);
    sc::State b = a;
    b.segment<3>(sc::kPos) += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3.0;
    const bool sb = c.state_valid(b);
    rejected_states += sb ? 0 : 1;
    if (!sb) {
      ASSERT_FALSE(c.edge_valid(a, b, 5.0)) << "an edge ended in a rejected state, trial " << k;
    }
    ASSERT_EQ(sb, c.state_valid(b));  // a function of its argument
    ASSERT_EQ(c.edge_valid(a, b, 5.0), c.edge_valid(a, b, 5.0));
  }
  sc::State far = sc::paper_start_state();
  far.segment<3>(sc::kPos) = Eigen::Vector3d(-500.0, 300.0, 200.0);
  EXPECT_TRUE(c.state_valid(far));
  if (!std::is_same<decltype(c), const sc::NoObstacles>::value) EXPECT_GT(rejected_states, 0);
}
