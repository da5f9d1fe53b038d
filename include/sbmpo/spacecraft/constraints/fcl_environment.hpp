#pragma once
//! @file fcl_environment.hpp
//! Obstacle field for the spacecraft model: the collision Checker of `SpacecraftModel<Checker>`.
//!
//! `FclEnvironment` holds obstacles posed in the target frame T and answers, for the chaser's
//! real box (edge lengths `spacecraft_size_m` along the body axes, placed at r_T with attitude
//! q body->target of each state, see state.hpp):
//! @code
//!   bool state_valid(const State& x) const noexcept;                          // start / goal
//!   bool edge_valid(const State& from, const State& to, double dt_s) const noexcept; // an edge
//! @endcode
//!
//! ### Obstacles (all in the target frame; attitudes are obstacle->target quaternions)
//! - sphere: centre, radius. Decided analytically (exact box-sphere distance), never by FCL.
//! - box: centre, edge lengths, attitude. Decided by an exact separating-axis test (the same
//!   answer as FCL's box-box test, without its allocation on contact); an fcl::Box is kept too.
//! - cylinder: centre, radius, length, attitude. The axis is the obstacle's local z axis
//!   (FCL's convention), and the centre is the middle of the axis.
//! - triangle mesh: binary/ASCII STL or OBJ (mesh_io.hpp), position, attitude, uniform scale;
//!   an fcl::BVHModel<OBBRSS>. A mesh is a surface: a box lying entirely inside a closed mesh
//!   does not touch it and is not detected. Edges are checked continuously, so a path can never
//!   enter a mesh from outside undetected; only a start state already inside goes unnoticed.
//!
//! ### Clearance margin
//! A pose is valid when the box keeps `clearance_margin_m` (m, >= 0) from every obstacle.
//! Spheres: exact Euclidean distance between box and sphere >= margin. Boxes, cylinders and
//! meshes: no contact between the obstacle and the spacecraft box *inflated* by the margin on
//! every side (edge lengths + 2 margin; separating axes for boxes, FCL for the others). The
//! inflated box contains every point within the margin of the real box, so an accepted pose always
//! has Euclidean clearance >= margin; near the box's edges and corners the test is conservative (it
//! can reject clearances up to sqrt(3) margin). FCL's libccd distance is not used for decisions: it
//! is known to overestimate box-box distances (fcl issue #508), which would accept poses that are
//! too close.
//!
//! ### Edge guarantee
//! The edge between two planner states is the RK4 arc of one planning step. It is checked as
//! the cubic Hermite curve that matches r and v at both ends (exact when the target-frame
//! acceleration is constant over the step, which holds for body-fixed thrust while the attitude
//! changes little), with the attitude slerped from q_from to q_to (the geodesic; exact for a
//! constant-axis rotation). With dt of a few seconds and speeds below a few m/s the difference
//! to the real arc is millimetres. A model that keeps its RK4 sub-step states can call
//! `edge_valid(x_k, x_k+1, h)` on each sub-step instead, to check the arc piecewise. With
//! dt_s <= 0 (or not finite) the curve is the straight segment between the two positions.
//!
//! Along that curve, with tol = `edge_tolerance_m`:
//! - both end poses are checked exactly at the margin (as in `state_valid`);
//! - everywhere in between the box's Euclidean clearance is >= margin - tol;
//! - a rejection always has a witness: a pose on the curve that violates the margin.
//! No obstacle can be skipped, however thin and however fast the box moves (no tunnelling).
//! It works by bounding motion: D = max |dP/ds| + theta * (half diagonal) bounds how far any
//! point of the box moves per unit of the curve parameter s in [0, 1] (|dP/ds| from the Bezier
//! hull of the Hermite curve, theta the slerp angle).
//! - Spheres: conservative advancement. At s the exact clearance c gives a safe step
//!   max(c - margin, tol) / D.
//! - Boxes, cylinders, meshes: interval bisection. The box at the middle of a span of half-length
//! e/D (in
//!   metres of motion: e), inflated by margin + e, covers every pose of the span; if it is free
//!   the span is, if not the span is split, down to e <= tol.
//! An edge is accepted only if every span closes. The cost adapts: a pose far from an obstacle
//! settles the whole edge in one test, only grazing contact needs many. An edge that would need
//! more than 2^20 steps near one sphere, or more than 60 levels of bisection, is rejected.
//!
//! ### Broad phase (why it is fast)
//! The Hermite curve lies within `dev` of its chord (the Bezier control points' distance from
//! the chord), so the box stays within (half diagonal + dev) of the chord. An obstacle whose
//! bounding sphere is farther than that plus the margin from the chord segment is dismissed
//! with one point-segment distance. Obstacles that pass go to the exact tests above. Boxes,
//! cylinders and meshes are also tried with an analytic point-to-shape distance before FCL.
//!
//! ### Imminent collision (eq. 10)
//! With `imminent_collision_decel_mps2` = a > 0, `edge_valid` also rejects an end state whose
//! velocity component toward its nearest obstacle exceeds sqrt(2 a d) (see
//! imminent_collision.hpp). d is `nearest_obstacle_box(state, dir)`: exact box-sphere distance for
//! spheres; for boxes and cylinders the centre-to-surface distance minus the box's extent along
//! that direction (a lower bound of the box distance, exact for face-on contact); for meshes the
//! centre-to-surface distance minus the half diagonal (`nearest_obstacle_box(state, dir)`).
//! `state_valid` never applies eq. (10), so a start state is judged by its geometry only. a <= 0
//! turns it off.
//!
//! ### Threads and allocation
//! After the obstacles are added the object is read-only: every const member can be called
//! from several threads at once. With spheres and boxes only, `state_valid` and `edge_valid`
//! never allocate and never call FCL (tested). Cylinders and meshes go to FCL, which reuses a
//! thread_local result buffer, but FCL's libccd back end makes small temporary allocations
//! inside GJK (box-cylinder pairs, box-triangle tests). There are no counters.
//! The add_* functions and `set_options` are not thread-safe against concurrent readers.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/imminent_collision.hpp"
#include "sbmpo/io/mesh_io.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Configuration of an `FclEnvironment`. Units in the names.
struct FclEnvironmentOptions {
  //! Edge lengths of the spacecraft box along body x, y, z (m). Table 2: a 1 m cube.
  Eigen::Vector3d spacecraft_size_m{1.0, 1.0, 1.0};
  //! Minimum clearance between the box and any obstacle (m, >= 0).
  double clearance_margin_m = 0.0;
  //! Slack allowed *between* checked poses of an edge (m, > 0); see the edge guarantee.
  double edge_tolerance_m = 0.01;
  //! Deceleration `a` of eq. (10) (m/s^2); <= 0 turns imminent-collision rejection off.
  double imminent_collision_decel_mps2 = 0.0;
};

