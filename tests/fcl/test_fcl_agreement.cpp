// FCL as the reference for every obstacle kind of ObstacleField (which never calls FCL itself):
//  - contact: the field's verdict against fcl::collide on thousands of random poses per kind;
//  - distance: its clearance against fcl::distance (libccd for spheres, boxes and meshes, FCL's
//    own GJK for cylinders, whichever FCL solver is accurate for that pair, see fcl_reference.hpp);
//  - grazing: poses a hair's breadth either side of contact, found by bisection;
//  - edges: random edges through clutter against a dense brute-force FCL sweep of the same curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../constraints/obstacle_fixtures.hpp"
#include "sbmpo/spacecraft/constraints/fcl_reference.hpp"

namespace {

using namespace fixtures;
namespace fr = sbmpo::spacecraft::fcl_reference;
namespace g = sbmpo::spacecraft::geometry;

fcl::GJKSolverType solver_for(int kind) { return kind == 2 ? fcl::GST_INDEP : fcl::GST_LIBCCD; }

g::Pose pose_of(const brute::Pose& p) { return {p.p, p.R}; }

class FclAgreement : public ::testing::TestWithParam<int> {};

TEST_P(FclAgreement, ContactAndDistanceOnRandomPoses) {
  const int kind = GetParam();
  std::mt19937 rng(500 + kind);
  const Vector3d size(1.0, 0.8, 0.6);
  const int n = 4000;
  int agree = 0, contacts = 0, compared = 0;
  double max_dev = 0.0, max_above = 0.0;
  for (int k = 0; k < n; ++k) {
    const sc::Obstacle o = random_obstacle(kind, Vector3d::Zero(), rng);
    const sc::ObstacleField f = make_field({o}, 0.0, size);
    const fr::FclObstacle ref = fr::make(o.shape);
    const brute::Pose pose = brute::random_pose(rng, 2.2);
    const double c = f.clearance(state_at(pose), 0);
    const bool fcl_contact = fr::collide(ref, size, pose_of(pose));
    agree += ((c < 0.0) == fcl_contact) ? 1 : 0;
    contacts += fcl_contact ? 1 : 0;
    if (!fcl_contact && c > 0.0) {
      const double d = fr::distance(ref, size, pose_of(pose), solver_for(kind));
      ++compared;
      max_dev = std::max(max_dev, std::fabs(c - d));
      max_above = std::max(max_above, c - d);
    }
  }
  std::printf("%s: %d random poses, %d contacts (FCL), contact verdicts agree on %d; %d distances, "
              "max |field - FCL| %.2e m, field above FCL by at most %.2e m\n",
              kind_name(kind), n, contacts, agree, compared, max_dev, max_above);
  EXPECT_EQ(agree, n);
  EXPECT_GT(contacts, n / 30);
  EXPECT_LT(max_dev, 1e-5);
  EXPECT_LT(max_above, 1e-6);
}

// Poses either side of contact: translate the box along a random direction until the field's
// certificate changes sign (bisection to 1e-12 m), then step out and in by 1e-3 ... 1e-6 m.
TEST_P(FclAgreement, GrazingPoses) {
  const int kind = GetParam();
  std::mt19937 rng(600 + kind);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d size(1.0, 0.8, 0.6);
  int cases = 0, agree = 0, total = 0;
  for (int k = 0; k < 300; ++k) {
    const sc::Obstacle o = random_obstacle(kind, Vector3d::Zero(), rng);
    const sc::ObstacleField f = make_field({o}, 0.0, size);
    const fr::FclObstacle ref = fr::make(o.shape);
    brute::Pose pose = brute::random_pose(rng, 0.0);
    const Vector3d dir = Vector3d(u(rng), u(rng), u(rng)).normalized();
    double in = 0.0, out = 6.0;  // the box at the obstacle's centre region overlaps (mostly)
    pose.p = in * dir;
    if (f.clearance(state_at(pose), 0) >= 0.0) continue;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (in + out);
      pose.p = mid * dir;
      (f.clearance(state_at(pose), 0) < 0.0 ? in : out) = mid;
    }
    ++cases;
    for (double eps : {1e-3, 1e-4, 1e-5, 1e-6}) {
      for (double side : {-1.0, 1.0}) {
        pose.p = (side < 0 ? in - eps : out + eps) * dir;
        const bool fcl_contact = fr::collide(ref, size, pose_of(pose));
        const bool field_contact = f.clearance(state_at(pose), 0) < 0.0;
        ++total;
        agree += (fcl_contact == field_contact) ? 1 : 0;
        if (eps >= 1e-5) {
          EXPECT_EQ(fcl_contact, field_contact) << kind_name(kind) << " case " << k << " eps " << eps;
        }
      }
    }
  }
  std::printf("%s grazing: %d contact boundaries, FCL agrees on %d of %d poses 1e-3..1e-6 m either side\n",
              kind_name(kind), cases, agree, total);
  EXPECT_GT(cases, 150);  // meshes: a box inside a closed mesh does not touch it (a surface)
}

