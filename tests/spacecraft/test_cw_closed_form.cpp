// Tests of cw.hpp and of Hcw::transition(): the Clohessy-Wiltshire state-transition matrix, the
// forced response Γ(t), the ZOH discretisation (closed form against the generic quadrature path),
// two-impulse transfers and their singular durations, the controllability Gramian and the
// minimum-energy ZOH control sequence. The reference for the closed forms is an independent
// fine RK4 integration of x' = A x + B a written here from HCW 1-3.

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sbmpo/spacecraft/dynamics/cw.hpp"
#include "sbmpo/spacecraft/dynamics/free_space.hpp"
#include "sbmpo/spacecraft/dynamics/hcw.hpp"
#include "orbit_test_util.hpp"

namespace sc = sbmpo::spacecraft;
namespace cw = sbmpo::spacecraft::cw;
using sc::TranslationMatrix;
using sc::TranslationState;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kN400 = sc::Hcw::for_altitude_km(400.0).mean_motion_radps;

// A of x' = A x + B a for HCW 1-3, written out independently of hcw.hpp.
TranslationMatrix hcw_a(double n) {
  TranslationMatrix a = TranslationMatrix::Zero();
  a.topRightCorner<3, 3>().setIdentity();
  a(3, 0) = 3.0 * n * n;
  a(3, 4) = 2.0 * n;
  a(4, 3) = -2.0 * n;
  a(5, 2) = -n * n;
  return a;
}

