// RK4 is fourth order and Euler first order: halving the step divides the global error by
// about 16 and 2 respectively, on a nonlinear ODE with a known exact solution.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "sbmpo/integrators.hpp"

namespace {
// Logistic-type ODE with a forcing control: x' = u x (1 - x); exact x(t) = 1/(1 + c e^{-u t}).
using S = Eigen::Matrix<double, 1, 1>;
const auto f = [](const S& x, double u) { return S(u * x[0] * (1.0 - x[0])); };
double exact(double x0, double u, double t) {
  const double c = (1.0 - x0) / x0;
  return 1.0 / (1.0 + c * std::exp(-u * t));
}
// Harmonic oscillator, 2 states: exact solution a rotation.
using S2 = Eigen::Vector2d;
const auto osc = [](const S2& x, double w) { return S2(x[1], -w * w * x[0]); };
}  // namespace

TEST(Integrators, Rk4IsFourthOrder) {
  const double x0 = 0.1, u = 1.3, T = 3.0;
  double prev = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int n = 8 << k;
    const S x = sbmpo::rk4(f, S(x0), u, T, n);
    const double err = std::fabs(x[0] - exact(x0, u, T));
    if (k > 0) {
      const double order = std::log2(prev / err);
      EXPECT_NEAR(order, 4.0, 0.3) << "n=" << n;
    }
    prev = err;
  }
}

TEST(Integrators, Rk4FourthOrderOnOscillator) {
  const double w = 2.0, T = 2.5;
  double prev = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int n = 10 << k;
    const S2 x = sbmpo::rk4(osc, S2(1.0, 0.0), w, T, n);
    const double err = (x - S2(std::cos(w * T), -w * std::sin(w * T))).norm();
    if (k > 0) EXPECT_NEAR(std::log2(prev / err), 4.0, 0.3);
    prev = err;
  }
}

TEST(Integrators, EulerIsFirstOrder) {
  const double x0 = 0.1, u = 1.3, T = 3.0;
  double prev = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int n = 200 << k;
    const S x = sbmpo::euler(f, S(x0), u, T, n);
    const double err = std::fabs(x[0] - exact(x0, u, T));
    if (k > 0) EXPECT_NEAR(std::log2(prev / err), 1.0, 0.1);
    prev = err;
  }
}

TEST(Integrators, PostHookRunsAfterEachSubstep) {
  int calls = 0;
  sbmpo::rk4(f, S(0.2), 1.0, 1.0, 7, [&](S&) { ++calls; });
  EXPECT_EQ(calls, 7);
}