namespace detail::fcl_env {

struct Ball {
  Eigen::Vector3d c;  // centre, target frame
  double r;           // radius
};

//! Sphere obstacles as a structure of arrays, so the broad-phase loop streams plain doubles.
struct SphereSet {
  std::vector<double> x, y, z, r;
  std::size_t size() const noexcept { return r.size(); }
  Ball ball(std::size_t i) const noexcept { return {Eigen::Vector3d(x[i], y[i], z[i]), r[i]}; }
  void push_back(const Eigen::Vector3d& c, double radius) {
    x.reserve(x.size() + 1);  // all four grow together or none does (strong guarantee)
    y.reserve(y.size() + 1);
    z.reserve(z.size() + 1);
    r.reserve(r.size() + 1);
    x.push_back(c.x());
    y.push_back(c.y());
    z.push_back(c.z());
    r.push_back(radius);
  }
  void clear() noexcept {
    x.clear();
    y.clear();
    z.clear();
    r.clear();
  }
};

//! A rigid placement of the spacecraft box: centre and body->target rotation.
struct Pose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};

inline bool make_unit(const Eigen::Vector4d& wxyz, Eigen::Quaterniond& q) noexcept {
  const double n2 = wxyz.squaredNorm();
  if (!(n2 > 1e-12) || !std::isfinite(n2)) return false;
  q = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  q.coeffs() /= std::sqrt(n2);
  return true;
}

inline double point_segment_dist2(const Eigen::Vector3d& c, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& ab, double inv_ab2) noexcept {
  const Eigen::Vector3d ac = c - a;
  const double t = std::clamp(ac.dot(ab) * inv_ab2, 0.0, 1.0);
  return (ac - t * ab).squaredNorm();
}

//! The checked edge: cubic Hermite position (as a Bezier curve) and slerped attitude.
struct EdgePath {
  Eigen::Vector3d p0, p1, p2, p3;  // Bezier control points
  Eigen::Vector3d ab;              // chord p3 - p0
  double inv_ab2 = 0.0;            // 1 / |ab|^2 (0 for a zero chord)
  double dev = 0.0;                // max distance of the curve from the chord segment
  double speed = 0.0;              // bound on |dP/ds|
  Eigen::Quaterniond q0, q1;       // end attitudes, q1 on q0's hemisphere
  double theta = 0.0;              // slerp angle (rad)
  bool attitude_ready = false;

  //! Positions and broad-phase data. False for non-finite input.
  //! dev bounds the distance of P1 and P2 from the chord by their distance to the chord points
  //! at 1/3 and 2/3: |dt v_from - ab| / 3 and |dt v_to - ab| / 3 (zero for uniform motion).
  bool init(const State& from, const State& to, double dt_s) noexcept {
    p0 = from.segment<3>(kPos);
    p3 = to.segment<3>(kPos);
    ab = p3 - p0;
    if (std::isfinite(dt_s) && dt_s > 0.0) {
      const Eigen::Vector3d da = dt_s * from.segment<3>(kVel);
      const Eigen::Vector3d db = dt_s * to.segment<3>(kVel);
      p1 = p0 + da / 3.0;
      p2 = p3 - db / 3.0;
      dev = std::sqrt(std::max((da - ab).squaredNorm(), (db - ab).squaredNorm())) / 3.0;
    } else {
      p1 = p0;
      p2 = p3;
      dev = 0.0;
    }
    const double ab2 = ab.squaredNorm();
    inv_ab2 = ab2 > 0.0 ? 1.0 / ab2 : 0.0;
    attitude_ready = false;
    return std::isfinite(dev) && std::isfinite(ab2);  // NaN/inf anywhere propagates here
  }

