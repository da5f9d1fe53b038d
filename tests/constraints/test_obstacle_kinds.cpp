// Every obstacle kind against an independent brute force (brute_force.hpp), one suite run for each
// kind: the clearance certificate never exceeds the true distance (soundness), is within the
// brute force's grid error of it (tightness), agrees on contact, and the point distances of
// eq. (10) are exact. Plus the separating-axis, GJK and tree primitives on their own.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/aabb_tree.hpp"
#include "sbmpo/spacecraft/constraints/gjk.hpp"

namespace {

using namespace fixtures;
namespace g = sbmpo::spacecraft::geometry;

class ObstacleKind : public ::testing::TestWithParam<int> {};

TEST_P(ObstacleKind, ClearanceCertificateAgainstBruteForce) {
  const int kind = GetParam();
  std::mt19937 rng(100 + kind);
  const Vector3d size(1.0, 0.8, 0.6), h = 0.5 * size;
  const int grid = kind == 3 ? 20 : 40;
  const double err = brute::grid_error(h, grid);
  const int n = kind == 3 ? 200 : 1500;
  int contacts = 0, separated = 0, tight = 0;
  for (int k = 0; k < n; ++k) {
    const sc::Obstacle o = random_obstacle(kind, Vector3d::Zero(), rng);
    const sc::ObstacleField f = make_field({o}, 0.0, size);
    const brute::Pose pose = brute::random_pose(rng, 2.0);
    const double c = f.clearance(state_at(pose), 0);
    const double bf = brute::box_obstacle(h, pose, o.shape, grid);
    if (bf < 0.0) {  // an obstacle point inside the box: certain contact
      EXPECT_LT(c, 0.0) << k;
      ++contacts;
      continue;
    }
    if (c < 0.0) {  // contact claimed: the true distance is 0, so the grid comes within err
      EXPECT_LE(bf, err + 1e-9) << k << " false contact";
      ++contacts;
      continue;
    }
    ++separated;
    EXPECT_LE(c, bf + 1e-9) << k << ": certificate above the true distance";
    if (bf > err) {
      EXPECT_GE(c, bf - err - 1e-9) << k << ": certificate not tight";
    }
    if (c >= bf - err - 1e-9) ++tight;
  }
  std::printf("%s: %d poses, %d contact, %d separated (%d within the grid error %.3f m)\n",
              kind_name(kind), n, contacts, separated, tight, err);
  EXPECT_GT(contacts, n / 20);
  EXPECT_GT(separated, n / 4);
}

TEST_P(ObstacleKind, PointSignedDistanceIsExact) {
  const int kind = GetParam();
  std::mt19937 rng(200 + kind);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = kind == 3 ? 300 : 3000;
  for (int k = 0; k < n; ++k) {
    const sc::Obstacle o = random_obstacle(kind, Vector3d::Zero(), rng);
    sc::ObstacleField f = make_field({o});
    const Vector3d x(2 * u(rng), 2 * u(rng), 2 * u(rng));
    // The signed distance as eq. (10) sees it, through the geometry type itself.
    double sd = 0.0;
    std::visit(
        [&](const auto& spec) {
          using Geo = typename ob::GeometryOf<std::decay_t<decltype(spec)>>::type;
          Geo geo;
          ASSERT_EQ(Geo::build(spec, geo), nullptr);
          g::WorkMeter w;
          sd = geo.signed_distance(x, g::kInf, w);
        },
        o.shape);
    EXPECT_NEAR(sd, brute::point_obstacle(x, o.shape), 1e-9) << k;
  }
}

TEST_P(ObstacleKind, BoundsContainTheObstacle) {
  const int kind = GetParam();
  std::mt19937 rng(300 + kind);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < (kind == 3 ? 40 : 200); ++k) {
    const sc::Obstacle o = random_obstacle(kind, Vector3d(u(rng), u(rng), u(rng)), rng);
    std::visit(
        [&](const auto& spec) {
          using Geo = typename ob::GeometryOf<std::decay_t<decltype(spec)>>::type;
          Geo geo;
          ASSERT_EQ(Geo::build(spec, geo), nullptr);
          const g::Ball ball = geo.bounding_sphere();
          const g::Aabb box = geo.bounds();
          // Points sampled in a cube around the obstacle: those inside (or on) it lie in both.
          for (int i = 0; i < 2000; ++i) {
            const Vector3d x = ball.c + ball.r * Vector3d(u(rng), u(rng), u(rng)) * 1.2;
            if (brute::point_obstacle(x, o.shape) > 1e-3) continue;
            EXPECT_LE((x - ball.c).norm(), ball.r + 1e-3 + 1e-9);
            EXPECT_TRUE((x.array() >= box.lo.array() - 1e-3 - 1e-9).all() &&
                        (x.array() <= box.hi.array() + 1e-3 + 1e-9).all());
          }
        },
        o.shape);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, ObstacleKind, ::testing::Values(0, 1, 2, 3),
                         [](const ::testing::TestParamInfo<int>& i) { return kind_name(i.param); });

// ---- primitives ------------------------------------------------------------------------------

TEST(Primitives, SeparatingAxisGapDecidesBoxOverlapAndBoundsTheDistance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  int overlaps = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vector3d ha(u(rng), u(rng), u(rng)), hb(u(rng), u(rng), u(rng));
    const brute::Pose a = brute::random_pose(rng, 1.0), b = brute::random_pose(rng, 2.0);
    g::Pose pa{a.p, a.R}, pb{b.p, b.R};
    const double gap = g::box_box_sat_gap(ha, pa, hb, pb);
    const sc::Obstacle o = box(b.p, 2 * hb, Quaterniond(b.R));
    const double bf = brute::box_obstacle(ha, a, o.shape, 30);
    if (bf < 0.0) {
      EXPECT_LE(gap, 0.0);
    }
    if (gap > 0.0) {
      EXPECT_LE(gap, bf + 1e-9);
    }
    if (gap <= 0.0) {
      EXPECT_LE(bf, brute::grid_error(ha, 30) + 1e-9);
    }
    overlaps += gap <= 0.0;
  }
  EXPECT_GT(overlaps, 300);
}