// Fine RK4 of x' = A x + [0; a] over t with m steps.
TranslationState rk4_linear(const TranslationMatrix& a, TranslationState x, const Eigen::Vector3d& acc,
                            double t, int m) {
  const double h = t / m;
  auto f = [&](const TranslationState& s) {
    TranslationState d = a * s;
    d.tail<3>() += acc;
    return d;
  };
  for (int i = 0; i < m; ++i) {
    const TranslationState k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                           k4 = f(x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TranslationState random_state(std::mt19937_64& rng, double r_m, double v_mps) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TranslationState x;
  for (int i = 0; i < 3; ++i) x[i] = r_m * u(rng);
  for (int i = 3; i < 6; ++i) x[i] = v_mps * u(rng);
  return x;
}

using otu::WrappedHcw;  // Hcw through cw.hpp's generic (quadrature) path (orbit_test_util.hpp)

double rel(const TranslationState& a, const TranslationState& b) { return (a - b).norm() / b.norm(); }

}  // namespace

// ---- Φ(t) --------------------------------------------------------------------------------------

TEST(CwStm, MatchesFineRk4OfHcwEquations) {
  std::mt19937_64 rng(101);
  const sc::Hcw hcw(kN400);
  const TranslationMatrix a = hcw_a(kN400);
  double worst = 0.0;
  for (double t : {1.0, 5.0, 60.0, 600.0, 2000.0, 2.0 * kPi / kN400}) {
    for (int k = 0; k < 5; ++k) {
      const TranslationState x0 = random_state(rng, 500.0, 1.0);
      const TranslationState ref = rk4_linear(a, x0, Eigen::Vector3d::Zero(), t, 20000);
      const double e = rel(hcw.transition(t) * x0, ref);
      worst = std::fmax(worst, e);
      EXPECT_LT(e, 1e-12) << "t=" << t;
    }
  }
  std::printf("CW STM vs fine RK4: worst relative error %.2e\n", worst);
}

TEST(CwStm, GroupPropertiesAndFreeSpaceLimit) {
  const sc::Hcw hcw(kN400);
  EXPECT_TRUE(hcw.transition(0.0).isApprox(TranslationMatrix::Identity(), 1e-15));
  for (double t1 : {3.0, 700.0}) {
    for (double t2 : {11.0, 2500.0}) {
      const TranslationMatrix lhs = hcw.transition(t1 + t2);
      const TranslationMatrix rhs = hcw.transition(t1) * hcw.transition(t2);
      EXPECT_LT((lhs - rhs).norm() / lhs.norm(), 1e-13);
    }
    EXPECT_LT((hcw.transition(-t1) * hcw.transition(t1) - TranslationMatrix::Identity()).norm(), 1e-12);
  }
  // dΦ/dt = A Φ (central difference).
  const double t = 1234.0, h = 1e-3;
  const TranslationMatrix dphi = (hcw.transition(t + h) - hcw.transition(t - h)) / (2.0 * h);
  EXPECT_LT((dphi - hcw_a(kN400) * hcw.transition(t)).norm(), 1e-9);
  // n -> 0: free space.
  // n -> 0: free space, up to the Coriolis terms of order n t² (2(1 - c)/n ~ n t²).
  const sc::Hcw slow(1e-9);
  EXPECT_LT((slow.transition(100.0) - sc::FreeSpace{}.transition(100.0)).norm(), 2.0 * 1e-9 * 1e4);
}

TEST(CwStm, SmallAngleFormsKeepTheirDigits) {
  namespace s = sc::detail::cw_series;
  // Long-double references: the Taylor series summed to 12 terms below 0.5 rad (each series
  // alternates, so the truncation error is below the first omitted term), direct forms above.
  auto tms_ref = [](long double t) {
    if (t >= 0.5L) return t - std::sin(t);
    long double term = t * t * t / 6.0L, sum = 0.0L;
    for (int k = 0; k < 12; ++k) {
      sum += term;
      term *= -t * t / ((2.0L * k + 4.0L) * (2.0L * k + 5.0L));
    }
    return sum;
  };
  auto hc_ref = [](long double t) {
    if (t >= 0.5L) return 0.5L * t * t - (1.0L - std::cos(t));
    long double term = t * t * t * t / 24.0L, sum = 0.0L;
    for (int k = 0; k < 12; ++k) {
      sum += term;
      term *= -t * t / ((2.0L * k + 5.0L) * (2.0L * k + 6.0L));
    }
    return sum;
  };
  for (double th : {1e-8, 1e-5, 1e-3, 0.05, 0.1, 0.3, 0.4999999, 0.5, 0.5000001, 2.0}) {
    const long double t = th;
    const long double sh = std::sin(0.5L * t);
    EXPECT_NEAR(s::one_minus_cos(th) / static_cast<double>(2.0L * sh * sh), 1.0, 1e-15) << th;
    // Direct forms above 0.5 rad lose up to ~eps / theta² of relative precision.
    const double tol = th >= 0.5 ? 1e-14 : 1e-15;
    EXPECT_NEAR(s::theta_minus_sin(th) / static_cast<double>(tms_ref(t)), 1.0, tol) << th;
    EXPECT_NEAR(s::half_theta2_minus_one_minus_cos(th) / static_cast<double>(hc_ref(t)), 1.0, tol)
        << th;
  }
}

// ---- Γ(t) and the ZOH --------------------------------------------------------------------------

TEST(CwForced, ConstantAccelerationMatchesFineRk4) {
  std::mt19937_64 rng(102);
  const sc::Hcw hcw(kN400);
  const TranslationMatrix a = hcw_a(kN400);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  double worst = 0.0;
  for (double t : {0.5, 5.0, 300.0, 3000.0}) {
    for (int k = 0; k < 5; ++k) {
      const TranslationState x0 = random_state(rng, 200.0, 0.5);
      const Eigen::Vector3d acc(u(rng), u(rng), u(rng));
      const TranslationState ref = rk4_linear(a, x0, acc, t, 20000);
      const double e = rel(cw::forced_response(hcw, x0, acc, t), ref);
      worst = std::fmax(worst, e);
      EXPECT_LT(e, 1e-12) << "t=" << t;
    }
  }
  // From rest at the origin (the pure forcing term), where no Φ x0 term can hide an error in Γ.
  for (double t : {0.5, 5.0, 300.0, 3000.0}) {
    const Eigen::Vector3d acc(0.004, -0.007, 0.002);
    const TranslationState ref = rk4_linear(a, TranslationState::Zero(), acc, t, 20000);
    EXPECT_LT(rel(cw::forcing_matrix(hcw, t) * acc, ref), 1e-12) << "t=" << t;
  }
  std::printf("CW forced response vs fine RK4: worst relative error %.2e\n", worst);
}

TEST(CwForced, FreeSpaceIsTheParabola) {
  const TranslationState x0 = (TranslationState() << 1, 2, 3, 0.1, -0.2, 0.3).finished();
  const Eigen::Vector3d acc(0.01, 0.0, -0.02);
  const double t = 7.0;
  const TranslationState x = cw::forced_response(sc::FreeSpace{}, x0, acc, t);
  EXPECT_LT((x.head<3>() - (x0.head<3>() + t * x0.tail<3>() + 0.5 * t * t * acc)).norm(), 1e-14);
  EXPECT_LT((x.tail<3>() - (x0.tail<3>() + t * acc)).norm(), 1e-15);
}

TEST(CwZoh, ClosedFormEqualsGenericQuadraturePath) {
  const WrappedHcw wrapped{sc::Hcw(kN400)};
  const sc::Hcw hcw(kN400);
  for (double h : {1.0, 5.0, 60.0, 1500.0}) {
    const cw::Zoh a = cw::zoh(hcw, h), b = cw::zoh(wrapped, h);
    EXPECT_EQ((a.ad - b.ad).norm(), 0.0);
    EXPECT_LT((a.bd - b.bd).norm() / a.bd.norm(), 1e-13) << "h=" << h;
  }
  // A ZOH step is the forced response over the step.
  const TranslationState x0 = (TranslationState() << 10, -20, 5, 0.1, 0.05, -0.02).finished();
  const Eigen::Vector3d acc(0.003, 0.001, -0.002);
  const cw::Zoh z = cw::zoh(hcw, 5.0);
  EXPECT_LT(rel(z.propagate(x0, acc), cw::forced_response(hcw, x0, acc, 5.0)), 1e-15);
}

// ---- two-impulse transfers ---------------------------------------------------------------------

TEST(CwTwoImpulse, LandsExactlyThroughTheStm) {
  std::mt19937_64 rng(103);
  const sc::Hcw hcw(kN400);
  std::uniform_real_distribution<double> frac(0.05, 0.45);  // n T in (0.1 pi, 0.9 pi): regular
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const TranslationState x0 = random_state(rng, 5000.0, 2.0), xf = random_state(rng, 100.0, 0.1);
    const double T = frac(rng) * 2.0 * kPi / kN400;
    const cw::TwoImpulse tr = cw::two_impulse(hcw, x0.head<3>(), x0.tail<3>(), xf.head<3>(),
                                              xf.tail<3>(), T);
    ASSERT_EQ(tr.status, cw::TransferStatus::Ok);
    TranslationState x = x0;
    x.tail<3>() += tr.dv1_mps;
    x = hcw.transition(T) * x;
    x.tail<3>() += tr.dv2_mps;
    const double e = (x - xf).norm() / x0.norm();
    worst = std::fmax(worst, e);
    EXPECT_LT(e, 1e-12);
    EXPECT_NEAR(tr.total_mps, tr.dv1_mps.norm() + tr.dv2_mps.norm(), 1e-15);
  }
  std::printf("two-impulse landing error through the STM: worst %.2e (relative to |x0|)\n", worst);
  // Free space: dv1 = (rf - r0)/T - v0, dv2 = vf - (rf - r0)/T.
  const Eigen::Vector3d r0(1, 2, 3), v0(0.1, 0, 0), rf(-4, 5, 0), vf(0, 0, 0.2);
  const cw::TwoImpulse fs = cw::two_impulse(sc::FreeSpace{}, r0, v0, rf, vf, 50.0);
  ASSERT_EQ(fs.status, cw::TransferStatus::Ok);
  EXPECT_LT((fs.dv1_mps - ((rf - r0) / 50.0 - v0)).norm(), 1e-15);
  EXPECT_LT((fs.dv2_mps - (vf - (rf - r0) / 50.0)).norm(), 1e-15);
}