  //! The data needed by the exact tests: end attitudes, slerp angle, speed bound.
  bool init_attitude(const State& from, const State& to) noexcept {
    speed = 3.0 * std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p3 - p2).norm()});
    if (!make_unit(from.segment<4>(kQuat), q0) || !make_unit(to.segment<4>(kQuat), q1)) {
      return false;
    }
    double d = q0.dot(q1);
    if (d < 0.0) {
      q1.coeffs() = -q1.coeffs();
      d = -d;
    }
    theta = 2.0 * std::acos(std::min(d, 1.0));
    attitude_ready = true;
    return true;
  }

  Eigen::Vector3d position(double s) const noexcept {
    if (s <= 0.0) return p0;
    if (s >= 1.0) return p3;
    const double u = 1.0 - s;
    return (u * u * u) * p0 + (3.0 * u * u * s) * p1 + (3.0 * u * s * s) * p2 + (s * s * s) * p3;
  }

  Pose pose(double s) const noexcept {
    Pose out;
    out.p = position(s);
    if (s <= 0.0) {
      out.R = q0.toRotationMatrix();
    } else if (s >= 1.0) {
      out.R = q1.toRotationMatrix();
    } else {
      out.R = q0.slerp(s, q1).toRotationMatrix();
    }
    return out;
  }
};

//! Exact Euclidean distance between a box (half extents h, at pose) and a sphere; negative
//! (minus the radius) when the sphere's centre is inside the box. Optionally the unit
//! direction from the box toward the sphere.
inline double box_sphere_clearance(const Eigen::Vector3d& h, const Pose& pose, const Ball& b,
                                   Eigen::Vector3d* dir = nullptr) noexcept {
  const Eigen::Vector3d c_B = pose.R.transpose() * (b.c - pose.p);
  const Eigen::Vector3d q_B = c_B.cwiseMax(-h).cwiseMin(h);
  const Eigen::Vector3d diff_B = c_B - q_B;
  const double dist = diff_B.norm();
  if (dir != nullptr) {
    if (dist > 0.0) {
      *dir = pose.R * (diff_B / dist);
    } else {
      const double n = c_B.norm();
      *dir = n > 0.0 ? Eigen::Vector3d(pose.R * (c_B / n)) : Eigen::Vector3d::Zero();
    }
  }
  return dist - b.r;
}

//! Distance from a point (obstacle frame) to a box of half extents h, and the offset from the
//! point to the closest surface point (zero inside).
inline double point_box_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& h,
                                 Eigen::Vector3d& offset) noexcept {
  offset = x.cwiseMax(-h).cwiseMin(h) - x;
  return offset.norm();
}

//! Distance from a point (obstacle frame) to a z-axis cylinder (radius r, half length hl).
inline double point_cylinder_distance(const Eigen::Vector3d& x, double r, double hl,
                                      Eigen::Vector3d& offset) noexcept {
  Eigen::Vector3d q = x;
  const double rr = std::hypot(x.x(), x.y());
  if (rr > r) {
    q.x() *= r / rr;
    q.y() *= r / rr;
  }
  q.z() = std::clamp(x.z(), -hl, hl);
  offset = q - x;
  return offset.norm();
}

