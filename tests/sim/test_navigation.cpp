// Gauss-Markov navigation (sim/navigation.hpp), statistically, with fixed seeds: the stationary
// variance, the autocorrelation exp(-lag / tau) at regular and irregular sampling, white noise at
// tau = 0, the per-run bias, reproducibility, and the estimate built from the error. The
// tolerances are 5 standard errors of each estimator (given in each test), so a correct process
// fails with probability below 1e-6 per check, and these seeds are fixed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sbmpo/spacecraft/sim/navigation.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

sim::NavigationOptions nav(double tau_s, bool bias = false) {
  sim::NavigationOptions o;
  o.position_m = 2.0;
  o.velocity_mps = 0.01;
  o.attitude_rad = 1e-3;
  o.angular_velocity_radps = 1e-4;
  o.set_correlation_s(tau_s);
  o.bias = bias;
  return o;
}

sc::State rest() {
  sc::State x = sc::State::Zero();
  x[sc::kQuat] = 1.0;
  return x;
}

//! Sample autocorrelation at `lag` (the series' own mean and variance).
double autocorrelation(const std::vector<double>& v, int lag) {
  const std::size_t n = v.size();
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(n);
  double c0 = 0.0, ck = 0.0;
  for (std::size_t i = 0; i < n; ++i) c0 += (v[i] - m) * (v[i] - m);
  for (std::size_t i = 0; i + static_cast<std::size_t>(lag) < n; ++i)
    ck += (v[i] - m) * (v[i + static_cast<std::size_t>(lag)] - m);
  return ck / c0;
}

//! Bartlett's standard error of the lag-k autocorrelation of an AR(1) with coefficient phi.
double bartlett_se(double phi, int k, std::size_t n) {
  const double p2 = phi * phi, p2k = std::pow(phi, 2.0 * k);
  const double v = (1.0 + p2) * (1.0 - p2k) / (1.0 - p2) - 2.0 * k * p2k;
  return std::sqrt(v / static_cast<double>(n));
}

}  // namespace

// sigma = 2 m, tau = 10 s, sampled at 1 s: phi = exp(-0.1). The sample variance of an AR(1) has
// the standard error sigma^2 sqrt(2 (1 + phi^2) / ((1 - phi^2) N)) (1 % here).
TEST(GaussMarkov, StationaryVarianceAndAutocorrelation) {
  sim::GaussMarkovNavigation g(nav(10.0), 2024);
  const std::size_t n = 200000;
  std::vector<double> x(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = g.sample(static_cast<double>(i));
    x[i] = e[0];   // position, x axis
    w[i] = e[10];  // body rate, y axis
  }
  const double phi = std::exp(-0.1);
  const double se_var = std::sqrt(2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * n));
  double s2 = 0.0, r2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s2 += x[i] * x[i];
    r2 += w[i] * w[i];
  }
  EXPECT_NEAR(s2 / n / 4.0, 1.0, 5.0 * se_var);
  EXPECT_NEAR(r2 / n / 1e-8, 1.0, 5.0 * se_var);
  for (int lag : {1, 5, 10, 30}) {
    EXPECT_NEAR(autocorrelation(x, lag), std::pow(phi, lag), 5.0 * bartlett_se(phi, lag, n)) << lag;
    EXPECT_NEAR(autocorrelation(w, lag), std::pow(phi, lag), 5.0 * bartlett_se(phi, lag, n)) << lag;
  }
  // The channels are independent: position x against position y at lag 0 (standard error
  // about sqrt((1 + phi^2) / ((1 - phi^2) N)) for two independent AR(1)s).
  sim::GaussMarkovNavigation h(nav(10.0), 7);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = h.sample(static_cast<double>(i));
    sxy += e[0] * e[1];
    sxx += e[0] * e[0];
    syy += e[1] * e[1];
  }
  EXPECT_LT(std::fabs(sxy / std::sqrt(sxx * syy)), 5.0 * std::sqrt((1.0 + phi * phi) / ((1.0 - phi * phi) * n)));
}

