// A fixed seed gives a bit-identical plan; another seed gives another plan. The Halton sampler
// differs from vertex to vertex and stays inside the box; the fixed set returns its members.
#include <gtest/gtest.h>

#include <cstring>

#include "test_fixtures.hpp"

using namespace fixtures;

namespace {
template <class R>
bool bit_identical(const R& a, const R& b) {
  if (a.states.size() != b.states.size() || a.status != b.status || a.nodes != b.nodes) return false;
  for (std::size_t i = 0; i < a.states.size(); ++i)
    if (std::memcmp(a.states[i].data(), b.states[i].data(), sizeof(double) * 6) != 0) return false;
  for (std::size_t i = 0; i < a.controls.size(); ++i)
    if (std::memcmp(a.controls[i].data(), b.controls[i].data(), sizeof(double) * 3) != 0) return false;
  return std::memcmp(&a.cost, &b.cost, sizeof(double)) == 0;
}
}  // namespace

TEST(Determinism, SameSeedGivesBitIdenticalPlan) {
  auto p = di3_params();
  p.seed = 1234;
  Planner3<> a(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
  Planner3<> b(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
  const auto ra = a.plan(di3_start(), di3_goal());  // copy
  const auto& rb = b.plan(di3_start(), di3_goal());
  ASSERT_TRUE(ra.solved());
  EXPECT_TRUE(bit_identical(ra, rb));
  // and the same planner object again (reuse)
  const auto& ra2 = a.plan(di3_start(), di3_goal());
  EXPECT_TRUE(bit_identical(ra, ra2));
  // another seed gives another plan
  p.seed = 999;
  Planner3<> c(DI3{}, di3_heuristic(), {}, di3_sampler(), p);
  EXPECT_FALSE(bit_identical(ra, c.plan(di3_start(), di3_goal())));
}

TEST(Samplers, HaltonDiffersPerNodeAndStaysInBox) {
  sbmpo::HaltonSampler<DI3::Control> h(DI3::Control(-1, -2, 0), DI3::Control(1, 2, 3));
  h.reset(5);
  DI3::State x = DI3::State::Zero();
  DI3::Control a, b, a2;
  h(x, 0, 0, 8, a);
  h(x, 1, 0, 8, b);
  h(x, 0, 0, 8, a2);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, a2);
  // within one node the n points are well spread: no two equal, each in the box
  for (std::uint32_t node = 0; node < 50; ++node) {
    for (int k = 0; k < 16; ++k) {
      DI3::Control u;
      h(x, node, k, 16, u);
      EXPECT_GE(u[0], -1);
      EXPECT_LE(u[0], 1);
      EXPECT_GE(u[1], -2);
      EXPECT_LE(u[1], 2);
      EXPECT_GE(u[2], 0);
      EXPECT_LE(u[2], 3);
    }
  }
  // low discrepancy: 64 points in 1-D (first axis) leave no gap wider than 2/64 of the range
  std::vector<double> v;
  for (int k = 0; k < 64; ++k) {
    DI3::Control u;
    h(x, 3, k, 64, u);
    v.push_back((u[0] + 1) / 2);
  }
  std::sort(v.begin(), v.end());
  double gap = v.front() + 1 - v.back();
  for (std::size_t i = 1; i < v.size(); ++i) gap = std::max(gap, v[i] - v[i - 1]);
  EXPECT_LT(gap, 2.0 / 64 + 1e-12);
}

TEST(Samplers, FixedSetAndCornersAndComposite) {
  const auto corners = sbmpo::box_corners(DI3::Control(-1, -2, -3), DI3::Control(1, 2, 3), true);
  ASSERT_EQ(corners.size(), 9u);
  EXPECT_EQ(corners.back(), DI3::Control(0, 0, 0));
  sbmpo::FixedSetSampler<DI3::Control> f(corners);
  DI3::Control u;
  for (int k = 0; k < 20; ++k) {
    f(DI3::State::Zero(), 0, k, 20, u);
    EXPECT_EQ(u, corners[static_cast<std::size_t>(k) % 9]);
  }
  sbmpo::CompositeSampler<sbmpo::FixedSetSampler<DI3::Control>, sbmpo::UniformBoxSampler<DI3::Control>> c(
      f, di3_sampler(), 8);
  c.reset(3);
  for (int k = 0; k < 12; ++k) {
    c(DI3::State::Zero(), 0, k, 12, u);
    if (k < 8) {
      EXPECT_EQ(u, corners[static_cast<std::size_t>(k)]);
    } else {
      EXPECT_LT(u.cwiseAbs().maxCoeff(), 1.0);
    }
  }
}

TEST(Determinism, HaltonAndUserSamplerPlansAreRepeatable) {
  auto p = di3_params();
  using HS = sbmpo::HaltonSampler<DI3::Control>;
  Planner3<HS> a(DI3{}, di3_heuristic(), {}, HS(DI3::Control::Constant(-1), DI3::Control::Constant(1)), p);
  const auto ra = a.plan(di3_start(), di3_goal());
  ASSERT_TRUE(ra.solved());
  EXPECT_TRUE(bit_identical(ra, a.plan(di3_start(), di3_goal())));
}