//! Separating-axis test of two oriented boxes (half extents ha, hb; rotations to the common
//! frame Ra, Rb; centres pa, pb): the 3 + 3 face normals and the 9 edge-edge cross products.
//! True when they overlap or touch. A small epsilon on |R| keeps near-parallel edge pairs from
//! producing a false separation, so the test errs only toward overlap.
inline bool boxes_overlap(const Eigen::Vector3d& ha, const Eigen::Matrix3d& Ra,
                          const Eigen::Vector3d& pa, const Eigen::Vector3d& hb,
                          const Eigen::Matrix3d& Rb, const Eigen::Vector3d& pb) noexcept {
  const Eigen::Matrix3d R = Ra.transpose() * Rb;  // b's axes in a's frame (columns)
  const Eigen::Vector3d t = Ra.transpose() * (pb - pa);
  const Eigen::Matrix3d A = R.cwiseAbs().array() + 1e-12;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > ha[i] + A.row(i).dot(hb)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > A.col(j).dot(ha) + hb[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * A(i2, j) + ha[i2] * A(i1, j);
      const double rb = hb[j1] * A(i, j2) + hb[j2] * A(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

}  // namespace detail::fcl_env

//! The obstacle field; see the file comment for the model, the guarantees and thread safety.
class FclEnvironment {
 public:
  enum class ObstacleKind { kSphere, kBox, kCylinder, kMesh };

  //! A 1 m cube, no margin, edge tolerance 1 cm, imminent-collision rejection off.
  FclEnvironment() { apply(FclEnvironmentOptions{}); }

  //! Replace the options. @return empty on success, else what is wrong (options unchanged).
  [[nodiscard]] std::string set_options(const FclEnvironmentOptions& o) noexcept {
    try {
      if (!o.spacecraft_size_m.allFinite() || !(o.spacecraft_size_m.minCoeff() > 0.0)) {
        return "spacecraft_size_m must be three positive finite edge lengths";
      }
      if (!std::isfinite(o.clearance_margin_m) || o.clearance_margin_m < 0.0) {
        return "clearance_margin_m must be finite and >= 0";
      }
      if (!std::isfinite(o.edge_tolerance_m) || !(o.edge_tolerance_m > 0.0)) {
        return "edge_tolerance_m must be finite and > 0";
      }
      if (std::isnan(o.imminent_collision_decel_mps2)) {
        return "imminent_collision_decel_mps2 must not be NaN (use <= 0 to turn it off)";
      }
      apply(o);
      return {};
    } catch (...) {
      return "set_options: unexpected error";
    }
  }
  const FclEnvironmentOptions& options() const noexcept { return options_; }

  //! Turn eq. (10) on (a > 0, m/s^2) or off (a <= 0 or NaN).
  void set_imminent_collision_decel(double decel_mps2) noexcept {
    options_.imminent_collision_decel_mps2 = std::isnan(decel_mps2) ? 0.0 : decel_mps2;
  }

  // ---- obstacles: each returns an empty string on success, else the reason (nothing added) ---

  //! Sphere of `radius_m` centred at `center_T_m`.
  [[nodiscard]] std::string add_sphere(const Eigen::Vector3d& center_T_m,
                                       double radius_m) noexcept {
    if (!center_T_m.allFinite()) return "add_sphere: centre must be finite";
    if (!std::isfinite(radius_m) || !(radius_m > 0.0)) {
      return "add_sphere: radius must be positive and finite";
    }
    try {
      spheres_.push_back(center_T_m, radius_m);
      return {};
    } catch (...) {
      return "add_sphere: out of memory";
    }
  }

  //! Box with edge lengths `size_m` along its own axes, centred at `center_T_m`, attitude
  //! `attitude_OT` (obstacle->target; normalised here).
  [[nodiscard]] std::string add_box(
      const Eigen::Vector3d& center_T_m, const Eigen::Vector3d& size_m,
      const Eigen::Quaterniond& attitude_OT = Eigen::Quaterniond::Identity()) noexcept {
    if (!size_m.allFinite() || !(size_m.minCoeff() > 0.0)) {
      return "add_box: size must be three positive finite edge lengths";
    }
    try {
      Shape s;
      s.kind = ObstacleKind::kBox;
      s.half = 0.5 * size_m;
      s.local_center.setZero();
      return add_shape("add_box", std::move(s),
                       std::make_shared<fcl::Boxd>(size_m.x(), size_m.y(), size_m.z()), center_T_m,
                       attitude_OT, (0.5 * size_m).norm());
    } catch (...) {
      return "add_box: out of memory";
    }
  }

  //! Cylinder of `radius_m` and `length_m` whose axis is the obstacle's local z axis (FCL's
  //! convention), centred at `center_T_m` (middle of the axis), attitude obstacle->target.
  [[nodiscard]] std::string add_cylinder(
      const Eigen::Vector3d& center_T_m, double radius_m, double length_m,
      const Eigen::Quaterniond& attitude_OT = Eigen::Quaterniond::Identity()) noexcept {
    if (!std::isfinite(radius_m) || !(radius_m > 0.0) || !std::isfinite(length_m) ||
        !(length_m > 0.0)) {
      return "add_cylinder: radius and length must be positive and finite";
    }
    try {
      Shape s;
      s.kind = ObstacleKind::kCylinder;
      s.half = Eigen::Vector3d(radius_m, radius_m, 0.5 * length_m);
      s.local_center.setZero();
      return add_shape("add_cylinder", std::move(s),
                       std::make_shared<fcl::Cylinderd>(radius_m, length_m), center_T_m,
                       attitude_OT, std::hypot(radius_m, 0.5 * length_m));
    } catch (...) {
      return "add_cylinder: out of memory";
    }
  }

  //! Triangle mesh whose vertices (mesh frame, file units) are multiplied by `scale`, rotated by
  //! `attitude_OT` and moved to `position_T_m`. `name` is used in messages.
  [[nodiscard]] std::string add_mesh(
      const TriangleMesh& mesh, const Eigen::Vector3d& position_T_m,
      const Eigen::Quaterniond& attitude_OT = Eigen::Quaterniond::Identity(), double scale = 1.0,
      const std::string& name = "mesh") noexcept {
    try {
      const std::string where = "add_mesh '" + name + "': ";
      if (!std::isfinite(scale) || !(scale > 0.0)) return where + "scale must be positive";
      if (mesh.triangles.empty() || mesh.vertices.empty()) return where + "mesh has no triangles";
      std::vector<fcl::Vector3d> verts;
      verts.reserve(mesh.vertices.size());
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo;
      for (const Eigen::Vector3d& v : mesh.vertices) {
        if (!v.allFinite()) return where + "non-finite vertex";
        verts.push_back(scale * v);
        lo = lo.cwiseMin(verts.back());
        hi = hi.cwiseMax(verts.back());
      }
      std::vector<fcl::Triangle> tris;
      tris.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles) {
        if (t[0] >= verts.size() || t[1] >= verts.size() || t[2] >= verts.size()) {
          return where + "triangle index out of range";
        }
        tris.emplace_back(t[0], t[1], t[2]);
      }
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      if (model->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size())) !=
              fcl::BVH_OK ||
          model->addSubModel(verts, tris) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK) {
        return where + "FCL could not build the bounding-volume hierarchy";
      }
      Shape s;
      s.kind = ObstacleKind::kMesh;
      s.local_center = 0.5 * (lo + hi);
      s.half = 0.5 * (hi - lo);
      double r = 0.0;
      for (const fcl::Vector3d& v : verts) r = std::max(r, (v - s.local_center).norm());
      return add_shape("add_mesh '" + name + "'", std::move(s), std::move(model), position_T_m,
                       attitude_OT, r);
    } catch (...) {
      return "add_mesh '" + name + "': out of memory";
    }
  }

  //! Load a mesh file (see mesh_io.hpp) and add it. The error names the file and the problem.
  [[nodiscard]] std::string add_mesh(
      const std::string& path, const Eigen::Vector3d& position_T_m,
      const Eigen::Quaterniond& attitude_OT = Eigen::Quaterniond::Identity(),
      double scale = 1.0) noexcept {
    TriangleMesh mesh;
    std::string err = load_mesh(path, mesh);
    if (!err.empty()) return err;
    return add_mesh(mesh, position_T_m, attitude_OT, scale, path);
  }

  //! Remove every obstacle (options are kept).
  void clear() noexcept {
    spheres_.clear();
    shapes_.clear();
  }
  std::size_t num_obstacles() const noexcept { return spheres_.size() + shapes_.size(); }

  // ---- the Checker interface ---------------------------------------------------------------

  //! True when the box at `x` keeps the clearance margin from every obstacle (no eq. 10).
  bool state_valid(const State& x) const noexcept {
    Eigen::Quaterniond q;
    if (!x.segment<3>(kPos).allFinite() || !detail::fcl_env::make_unit(x.segment<4>(kQuat), q)) {
      return false;
    }
    const detail::fcl_env::Pose pose{x.segment<3>(kPos), q.toRotationMatrix()};
    const double reach = rho_ + options_.clearance_margin_m;
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const detail::fcl_env::Ball b = spheres_.ball(i);
      const double lim = b.r + reach;
      if ((b.c - pose.p).squaredNorm() > lim * lim) continue;
      if (detail::fcl_env::box_sphere_clearance(half_, pose, b) < options_.clearance_margin_m) {
        return false;
      }
    }
    for (const Shape& s : shapes_) {
      const double lim = s.bound.r + reach;
      if ((s.bound.c - pose.p).squaredNorm() > lim * lim) continue;
      if (!shape_pose_free(s, pose, 0.0)) return false;
    }
    return true;
  }

  //! True when the whole edge from `from` to `to` (one step of dt_s seconds) keeps the margin
  //! (see the edge guarantee) and, with eq. (10) on, `to` is not on an imminent collision.
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    return edge_collision_free(from, to, dt_s) && imminent_ok(to);
  }

  //! The geometric part of edge_valid() alone, without eq. (10). Eq. (10) prunes vertices that
  //! would collide whatever is done next; an analytic connection to the goal is a complete
  //! trajectory, so only its collisions matter (SpacecraftModel::propagate_connection).
  bool edge_collision_free(const State& from, const State& to, double dt_s) const noexcept {
    detail::fcl_env::EdgePath path;
    if (!path.init(from, to, dt_s)) return false;
    const double reach = rho_ + options_.clearance_margin_m + path.dev;
    {
      // Plain scalar loop over the structure-of-arrays sphere set (the hot path).
      const double ax = path.p0.x(), ay = path.p0.y(), az = path.p0.z();
      const double bx = path.ab.x(), by = path.ab.y(), bz = path.ab.z(), inv = path.inv_ab2;
      const double* xs = spheres_.x.data();
      const double* ys = spheres_.y.data();
      const double* zs = spheres_.z.data();
      const double* rs = spheres_.r.data();
      const std::size_t n = spheres_.size();
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = xs[i] - ax, dy = ys[i] - ay, dz = zs[i] - az;
        double t = (dx * bx + dy * by + dz * bz) * inv;
        t = std::min(std::max(t, 0.0), 1.0);  // branch-free (minsd/maxsd): t is random
        const double ex = dx - t * bx, ey = dy - t * by, ez = dz - t * bz;
        const double lim = rs[i] + reach;
        if (ex * ex + ey * ey + ez * ez > lim * lim) continue;
        if (!path.attitude_ready && !path.init_attitude(from, to)) return false;
        if (!sphere_edge_free(path, spheres_.ball(i))) return false;
      }
    }
    for (const Shape& s : shapes_) {
      const double lim = s.bound.r + reach;
      if (detail::fcl_env::point_segment_dist2(s.bound.c, path.p0, path.ab, path.inv_ab2) >
          lim * lim) {
        continue;
      }
      if (!path.attitude_ready && !path.init_attitude(from, to)) return false;
      if (!shape_edge_free(path, s)) return false;
    }
    if (!path.attitude_ready) {  // nothing was near: still refuse a degenerate end attitude
      const double n2 = to.segment<4>(kQuat).squaredNorm();
      if (!(n2 > 1e-12) || !std::isfinite(n2)) return false;
    }
    return true;
  }

  // ---- eq. (10) ----------------------------------------------------------------------------

  //! False when eq. (10) is on and `x` approaches its nearest obstacle faster than sqrt(2 a d).
  bool imminent_ok(const State& x) const noexcept {
    const double a = options_.imminent_collision_decel_mps2;
    if (!(a > 0.0) || num_obstacles() == 0) return true;
    const Eigen::Vector3d v = x.segment<3>(kVel);
    const Eigen::Vector3d p = x.segment<3>(kPos);
    const double v2 = v.squaredNorm();
    if (!std::isfinite(v2)) return false;
    if (v2 == 0.0) return true;
    // Cheap exit: d >= |p - c| - R - rho for every obstacle (bounding spheres). If even that
    // lower bound leaves room to stop, v . n <= |v| <= sqrt(2 a d) for the nearest one.
    const double stop = v2 / (2.0 * a) + rho_;
    bool all_far = true;
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const double dx = spheres_.x[i] - p.x(), dy = spheres_.y[i] - p.y(),
                   dz = spheres_.z[i] - p.z();
      const double lim = spheres_.r[i] + stop;
      if (dx * dx + dy * dy + dz * dz < lim * lim) {
        all_far = false;
        break;
      }
    }
    for (std::size_t i = 0; all_far && i < shapes_.size(); ++i) {
      const double lim = shapes_[i].bound.r + stop;
      if ((shapes_[i].bound.c - p).squaredNorm() < lim * lim) all_far = false;
    }
    if (all_far) return true;
    Eigen::Vector3d dir;
    const double d = nearest_obstacle_box(x, dir);
    return !violates_imminent_collision(v, dir, d, a);
  }

  //! Distance (m) from the spacecraft centred at `p_T`, taken as its bounding sphere (half
  //! diagonal; the attitude is unknown), to the nearest obstacle surface, and the unit direction
  //! from `p_T` toward that obstacle's closest point. Negative when the bounding sphere
  //! overlaps an obstacle. +infinity and a zero direction without obstacles.
  double nearest_obstacle(const Eigen::Vector3d& p_T, Eigen::Vector3d& direction_T) const {
    double best = std::numeric_limits<double>::infinity();
    direction_T.setZero();
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const detail::fcl_env::Ball b = spheres_.ball(i);
      const Eigen::Vector3d off = b.c - p_T;
      const double n = off.norm();
      const double d = n - b.r - rho_;
      if (d < best) {
        best = d;
        direction_T = n > 0.0 ? Eigen::Vector3d(off / n) : Eigen::Vector3d::Zero();
      }
    }
    for (const Shape& s : shapes_) {
      if ((s.bound.c - p_T).norm() - s.bound.r - rho_ >= best) continue;
      Eigen::Vector3d dir;
      const double dist = point_shape_distance(s, p_T, dir);
      if (dist - rho_ < best) {
        best = dist - rho_;
        direction_T = dir;
      }
    }
    return best;
  }

  //! As above, but using the box at the attitude of `x` (the distance used by eq. 10):
  //! exact for spheres, centre distance minus the box's extent toward the obstacle for boxes
  //! and cylinders, centre distance minus the half diagonal for meshes. Every value is a lower
  //! bound of the true box-obstacle distance.
  double nearest_obstacle_box(const State& x, Eigen::Vector3d& direction_T) const {
    double best = std::numeric_limits<double>::infinity();
    direction_T.setZero();
    Eigen::Quaterniond q;
    if (!detail::fcl_env::make_unit(x.segment<4>(kQuat), q)) q.setIdentity();
    const detail::fcl_env::Pose pose{x.segment<3>(kPos), q.toRotationMatrix()};
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const detail::fcl_env::Ball b = spheres_.ball(i);
      // |p - c| - R - rho <= box-sphere distance: skip spheres that cannot be nearer.
      if ((b.c - pose.p).norm() - b.r - rho_ >= best) continue;
      Eigen::Vector3d dir;
      const double d = detail::fcl_env::box_sphere_clearance(half_, pose, b, &dir);
      if (d < best) {
        best = d;
        direction_T = dir;
      }
    }
    for (const Shape& s : shapes_) {
      if ((s.bound.c - pose.p).norm() - s.bound.r - rho_ >= best) continue;
      Eigen::Vector3d dir;
      const double dist = point_shape_distance(s, pose.p, dir);
      const double extent =
          s.kind == ObstacleKind::kMesh ? rho_ : (pose.R.transpose() * dir).cwiseAbs().dot(half_);
      if (dist - extent < best) {
        best = dist - extent;
        direction_T = dir;
      }
    }
    return best;
  }

  //! Half diagonal of the spacecraft box (m): the radius of its bounding sphere.
  double spacecraft_radius_m() const noexcept { return rho_; }

 private:
  struct Shape {
    ObstacleKind kind = ObstacleKind::kBox;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();      // obstacle origin, target frame
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // obstacle -> target
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half sizes; cylinder (r, r, L/2);
                                                     // mesh: half sizes of its local AABB
    Eigen::Vector3d local_center = Eigen::Vector3d::Zero();     // mesh AABB centre, obstacle frame
    detail::fcl_env::Ball bound{Eigen::Vector3d::Zero(), 0.0};  // bounding sphere, target frame
    std::shared_ptr<const fcl::CollisionGeometryd> geometry;
  };

  void apply(const FclEnvironmentOptions& o) {
    options_ = o;
    half_ = 0.5 * o.spacecraft_size_m;
    rho_ = half_.norm();
  }

  std::string add_shape(const std::string& who, Shape s,
                        std::shared_ptr<fcl::CollisionGeometryd> geometry,
                        const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude,
                        double bound_radius) {
    if (!position.allFinite()) return who + ": position must be finite";
    Eigen::Quaterniond q;
    if (!detail::fcl_env::make_unit(
            Eigen::Vector4d(attitude.w(), attitude.x(), attitude.y(), attitude.z()), q)) {
      return who + ": attitude quaternion must be finite and non-zero";
    }
    geometry->computeLocalAABB();
    s.geometry = std::move(geometry);
    s.position = position;
    s.rotation = q.toRotationMatrix();
    s.bound.c = position + s.rotation * s.local_center;
    s.bound.r = bound_radius;
    shapes_.push_back(std::move(s));
    return {};
  }

  //! Point (target frame) to obstacle surface distance, and the unit direction toward it.
  double point_shape_distance(const Shape& s, const Eigen::Vector3d& p_T,
                              Eigen::Vector3d& dir_T) const {
    const Eigen::Vector3d x = s.rotation.transpose() * (p_T - s.position);
    Eigen::Vector3d off = Eigen::Vector3d::Zero();
    double dist = 0.0;
    if (s.kind == ObstacleKind::kBox) {
      dist = detail::fcl_env::point_box_distance(x, s.half, off);
    } else if (s.kind == ObstacleKind::kCylinder) {
      dist = detail::fcl_env::point_cylinder_distance(x, s.half.x(), s.half.z(), off);
    } else {
      dist = point_mesh_distance(s, p_T, dir_T);
      return dist;
    }
    if (dist > 0.0) {
      dir_T = s.rotation * (off / dist);
    } else {
      const double n = x.norm();  // inside: point toward the centre
      dir_T = n > 0.0 ? Eigen::Vector3d(s.rotation * (-x / n)) : Eigen::Vector3d::Zero();
    }
    return dist;
  }

  double point_mesh_distance(const Shape& s, const Eigen::Vector3d& p_T,
                             Eigen::Vector3d& dir_T) const {
    constexpr double kProbe = 1e-6;  // radius of the probe sphere standing in for the point
    dir_T.setZero();
    try {
      const fcl::Sphered probe(kProbe);
      fcl::Transform3d tf_probe = fcl::Transform3d::Identity();
      tf_probe.translation() = p_T;
      fcl::DistanceRequestd req(true);
      fcl::DistanceResultd res;
      const fcl::Transform3d tf = obstacle_tf(s);
      fcl::distance(s.geometry.get(), tf, &probe, tf_probe, req, res);
      if (!(res.min_distance > 0.0)) return 0.0;
      const double dist = res.min_distance + kProbe;
      // FCL 0.7 reports this nearest point in the mesh's frame; other releases use the world
      // frame. Take whichever reading lies at the reported distance from the point.
      const Eigen::Vector3d off_local = tf * res.nearest_points[0] - p_T;
      const Eigen::Vector3d off_world = res.nearest_points[0] - p_T;
      const Eigen::Vector3d& off =
          std::abs(off_local.norm() - dist) <= std::abs(off_world.norm() - dist) ? off_local
                                                                                 : off_world;
      const double n = off.norm();
      if (n > 0.0) dir_T = off / n;
      return dist;
    } catch (...) {
      return 0.0;
    }
  }

  static fcl::Transform3d obstacle_tf(const Shape& s) noexcept {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() = s.rotation;
    tf.translation() = s.position;
    return tf;
  }

  //! Lower bound of the Euclidean clearance between the box at `pose` and shape `s`, from the
  //! box's bounding sphere and an analytic point distance (meshes: their local bounding box).
  double shape_clearance_lower_bound(const Shape& s,
                                     const detail::fcl_env::Pose& pose) const noexcept {
    const Eigen::Vector3d x = s.rotation.transpose() * (pose.p - s.position) - s.local_center;
    Eigen::Vector3d off;
    const double dist =
        s.kind == ObstacleKind::kCylinder
            ? detail::fcl_env::point_cylinder_distance(x, s.half.x(), s.half.z(), off)
            : detail::fcl_env::point_box_distance(x, s.half, off);
    return dist - rho_;
  }

  //! True when the box at `pose`, inflated by margin + extra_m on every side, does not touch
  //! `s`: then the real box keeps a Euclidean clearance >= margin + extra_m.
  bool shape_pose_free(const Shape& s, const detail::fcl_env::Pose& pose,
                       double extra_m) const noexcept {
    const double need = options_.clearance_margin_m + extra_m;
    if (shape_clearance_lower_bound(s, pose) >= need) return true;
    if (s.kind == ObstacleKind::kBox) {  // exact SAT, cheaper than FCL and allocation-free
      return !detail::fcl_env::boxes_overlap(half_ + Eigen::Vector3d::Constant(need), pose.R,
                                             pose.p, s.half, s.rotation, s.position);
    }
    try {
      const Eigen::Vector3d size = 2.0 * (half_ + Eigen::Vector3d::Constant(need));
      const fcl::Boxd box(size.x(), size.y(), size.z());
      fcl::Transform3d tf_box = fcl::Transform3d::Identity();
      tf_box.linear() = pose.R;
      tf_box.translation() = pose.p;
      thread_local fcl::CollisionResultd result;
      result.clear();
      return fcl::collide(s.geometry.get(), obstacle_tf(s), &box, tf_box, collision_request_,
                          result) == 0;
    } catch (...) {
      return false;  // treat an FCL failure as contact
    }
  }

  //! Conservative advancement against one sphere along the edge (see the file comment).
  bool sphere_edge_free(const detail::fcl_env::EdgePath& path,
                        const detail::fcl_env::Ball& b) const noexcept {
    const double m = options_.clearance_margin_m;
    const double tol = options_.edge_tolerance_m;
    const double motion = path.speed + path.theta * rho_;  // metres per unit s, bound
    double s = 0.0;
    for (std::uint32_t iter = 0; iter < kMaxSteps; ++iter) {
      const double c = detail::fcl_env::box_sphere_clearance(half_, path.pose(s), b);
      if (!(c >= m)) return false;
      if (s >= 1.0) return true;
      s = motion > 0.0 ? std::min(1.0, s + std::max(c - m, tol) / motion) : 1.0;
    }
    return false;  // an edge needing more than kMaxSteps tolerances near one sphere
  }

  //! Interval bisection against one FCL shape along the edge (see the file comment).
  bool shape_edge_free(const detail::fcl_env::EdgePath& path, const Shape& s) const noexcept {
    if (!shape_pose_free(s, path.pose(1.0), 0.0)) return false;  // the end state, exactly
    if (!shape_pose_free(s, path.pose(0.0), 0.0)) return false;  // and the start
    const double tol = options_.edge_tolerance_m;
    const double motion = path.speed + path.theta * rho_;
    struct Span {
      double s0, s1;
      int depth;
    };
    constexpr int kMaxDepth = 60;
    Span stack[kMaxDepth + 2];
    int top = 0;
    stack[top++] = {0.0, 1.0, 0};
    while (top > 0) {
      const Span sp = stack[--top];
      const double sc = 0.5 * (sp.s0 + sp.s1);
      const double e = 0.5 * motion * (sp.s1 - sp.s0);  // max motion from the middle pose
      const detail::fcl_env::Pose pose = path.pose(sc);
      if (shape_pose_free(s, pose, e)) continue;         // the whole span keeps the margin
      if (!(e > 0.0)) return false;                      // a single pose, and it violates
      if (!shape_pose_free(s, pose, 0.0)) return false;  // witness: this pose violates
      if (e <= tol) continue;                            // clearance >= margin - e on this span
      if (sp.depth >= kMaxDepth) return false;
      stack[top++] = {sc, sp.s1, sp.depth + 1};
      stack[top++] = {sp.s0, sc, sp.depth + 1};
    }
    return true;
  }

  static constexpr std::uint32_t kMaxSteps = 1u << 20;

  FclEnvironmentOptions options_;
  Eigen::Vector3d half_ = Eigen::Vector3d::Constant(0.5);  // spacecraft half extents (m)
  double rho_ = 0.0;                                       // spacecraft half diagonal (m)
  detail::fcl_env::SphereSet spheres_;
  std::vector<Shape> shapes_;
  fcl::CollisionRequestd collision_request_{1, false};
};