// The exact discretisation holds for any spacing: alternating gaps of 0.5 s and 4 s keep the
// variance and give the lag correlations exp(-0.5/tau) and exp(-4/tau).
TEST(GaussMarkov, IrregularSamplingKeepsTheLaw) {
  const double tau = 3.0;
  sim::GaussMarkovNavigation g(nav(tau), 99);
  const std::size_t n = 100000;  // pairs
  double t = 0.0, ss = 0.0, short_xy = 0.0, long_xy = 0.0;
  double prev = g.sample(t)[3] / 0.01;
  for (std::size_t i = 0; i < n; ++i) {
    t += 0.5;
    const double a = g.sample(t)[3] / 0.01;  // velocity x, in sigmas
    t += 4.0;
    const double b = g.sample(t)[3] / 0.01;
    short_xy += prev * a;
    long_xy += a * b;
    ss += a * a + b * b;
    prev = b;
  }
  // The samples are correlated: the sum of squared correlations over all lags is about
  // 1 + 2 (0.393 + 0.050 + 0.020 + ...) = 1.93 (lag 1 alternates rho = 0.846 and 0.264), which
  // inflates the independent-sample standard error by sqrt(1.93) = 1.39 < 1.5.
  EXPECT_NEAR(ss / (2.0 * n), 1.0, 5.0 * std::sqrt(2.0 / (2.0 * n)) * 1.5);
  const double ps = std::exp(-0.5 / tau), pl = std::exp(-4.0 / tau);
  // Standard error of a mean product of unit-variance correlated normals: sqrt((1 + rho^2) / n)
  // for independent pairs; neighbouring pairs share a sample and are correlated (at most
  // rho_s rho_l = 0.22 between products), inflating it by less than 1.3.
  EXPECT_NEAR(short_xy / n, ps, 5.0 * std::sqrt((1.0 + ps * ps) / n) * 1.3);
  EXPECT_NEAR(long_xy / n, pl, 5.0 * std::sqrt((1.0 + pl * pl) / n) * 1.3);
  // Two calls at the same time see the same error.
  const double again = g.sample(t)[3] / 0.01;
  EXPECT_EQ(again, prev);
}

TEST(GaussMarkov, ZeroCorrelationTimeIsWhite) {
  sim::GaussMarkovNavigation g(nav(0.0), 5);
  const std::size_t n = 100000;
  std::vector<double> x(n);
  double s2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = g.sample(0.1 * i)[6] / 1e-3;  // attitude, in sigmas
    s2 += x[i] * x[i];
  }
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_LT(std::fabs(autocorrelation(x, 1)), 5.0 / std::sqrt(static_cast<double>(n)));
  // An infinite correlation time is a constant.
  sim::GaussMarkovNavigation c(nav(std::numeric_limits<double>::infinity()), 5);
  const double first = c.sample(0.0)[0];
  EXPECT_EQ(c.sample(1e6)[0], first);
}

// The bias: constant within a run, N(0, sigma^2) across runs; the total error then has variance
// 2 sigma^2 across runs (at any one time). 4000 runs: standard error sqrt(2 / 4000) = 2.2 %.
TEST(GaussMarkov, PerRunBias) {
  const int runs = 4000;
  double bs = 0.0, bs2 = 0.0, es2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    sim::GaussMarkovNavigation g(nav(60.0, true), sc::run_seed(11, static_cast<std::uint64_t>(r)));
    const double b = g.bias()[1];
    for (int k = 0; k < 20; ++k) g.sample(10.0 * k);
    EXPECT_EQ(g.bias()[1], b);
    bs += b / 2.0;
    bs2 += (b / 2.0) * (b / 2.0);
    es2 += (g.error()[1] / 2.0) * (g.error()[1] / 2.0);
  }
  EXPECT_NEAR(bs / runs, 0.0, 5.0 / std::sqrt(static_cast<double>(runs)));
  EXPECT_NEAR(bs2 / runs, 1.0, 5.0 * std::sqrt(2.0 / runs));
  EXPECT_NEAR(es2 / runs, 2.0, 5.0 * 2.0 * std::sqrt(2.0 / runs));
  // Without the bias option the bias is zero, and the Gauss-Markov part is the same sequence.
  sim::GaussMarkovNavigation with(nav(60.0, true), 3), without(nav(60.0, false), 3);
  EXPECT_EQ(without.bias(), sim::NavigationError::Zero());
  for (int k = 0; k < 5; ++k)
    EXPECT_LT((with.sample(k) - with.bias() - without.sample(k)).norm(), 1e-15);
}

TEST(GaussMarkov, EstimateAndReproducibility) {
  sim::GaussMarkovNavigation a(nav(30.0, true), 77), b(nav(30.0, true), 77), c(nav(30.0, true), 78);
  sc::State truth = rest();
  truth.segment<3>(sc::kPos) = Eigen::Vector3d(10.0, -20.0, 5.0);
  truth.segment<4>(sc::kQuat) = sc::quat_from_euler_zyx_rad(0.3, 0.2, -0.1);
  bool differs = false;
  for (int k = 0; k < 10; ++k) {
    const sc::State ea = a.estimate(truth, 2.0 * k), eb = b.estimate(truth, 2.0 * k), ec = c.estimate(truth, 2.0 * k);
    EXPECT_EQ(ea, eb);
    differs = differs || ea != ec;
    const sim::NavigationError& e = a.error();
    EXPECT_LT((ea.segment<3>(sc::kPos) - truth.segment<3>(sc::kPos) - e.segment<3>(0)).norm(), 1e-12);
    EXPECT_LT((ea.segment<3>(sc::kVel) - truth.segment<3>(sc::kVel) - e.segment<3>(3)).norm(), 1e-15);
    EXPECT_NEAR(sc::attitude_angle_rad(ea.segment<4>(sc::kQuat), truth.segment<4>(sc::kQuat)), e.segment<3>(6).norm(), 1e-12);
    EXPECT_LT((ea.segment<3>(sc::kOmega) - truth.segment<3>(sc::kOmega) - e.segment<3>(9)).norm(), 1e-18);
  }
  EXPECT_TRUE(differs);
  a.reset(77);
  sim::GaussMarkovNavigation d(nav(30.0, true), 77);
  EXPECT_EQ(a.estimate(truth, 0.0), d.estimate(truth, 0.0));
  // Zero sigmas: the truth itself.
  sim::GaussMarkovNavigation z(sim::NavigationOptions{}, 1);
  EXPECT_EQ(z.estimate(truth, 0.0), truth);
  // Settings.
  sim::NavigationOptions o = nav(10.0);
  o.velocity_mps = -1.0;
  EXPECT_STREQ(o.validate(), "closed_loop.dispersions.navigation_velocity_mps");
  o = nav(-1.0);
  EXPECT_STREQ(o.validate(), "closed_loop.dispersions.navigation_correlation_s");
  EXPECT_EQ(nav(10.0).validate(), nullptr);
}