TEST(CwTwoImpulse, SingularDurationsAreReported) {
  const double n = kN400;
  const sc::Hcw hcw(n);
  const Eigen::Vector3d r0(-1000.0, 200.0, 50.0), v0 = Eigen::Vector3d::Zero();
  const Eigen::Vector3d rf(0.0, 100.0, 0.0), vf = Eigen::Vector3d::Zero();
  // The first non-trivial in-plane root of 8(1 - cos θ) = 3 θ sin θ, by bisection in (2π, 3π).
  auto f = [](double th) { return 8.0 * (1.0 - std::cos(th)) - 3.0 * th * std::sin(th); };
  double lo = 2.0 * kPi + 0.1, hi = 3.0 * kPi;
  ASSERT_LT(f(lo) * f(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(lo) * f(mid) <= 0.0 ? hi : lo) = mid;
  }
  const double th_ip = 0.5 * (lo + hi);
  std::printf("first in-plane singular transfer angle n T = %.6f rad (%.4f orbits)\n", th_ip,
              th_ip / (2.0 * kPi));
  struct Case {
    double theta;
    bool in_plane, out_of_plane;
  };
  for (const Case& c : {Case{kPi, false, true}, Case{2.0 * kPi, true, true}, Case{3.0 * kPi, false, true},
                        Case{4.0 * kPi, true, true}, Case{th_ip, true, false}}) {
    const cw::TwoImpulse tr = cw::two_impulse(hcw, r0, v0, rf, vf, c.theta / n);
    EXPECT_EQ(tr.status, cw::TransferStatus::Singular) << c.theta;
    EXPECT_EQ(tr.in_plane_singular, c.in_plane) << c.theta;
    EXPECT_EQ(tr.out_of_plane_singular, c.out_of_plane) << c.theta;
    EXPECT_LT(tr.rcond, 1e-9);
  }
  // Regular durations between them.
  for (double th : {0.5 * kPi, 1.5 * kPi, 2.5 * kPi}) {
    const cw::TwoImpulse tr = cw::two_impulse(hcw, r0, v0, rf, vf, th / n);
    EXPECT_EQ(tr.status, cw::TransferStatus::Ok) << th;
    EXPECT_FALSE(tr.in_plane_singular || tr.out_of_plane_singular);
  }
  // At n T = π a coplanar transfer is still reachable (z(T) = -z0 whatever ż0): the
  // minimum-norm choice lands, and the status still says Singular.
  const cw::TwoImpulse cop = cw::two_impulse(hcw, Eigen::Vector3d(-1000, 200, 0), v0, rf, vf, kPi / n);
  EXPECT_EQ(cop.status, cw::TransferStatus::Singular);
  EXPECT_LT(cop.position_residual_m, 1e-9);
  // ... and an out-of-plane one is not.
  const cw::TwoImpulse oop = cw::two_impulse(hcw, r0, v0, rf, vf, kPi / n);
  EXPECT_GT(oop.position_residual_m, 1.0);
  // Invalid durations and policies.
  EXPECT_EQ(cw::two_impulse(hcw, r0, v0, rf, vf, 0.0).status, cw::TransferStatus::InvalidDuration);
  EXPECT_EQ(cw::two_impulse(hcw, r0, v0, rf, vf, -5.0).status, cw::TransferStatus::InvalidDuration);
  EXPECT_EQ(cw::two_impulse(sc::Hcw(0.0), r0, v0, rf, vf, 5.0).status,
            cw::TransferStatus::InvalidDuration);
}