INSTANTIATE_TEST_SUITE_P(Kinds, FclAgreement, ::testing::Values(0, 1, 2, 3),
                         [](const ::testing::TestParamInfo<int>& i) { return kind_name(i.param); });

// ---- edges -----------------------------------------------------------------------------------

// The smallest FCL distance between the box and any obstacle over poses of `curve` no point of
// the box moves more than `step_m` between.
double fcl_sweep(const std::vector<sc::Obstacle>& obs, const std::vector<fr::FclObstacle>& ref, const Vector3d& size,
                 const sc::EdgeCurve& curve, double step_m) {
  const double rho = 0.5 * size.norm();
  const int n = std::max(2, static_cast<int>(std::ceil(curve.motion(rho) / step_m)));
  double best = 1e300;
  for (int k = 0; k <= n; ++k) {
    const g::Pose pose = curve.pose(static_cast<double>(k) / n);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const int kind = static_cast<int>(obs[i].shape.index());
      const double d = fr::collide(ref[i], size, pose) ? -1.0 : fr::distance(ref[i], size, pose, solver_for(kind));
      best = std::min(best, d);
    }
  }
  return best;
}

// Random edges through clutter of every kind. The field's guarantee brackets it between two
// brute-force sweeps of the same reference curve: a pose closer than margin - tol anywhere
// forces a rejection, and a rejection always has a pose closer than margin + deviation + tol.
TEST(FclAgreementEdges, RandomEdgesAgainstABruteForceSweep) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double margin = 0.2, tol = 0.02, dt = 2.0;
  const Vector3d size(1.0, 0.8, 0.6);
  std::vector<sc::Obstacle> obs;
  for (int i = 0; i < 32; ++i) {
    sc::Obstacle o = random_obstacle(i % 4, Vector3d(5 * u(rng), 5 * u(rng), 5 * u(rng)), rng);
    if (i % 8 == 1) o = box(Vector3d(5 * u(rng), 5 * u(rng), 5 * u(rng)), Vector3d(0.01, 2, 1.5),
                            Quaterniond(brute::rotation(brute::random_quaternion(rng))));  // 1 cm plates
    obs.push_back(o);
  }
  std::vector<fr::FclObstacle> ref;
  for (const auto& o : obs) ref.push_back(fr::make(o.shape));
  sc::ObstacleFieldOptions opt;
  opt.spacecraft.size_m = size;
  opt.clearance_margin_m = margin;
  opt.edge_tolerance_m = tol;
  sc::ObstacleField f;
  ASSERT_FALSE(f.build(obs, opt));
  const sc::MotionBounds mb = sc::MotionBounds::of(opt.spacecraft);
  int total = 0, rejected = 0, exact = 0;
  for (int e = 0; e < 300; ++e) {
    const Vector3d p0(5 * u(rng), 5 * u(rng), 5 * u(rng)), v0(u(rng), u(rng), u(rng));
    const Vector3d v1 = v0 + 0.3 * Vector3d(u(rng), u(rng), u(rng));
    const Quaterniond q0(brute::rotation(brute::random_quaternion(rng)));
    const Quaterniond q1 = q0 * about(Vector3d(u(rng), u(rng), u(rng)), 45.0 * u(rng));
    const sc::State a = make_state(p0, v0, q0), b = make_state(p0 + 0.5 * dt * (v0 + v1), v1, q1);
    if (!f.state_valid(a)) continue;  // the planner only expands valid states
    ++total;
    const bool ok = f.edge_valid(a, b, dt);
    rejected += ok ? 0 : 1;
    sc::EdgeCurve curve;
    ASSERT_TRUE(curve.init(a, b, dt, mb.max_torque_Nm, mb.max_accel_mps2, mb));
    const double w = curve.deviation(0.5 * size.norm());
    const double bf = fcl_sweep(obs, ref, size, curve, tol / 2);
    if (bf < margin - tol) {
      EXPECT_FALSE(ok) << "edge " << e << " accepted with FCL clearance " << bf;
    }
    if (!ok) {
      EXPECT_LT(bf, margin + w + tol) << "edge " << e << " rejected without a witness";
    }
    exact += ((bf >= margin) == ok) ? 1 : 0;
  }
  std::printf("random edges: %d checked, %d rejected, %d agree exactly with FCL at the margin\n", total, rejected, exact);
  EXPECT_GT(total, 150);
  EXPECT_GT(rejected, total / 10);
  EXPECT_LT(rejected, total - total / 10);
  EXPECT_GE(exact, total * 95 / 100);
  EXPECT_EQ(f.stats().work_limit_rejections, 0u);
}

}  // namespace