//! Fill `env` with the obstacles of `problem` (the chaser's box, its clearance margin and the
//! eq. (10) switch from its settings). Returns the offending obstacle's field on failure.
inline ProblemError make_fcl_environment(const Problem& problem, FclEnvironment& env) {
  FclEnvironmentOptions eo;
  eo.spacecraft_size_m = problem.spacecraft.size_m;
  eo.clearance_margin_m = problem.planner.clearance_m;
  eo.imminent_collision_decel_mps2 =
      problem.planner.imminent_collision
          ? conservative_decel_mps2(problem.spacecraft.max_thrust_N, problem.spacecraft.mass_kg)
          : 0.0;
  std::string err = env.set_options(eo);
  if (!err.empty()) return ProblemError{"planner", err};
  env.clear();
  const auto quat = [](const Eigen::Vector4d& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); };
  for (std::size_t i = 0; i < problem.obstacles.size(); ++i) {
    const ObstacleShape& shape = problem.obstacles[i].shape;
    if (const auto* sp = std::get_if<obstacles::Sphere>(&shape)) {
      err = env.add_sphere(sp->center_m, sp->radius_m);
    } else if (const auto* bx = std::get_if<obstacles::Box>(&shape)) {
      err = env.add_box(bx->center_m, bx->size_m, quat(bx->attitude));
    } else if (const auto* cy = std::get_if<obstacles::Cylinder>(&shape)) {
      err = env.add_cylinder(cy->center_m, cy->radius_m, cy->length_m, quat(cy->attitude));
    } else if (const auto* me = std::get_if<obstacles::Mesh>(&shape)) {
      err = me->triangles ? env.add_mesh(*me->triangles, me->position_m, quat(me->attitude), me->scale, me->file)
                          : std::string("mesh has no triangles");
    }
    if (!err.empty())
      return ProblemError{"obstacles[" + std::to_string(i) + "]." + problem.obstacles[i].kind_name(), err};
  }
  return {};
}

}  // namespace sbmpo::spacecraft