// ---- Gramian and minimum-energy control ---------------------------------------------------------

TEST(CwGramian, FreeSpaceClosedFormAndDiscreteLimit) {
  const double T = 40.0;
  const TranslationMatrix w = cw::controllability_gramian(sc::FreeSpace{}, T);
  TranslationMatrix ref = TranslationMatrix::Zero();
  ref.topLeftCorner<3, 3>().diagonal().setConstant(T * T * T / 3.0);
  ref.topRightCorner<3, 3>().diagonal().setConstant(T * T / 2.0);
  ref.bottomLeftCorner<3, 3>().diagonal().setConstant(T * T / 2.0);
  ref.bottomRightCorner<3, 3>().diagonal().setConstant(T);
  EXPECT_LT((w - ref).norm() / ref.norm(), 1e-14);
  // HCW: the continuous Gramian is the limit of the ZOH Gramian / h.
  const sc::Hcw hcw(kN400);
  const double Th = 1800.0;
  const TranslationMatrix wc = cw::controllability_gramian(hcw, Th);
  EXPECT_LT((wc - cw::controllability_gramian(hcw, Th, 64)).norm() / wc.norm(), 1e-14);
  double prev = 1e300;
  for (int N : {10, 100, 1000}) {
    const cw::Zoh z = cw::zoh(hcw, Th / N);
    const double e = (cw::discrete_gramian(z, N) / (Th / N) - wc).norm() / wc.norm();
    EXPECT_LT(e, prev);
    prev = e;
  }
  EXPECT_LT(prev, 1e-3);
}