TEST(Primitives, GjkLowerBoundIsValidAndConverges) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Vector3d h(u(rng), u(rng), u(rng));
    const brute::Pose a = brute::random_pose(rng, 2.5);
    const double r = u(rng), hl = u(rng);
    const g::BoxSupport boxs{h, a.p, a.R};
    const g::CylinderSupport cyl{r, hl};
    g::WorkMeter w;
    const g::GjkResult res = g::gjk_distance(boxs, cyl, a.p, g::kInf, w);
    const sc::Obstacle o = cylinder(Vector3d::Zero(), r, 2 * hl);
    const double bf = brute::box_obstacle(h, a, o.shape, 40);
    if (res.contact) {
      EXPECT_LE(bf, brute::grid_error(h, 40) + 1e-9) << k;
      continue;
    }
    EXPECT_LE(res.lower, bf + 1e-9) << k;
    EXPECT_GE(res.upper, res.lower - 1e-12);
    EXPECT_LE(res.upper - res.lower, 1e-7 + 1e-6 * res.upper) << k << " iterations " << res.iterations;
    EXPECT_LE(res.iterations, 64);
  }
  // A capped meter stops GJK early with a still-valid bound.
  const g::BoxSupport boxs{Vector3d(0.5, 0.5, 0.5), Vector3d(3, 0.2, 0.1), Eigen::Matrix3d::Identity()};
  const g::CylinderSupport cyl{1.0, 1.0};
  g::WorkMeter tiny{0, 2};
  const g::GjkResult cut = g::gjk_distance(boxs, cyl, Vector3d(1, 0, 0), g::kInf, tiny);
  EXPECT_LE(cut.lower, 1.5 - 0.0 + 1e-9);
  EXPECT_TRUE(tiny.exhausted() || cut.upper - cut.lower <= 1e-9);
}

TEST(Primitives, TreeQueriesMatchALinearScan) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-50.0, 50.0), s(0.1, 3.0);
  std::vector<g::Aabb> boxes;
  for (int i = 0; i < 5000; ++i) {
    const Vector3d c(u(rng), u(rng), u(rng)), e(s(rng), s(rng), s(rng));
    boxes.push_back({c - e, c + e});
  }
  g::AabbTree tree;
  tree.build(boxes);
  for (int q = 0; q < 200; ++q) {
    const Vector3d a(u(rng), u(rng), u(rng)), b = a + Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    const double reach = s(rng);
    std::vector<char> seen(boxes.size(), 0);
    g::WorkMeter w;
    tree.visit([&](const g::Aabb& bx) { return g::segment_hits_grown_aabb(a, b, bx, reach); },
               [&](std::uint32_t i) {
                 seen[i] = 1;
                 return true;
               },
               w);
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (g::segment_hits_grown_aabb(a, b, boxes[i], reach)) {
        EXPECT_TRUE(seen[i]) << i;
      }
    // nearest: the closest box to a point
    double best = g::kInf, lin = g::kInf;
    g::WorkMeter w2;
    tree.nearest([&](const g::Aabb& bx) { return g::point_aabb_distance(a, bx); },
                 [&](std::uint32_t i, double& bst) { bst = std::min(bst, g::point_aabb_distance(a, boxes[i])); },
                 best, w2);
    for (const auto& bx : boxes) lin = std::min(lin, g::point_aabb_distance(a, bx));
    EXPECT_DOUBLE_EQ(best, lin);
    EXPECT_LT(w2.used, 400) << "the branch and bound should visit few nodes";
  }
}

TEST(Primitives, ClosestPointOnTriangleMatchesBruteForce) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vector3d p = 2 * Vector3d(u(rng), u(rng), u(rng));
    EXPECT_NEAR(g::point_triangle_distance(p, a, b, c), brute::point_triangle(p, a, b, c), 1e-9);
  }
  // Degenerate triangles: a segment and a point.
  const Vector3d a(0, 0, 0), b(1, 0, 0);
  EXPECT_NEAR(g::point_triangle_distance(Vector3d(0.5, 1, 0), a, b, b), 1.0, 1e-12);
  EXPECT_NEAR(g::point_triangle_distance(Vector3d(0, 0, 2), a, a, a), 2.0, 1e-12);
}

}  // namespace