// tau = 0 without a bias is today's white-noise navigation (flight/navigation.hpp) bit for bit:
// the same draws from the same stream in the same order; the bias comes from its own generator,
// so turning it on shifts no process draw.
TEST(GaussMarkov, WhiteWithoutBiasIsTheDefaultNavigationBitForBit) {
  const sim::NavigationOptions o = nav(0.0);
  const sc::StateSigmas s{o.position_m, o.velocity_mps, o.attitude_rad, o.angular_velocity_radps};
  for (std::uint64_t seed : {std::uint64_t{3}, sc::stream_seed(sc::run_seed(1, 4), sc::RandomStream::Navigation)}) {
    sim::GaussMarkovNavigation g(o, 99);
    sc::WhiteNoiseNavigation w(s);
    g.reset(seed);
    w.reset(seed);
    sc::State truth = rest();
    for (int k = 0; k < 50; ++k) {
      truth[sc::kPos] = 0.5 * k;
      EXPECT_EQ(g.estimate(truth, 1.0 * k), w.estimate(truth, 1.0 * k)) << k;
    }
  }
}

// Range scaling: the position and velocity errors (process and bias) are k(rho) times the
// unscaled ones, k = min(1, max(floor, rho / reference)) at the true range rho; the attitude and
// rate errors are not scaled; the draws are the same as without scaling (the same seed gives the
// unscaled error times k, exactly).
TEST(GaussMarkov, RangeScaledErrors) {
  sim::NavigationOptions o = nav(60.0, true);
  o.range_reference_m = 30.0;
  o.range_floor = 0.1;
  EXPECT_EQ(o.range_scale(60.0), 1.0);
  EXPECT_EQ(o.range_scale(30.0), 1.0);
  EXPECT_DOUBLE_EQ(o.range_scale(15.0), 0.5);
  EXPECT_DOUBLE_EQ(o.range_scale(1.0), 0.1);
  EXPECT_DOUBLE_EQ(o.range_scale(0.0), 0.1);
  EXPECT_EQ(nav(60.0, true).range_scale(1.0), 1.0);  // off by default
  for (const double rho : {200.0, 30.0, 12.0, 2.0, 0.5}) {
    SCOPED_TRACE(rho);
    sim::GaussMarkovNavigation scaled(o, 41), plain(nav(60.0, true), 41);
    sc::State truth = rest();
    truth.segment<3>(sc::kPos) = Eigen::Vector3d(0.0, rho, 0.0);
    const double k = std::fmin(1.0, std::fmax(0.1, rho / 30.0));
    for (int step = 0; step < 5; ++step) {
      const sc::State es = scaled.estimate(truth, 10.0 * step), ep = plain.estimate(truth, 10.0 * step);
      const sim::NavigationError& e = scaled.error();
      const sim::NavigationError& p = plain.error();
      EXPECT_LT((e.head<6>() - k * p.head<6>()).norm(), 1e-15 * (1.0 + p.head<6>().norm()));
      EXPECT_EQ(e.tail<6>(), p.tail<6>());
      EXPECT_LT((es.segment<3>(sc::kPos) - truth.segment<3>(sc::kPos) - e.segment<3>(0)).norm(), 1e-12);
      EXPECT_EQ(es.segment<4>(sc::kQuat), ep.segment<4>(sc::kQuat));
      EXPECT_NE(p.segment<3>(0).norm(), 0.0);
    }
  }
  // Settings.
  o.range_floor = 1.5;
  EXPECT_STREQ(o.validate(), "closed_loop.dispersions.navigation_range_floor");
  o.range_floor = 0.1;
  o.range_reference_m = -1.0;
  EXPECT_STREQ(o.validate(), "closed_loop.dispersions.navigation_range_reference_m");
  o.range_reference_m = 30.0;
  EXPECT_EQ(o.validate(), nullptr);
}