TEST(CwMinEnergy, LandsExactlyUnderTheZohModel) {
  std::mt19937_64 rng(104);
  const sc::Hcw hcw(kN400);
  std::vector<Eigen::Vector3d> a(400);
  double worst = 0.0;
  for (int N : {2, 3, 10, 50, 400}) {
    for (int k = 0; k < 10; ++k) {
      const TranslationState x0 = random_state(rng, 1000.0, 1.0), xf = random_state(rng, 50.0, 0.1);
      const double T = 100.0 + 3000.0 * std::uniform_real_distribution<double>(0, 1)(rng);
      const cw::MinEnergy me = cw::min_energy_controls(hcw, x0, xf, T, N, a.data(), 400);
      ASSERT_EQ(me.status, cw::MinEnergyStatus::Ok) << "N=" << N;
      const cw::Zoh z = cw::zoh(hcw, T / N);
      TranslationState x = x0;
      double e2 = 0.0;
      for (int i = 0; i < N; ++i) {
        x = z.propagate(x, a[i]);
        e2 += a[i].squaredNorm() * (T / N);
      }
      const double err = (x - xf).norm() / (x0.norm() + xf.norm());
      worst = std::fmax(worst, err);
      EXPECT_LT(err, 1e-11) << "N=" << N;
      EXPECT_NEAR(me.energy_m2ps3 / e2, 1.0, 1e-12);
      // Piecewise-constant controls are a subset of all controls: the ZOH energy is at least
      // the continuous minimum dᵀ W⁻¹ d.
      const TranslationState d = xf - hcw.transition(T) * x0;
      const double e_cont = d.dot(cw::controllability_gramian(hcw, T).ldlt().solve(d));
      EXPECT_GE(me.energy_m2ps3, e_cont * (1.0 - 1e-9));
      if (N == 400) {
        EXPECT_LT(me.energy_m2ps3, e_cont * 1.01);
      }
    }
  }
  std::printf("min-energy ZOH landing error: worst %.2e (relative)\n", worst);
}

TEST(CwMinEnergy, IsTheMinimumAndRejectsBadInput) {
  std::mt19937_64 rng(105);
  const sc::Hcw hcw(kN400);
  const int N = 12;
  const double T = 900.0;
  const TranslationState x0 = random_state(rng, 300.0, 0.3), xf = TranslationState::Zero();
  Eigen::Vector3d a[N];
  const cw::MinEnergy me = cw::min_energy_controls(hcw, x0, xf, T, N, a, N);
  ASSERT_EQ(me.status, cw::MinEnergyStatus::Ok);
  // Any other landing sequence a + δ (δ in the null space of the reachability map) costs more.
  const cw::Zoh z = cw::zoh(hcw, T / N);
  Eigen::Matrix<double, 6, 3 * N> m;
  TranslationMatrix p = TranslationMatrix::Identity();
  for (int j = 0; j < N; ++j) {
    m.middleCols<3>(3 * (N - 1 - j)) = p * z.bd;
    p = z.ad * p;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 3 * N>> svd(m, Eigen::ComputeFullV);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 3 * N, 1> r = Eigen::Matrix<double, 3 * N, 1>::Random() * 1e-3;
    const Eigen::Matrix<double, 3 * N, 1> delta =
        svd.matrixV().rightCols<3 * N - 6>() * (svd.matrixV().rightCols<3 * N - 6>().transpose() * r);
    double e = 0.0;
    for (int i = 0; i < N; ++i) e += (a[i] + delta.segment<3>(3 * i)).squaredNorm() * (T / N);
    EXPECT_GT(e, me.energy_m2ps3);
  }
  EXPECT_EQ(cw::min_energy_controls(hcw, x0, xf, T, 1, a, N).status, cw::MinEnergyStatus::Uncontrollable);
  EXPECT_EQ(cw::min_energy_controls(hcw, x0, xf, T, N + 1, a, N).status, cw::MinEnergyStatus::InvalidInput);
  EXPECT_EQ(cw::min_energy_controls(hcw, x0, xf, 0.0, N, a, N).status, cw::MinEnergyStatus::InvalidInput);
  EXPECT_EQ(cw::min_energy_controls(sc::Hcw(), x0, xf, T, N, a, N).status,
            cw::MinEnergyStatus::InvalidInput);
}
