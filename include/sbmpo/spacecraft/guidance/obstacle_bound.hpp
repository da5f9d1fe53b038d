#pragma once
//! @file obstacle_bound.hpp
//! A lower bound on the length of any collision-free path of the chaser's centre from a point to
//! the goal, around the obstacles (the geometric half of the obstacle-aware heuristic of
//! obstacle_aware_heuristic.hpp, as in Hybrid A*), and the geometric path it follows (the detour
//! aims of samplers.hpp).
//!
//! ### What is bounded
//! The chaser is a box; it contains the ball of its inscribed radius r_in = min(size)/2 about its
//! centre. A pose that keeps the clearance c from an obstacle keeps its centre at least r_in + c
//! from it, and the edges of the search are certified at c - edge tolerance between poses
//! (obstacle_field.hpp). So along any trajectory the planner can return, the centre stays in
//! F = { p : sd_i(p) >= rho_i for every obstacle i }, with rho_i = r_in + max(0, c_i - 0.02 m),
//! c_i the clearance (the contact margin for a target-body obstacle under the approach rules)
//! and 0.02 m at least the edge tolerance. The bound is on d_F(p, g), the length of the shortest
//! path in F from p to the goal position g.
//!
//! ### How (computed once per goal and region, inside plan(), allocation-free)
//!  1. A box region around the start and the goal (padded by max(pad_m, pad_fraction × their
//!     distance)), in axes aligned with the largest box obstacle near the line (walls are then
//!     cut along their faces), or with the start-goal line. Cells of side h: the size that puts
//!     at least two cells across the thinnest large obstacle, inflated (a box whose middle edge
//!     is 8 m or more: 0.45 x its inflated thickness; a sphere of 15 m or more, a cylinder 8 m
//!     long and 1.5 m thick or more: 0.35 x the inflated radius; smaller ones do not set it:
//!     clutter of small spheres is what the base heuristic and the sampler already handle),
//!     at least 0.5 m, and no more cells than max_cells (bounded memory and time). No such
//!     obstacle near the line: no field (the heuristic is then the base one).
//!  2. A cell is blocked when it lies wholly inside one inflated convex obstacle (sphere, box,
//!     cylinder): its eight corners have sd_i < rho_i, and sd_i is convex, so every point of the
//!     closed cell is outside F. Meshes (a surface, no inside) and what lies outside the region
//!     are ignored, and the region's outer layer of cells is never blocked: all of which can only
//!     enlarge F, which keeps the bound a lower bound. A path that leaves the region can be
//!     replaced, for the bound, by a path on the region's surface (the box is convex), which the
//!     outer layer holds.
//!  3. Dijkstra from the goal's cell over the free cells (obstacle_lattice.hpp), 26-connected,
//!     each move as long as the distance between the cell centres, a diagonal move only when
//!     every cell around the crossing is free (a path in F never touches a blocked cell, so it
//!     crosses between cells only through points whose cells are all free). V(c) is then the
//!     length of a lattice path of free cells from c to the goal's cell.
//!  4. The bound at x, in cell c: L(x) = max(0, min(V_tri(x), V(c)) / kappa - |x - z_c| - |g - z_g|)
//!     with z the cell centres, V_tri the trilinear interpolation of V over the neighbouring
//!     centres (a smoother field; the min keeps it below V(c)), and kappa = 1.1281 the largest
//!     ratio of the 26-neighbour lattice metric (moves 1, √2, √3 cells) to the Euclidean length,
//!     reached in the direction (1, √2 - 1, √3 - √2). Why that is a lower bound: a path in F from
//!     x to g, extended by the segments z_c -> x and g -> z_g, visits a chain of free cells that
//!     the lattice can follow; the lattice path along a chain is no longer than kappa times the
//!     path (exact for the straight segment's lattice metric, and the chain may shortcut). This
//!     last step is argued, not proven for every path near obstacles; it is checked by the tests
//!     (tests/spacecraft/test_obstacle_bound.cpp): against exact shortest paths around a sphere
//!     and through a hole in a wall, against random collision-free polylines, against
//!     backward-integrated programs and against an exhaustive search.
//!
//! Queries are const, noexcept and allocation-free: a few array reads.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/kinds.hpp"
#include "sbmpo/spacecraft/guidance/obstacle_lattice.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::spacecraft {

//! Settings of ObstacleBound (planner keys `obstacle_bound_*`, settings.hpp).
struct ObstacleBoundOptions {
  double cell_m = 0.0;         //!< cell side, m (0: automatic, see the file comment)
  int max_cells = 262144;      //!< cap on the cells of the grid (memory ~16 B a cell)
  double pad_m = 20.0;         //!< the region's margin around start and goal, at least, m
  double pad_fraction = 0.2;   //!< ... or this fraction of their distance, if larger
};

//! What the last computation did (reported in the plan summary).
struct ObstacleBoundStats {
  bool ready = false;              //!< a field is there for the current goal and region
  int nx = 0, ny = 0, nz = 0;      //!< cells along the grid axes
  double cell_m = 0.0;             //!< cell side, m
  std::int64_t blocked_cells = 0;  //!< cells wholly inside an inflated obstacle
  std::int64_t reached_cells = 0;  //!< cells connected to the goal's cell
  double compute_time_s = 0.0;     //!< the last computation, s
  int computations = 0;            //!< how many since configure()
  std::size_t memory_bytes = 0;    //!< reserved by configure()
};

namespace detail::obstacle_bound {
template <class G>
struct convex : std::false_type {};
template <>
struct convex<obstacles::SphereGeometry> : std::true_type {};
template <>
struct convex<obstacles::BoxGeometry> : std::true_type {};
template <>
struct convex<obstacles::CylinderGeometry> : std::true_type {};

using Geometry = std::variant<obstacles::SphereGeometry, obstacles::BoxGeometry, obstacles::CylinderGeometry>;

}  // namespace detail::obstacle_bound

//! The geometric lower bound (file comment). A value type; the facade shares one between its
//! heuristic and its sampler.
class ObstacleBound {
 public:
  //! Largest ratio of the 26-neighbour lattice length to the Euclidean length (file comment).
  static constexpr double kMetrication = 1.1281;

  ObstacleBound() = default;

  //! Keep the convex obstacles of `obstacles` (inflated by `inflation_m[i]`, m) and reserve the
  //! grid for `o.max_cells` cells (allocates). Returns nullptr or the offending option.
  const char* configure(const std::vector<Obstacle>& obstacles, const std::vector<double>& inflation_m,
                        const ObstacleBoundOptions& o) {
    ready_ = false;
    if (!(o.max_cells >= 8 && o.max_cells <= (1 << 26))) return "obstacle_bound_max_cells";
    if (!(o.cell_m == 0.0 || o.cell_m >= 0.05) || !std::isfinite(o.cell_m)) return "obstacle_bound_cell_m";
    if (!(o.pad_m >= 0.0) || !std::isfinite(o.pad_m) || !(o.pad_fraction >= 0.0) || !std::isfinite(o.pad_fraction))
      return "obstacle_bound_pad";
    opt_ = o;
    items_.clear();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double rho = i < inflation_m.size() ? inflation_m[i] : 0.0;
      std::visit([&](const auto& spec) { add(spec, rho); }, obstacles[i].shape);
    }
    const std::size_t n = static_cast<std::size_t>(o.max_cells);
    lattice_.reserve(n + n / 2 + 4096);  // with the outside layer (compute() checks the fit)
    stats_ = ObstacleBoundStats{};
    stats_.memory_bytes = lattice_.memory_bytes() + items_.capacity() * sizeof(Item);
    stale_ = true;
    return nullptr;
  }

  //! A new goal position (target frame, m): the next prepare() computes again. No allocation.
  void set_goal(const Eigen::Vector3d& goal_m) noexcept {
    goal_ = goal_m;
    has_goal_ = true;
    stale_ = true;
  }
  //! Compute the field for the plan from `start_m` unless the current one already serves it
  //! (same goal, start inside the region). Allocation-free; bounded by max_cells.
  void prepare(const Eigen::Vector3d& start_m) noexcept {
    if (!has_goal_ || lattice_.capacity() == 0 || !start_m.allFinite() || !goal_.allFinite()) {
      ready_ = false;
      return;
    }
    if (!stale_ && ready_ && inside(start_m)) return;
    const auto t0 = std::chrono::steady_clock::now();
    compute(start_m);
    stale_ = false;
    stats_.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++stats_.computations;
  }

  bool ready() const noexcept { return ready_; }
  bool has_obstacles() const noexcept { return !items_.empty(); }
  const ObstacleBoundStats& stats() const noexcept { return stats_; }
  const Eigen::Vector3d& goal() const noexcept { return goal_; }

  //! Lower bound on the length of a path in F from `r_m` to the goal (m); 0 where the field
  //! knows nothing (outside the region, no field).
  double path_length_m(const Eigen::Vector3d& r_m) const noexcept {
    int c[3];
    Eigen::Vector3d u;
    if (!cell_of(r_m, c, u)) return 0.0;
    const float vc = lattice_.value(c[0], c[1], c[2]);
    if (!(vc < ObstacleLattice::kInf)) return 0.0;
    // Trilinear interpolation over the eight centres around u (cell units); a centre with no
    // value takes V(c) plus its distance from c's centre.
    int b[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const double t = u[a] - 0.5;
      b[a] = static_cast<int>(std::floor(t));
      f[a] = t - b[a];
    }
    double tri = 0.0;
    for (int k = 0; k < 8; ++k) {
      const int q[3] = {b[0] + (k & 1), b[1] + ((k >> 1) & 1), b[2] + ((k >> 2) & 1)};
      double w = 1.0;
      for (int a = 0; a < 3; ++a) w *= ((k >> a) & 1) ? f[a] : 1.0 - f[a];
      if (w == 0.0) continue;
      const float vq = lattice_.in_box(q[0], q[1], q[2]) ? lattice_.value(q[0], q[1], q[2]) : ObstacleLattice::kInf;
      double v = vq;
      if (!(vq < ObstacleLattice::kInf)) {
        const double dx = q[0] - c[0], dy = q[1] - c[1], dz = q[2] - c[2];
        v = vc + h_ * std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      tri += w * v;
    }
    const double lb = std::min(tri, static_cast<double>(vc)) / kMetrication - (r_m - centre(c)).norm() - goal_offset_m_;
    return lb > 0.0 ? lb : 0.0;
  }

  //! Where the detour samples aim (samplers.hpp): the farthest point of the lattice path from
  //! the cell of `r_m` toward the goal, within `lookahead_m` along it, that `r_m` sees in a
  //! straight line through free cells (the goal itself when the path ends first). False where
  //! the field has no path.
  bool waypoint(const Eigen::Vector3d& r_m, double lookahead_m, Eigen::Vector3d& aim_m) const noexcept {
    int c[3];
    Eigen::Vector3d u;
    if (!cell_of(r_m, c, u) || !(lattice_.value(c[0], c[1], c[2]) < ObstacleLattice::kInf)) return false;
    const ObstacleLattice::Moves& mv = ObstacleLattice::moves();
    double walked = 0.0;
    aim_m = centre(c);
    const int max_steps = 3 * (lattice_.n(0) + lattice_.n(1) + lattice_.n(2));
    for (int s = 0; s < max_steps && walked < lookahead_m; ++s) {
      const std::uint8_t p = lattice_.parent(c[0], c[1], c[2]);
      if (p == ObstacleLattice::kNoParent) {  // the goal's cell
        if (visible(u, (axes_.transpose() * (goal_ - lo_)) * inv_h_)) aim_m = goal_;
        return true;
      }
      for (int a = 0; a < 3; ++a) c[a] += mv.d[p][a];
      walked += h_ * mv.len[p];
      if (s % 2 == 1 || walked >= lookahead_m) {
        if (!visible(u, Eigen::Vector3d(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5))) return true;
        aim_m = centre(c);
      }
    }
    return true;
  }

  //! Whether the segment between two points (cell units) crosses only free cells of the box.
  bool visible(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept {
    // Amanatides-Woo traversal of the cells the segment passes through.
    int c[3], step[3];
    double t_max[3], t_delta[3];
    const Eigen::Vector3d d = b - a;
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<int>(std::floor(a[k]));
      step[k] = d[k] > 0.0 ? 1 : -1;
      if (d[k] == 0.0) {
        t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
      } else {
        const double edge = d[k] > 0.0 ? c[k] + 1.0 : c[k];
        t_max[k] = (edge - a[k]) / d[k];
        t_delta[k] = 1.0 / std::fabs(d[k]);
      }
    }
    const int limit = 3 * (lattice_.n(0) + lattice_.n(1) + lattice_.n(2));
    for (int s = 0; s < limit; ++s) {
      if (!lattice_.in_box(c[0], c[1], c[2]) || lattice_.blocked(c[0], c[1], c[2])) return false;
      const int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      if (t_max[k] > 1.0) return true;
      c[k] += step[k];
      t_max[k] += t_delta[k];
    }
    return false;
  }

  //! The grid's axes (columns, target frame) and its corner (m): for tests and plots.
  const Eigen::Matrix3d& axes() const noexcept { return axes_; }
  const Eigen::Vector3d& corner_m() const noexcept { return lo_; }
  //! The lattice value of the cell holding `r_m` (m; +inf unreachable or outside): for tests.
  double lattice_value_m(const Eigen::Vector3d& r_m) const noexcept {
    int c[3];
    Eigen::Vector3d u;
    if (!cell_of(r_m, c, u)) return ObstacleLattice::kInf;
    return lattice_.value(c[0], c[1], c[2]);
  }

 private:
  struct Item {
    detail::obstacle_bound::Geometry geo;
    double rho_m;              // inflation
    geometry::Aabb bounds;     // inflated, target frame
    Eigen::Matrix3d axes;      // a box's axes (identity otherwise)
    double face_m2 = 0.0;      // a box's largest face
    double need_cell_m = 0.0;  // the cell that fits twice across it (0: no need)
  };

  template <class Spec>
  void add(const Spec& spec, double rho) {
    using G = typename obstacles::GeometryOf<Spec>::type;
    if constexpr (!std::is_void_v<G>) {
      if constexpr (detail::obstacle_bound::convex<G>::value) {
        G g;
        if (G::build(spec, g) != nullptr) return;
        Item it{g, rho, g.bounds(), Eigen::Matrix3d::Identity()};
        it.bounds.lo.array() -= rho;
        it.bounds.hi.array() += rho;
        if constexpr (std::is_same_v<G, obstacles::BoxGeometry>) {
          Eigen::Vector3d s = 2.0 * g.half_extents();
          it.axes = g.pose().R;
          std::sort(s.data(), s.data() + 3);
          it.face_m2 = s[1] * s[2];
          if (s[1] >= 8.0) it.need_cell_m = 0.45 * (s[0] + 2.0 * rho);
        } else if constexpr (std::is_same_v<G, obstacles::SphereGeometry>) {
          if (spec.radius_m >= 15.0) it.need_cell_m = 0.35 * (spec.radius_m + rho);
        } else {
          if (spec.length_m >= 8.0 && spec.radius_m >= 1.5) it.need_cell_m = 0.35 * (spec.radius_m + rho);
        }
        items_.push_back(it);
      }
    }
  }

  static double signed_distance(const Item& it, const Eigen::Vector3d& p) noexcept {
    geometry::WorkMeter w;
    return std::visit([&](const auto& g) noexcept { return g.signed_distance(p, geometry::kInf, w); }, it.geo);
  }

  //! The cell holding r (and r in cell units): false outside the region or with no field.
  bool cell_of(const Eigen::Vector3d& r, int c[3], Eigen::Vector3d& u) const noexcept {
    if (!ready_) return false;
    u = (axes_.transpose() * (r - lo_)) * inv_h_;
    if (!(u.minCoeff() >= 0.0)) return false;
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<int>(u[a]);
      if (c[a] >= lattice_.n(a)) return false;
    }
    return true;
  }
  bool inside(const Eigen::Vector3d& r) const noexcept {
    int c[3];
    Eigen::Vector3d u;
    return cell_of(r, c, u);
  }
  Eigen::Vector3d centre(const int c[3]) const noexcept {
    return lo_ + axes_ * (h_ * Eigen::Vector3d(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5));
  }

  //! Grid axes: those of the box with the largest face near the start-goal segment, else a frame
  //! of the segment.
  Eigen::Matrix3d choose_axes(const Eigen::Vector3d& s, const Eigen::Vector3d& g, double pad) const noexcept {
    double best = 0.0;
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d ab = g - s;
    const double ab2 = ab.squaredNorm();
    for (const Item& it : items_) {
      if (it.face_m2 <= best) continue;
      const Eigen::Vector3d c = it.bounds.center();
      const double t = ab2 > 0.0 ? std::clamp((c - s).dot(ab) / ab2, 0.0, 1.0) : 0.0;
      if ((c - s - t * ab).norm() > pad + it.bounds.half().norm()) continue;
      best = it.face_m2;
      axes = it.axes;
    }
    if (best > 0.0 || !(ab2 > 0.0)) return axes;
    const Eigen::Vector3d e = ab / std::sqrt(ab2);
    const Eigen::Vector3d a = e.unitOrthogonal();
    axes.col(0) = e;
    axes.col(1) = a;
    axes.col(2) = e.cross(a);
    return axes;
  }

  void compute(const Eigen::Vector3d& start) noexcept {
    ready_ = false;
    stats_.ready = false;
    if (items_.empty()) return;
    const double D = (goal_ - start).norm();
    const double pad = std::max(opt_.pad_m, opt_.pad_fraction * D) + 1e-3;
    axes_ = choose_axes(start, goal_, pad);
    const Eigen::Vector3d qs = axes_.transpose() * start, qg = axes_.transpose() * goal_;
    const Eigen::Vector3d qlo = qs.cwiseMin(qg).array() - pad, qhi = qs.cwiseMax(qg).array() + pad;
    const Eigen::Vector3d ext = qhi - qlo;
    // The region (as a target-frame box) for the obstacles' relevance.
    geometry::Aabb region;
    for (int k = 0; k < 8; ++k)
      region.grow(axes_ * Eigen::Vector3d((k & 1) ? qhi[0] : qlo[0], (k & 2) ? qhi[1] : qlo[1], (k & 4) ? qhi[2] : qlo[2]));
    double need = std::numeric_limits<double>::infinity();
    for (const Item& it : items_)
      if (it.need_cell_m > 0.0 && it.bounds.overlaps(region)) need = std::min(need, it.need_cell_m);
    if (opt_.cell_m > 0.0) need = opt_.cell_m;  // a given cell: a field even among small obstacles
    if (!std::isfinite(need)) return;          // nothing big enough to matter here
    need = std::max(need, opt_.cell_m > 0.0 ? 0.0 : 0.5);
    const double cap_cells = static_cast<double>(opt_.max_cells);
    double h = std::max(need, std::cbrt(ext.prod() / cap_cells));
    int n[3] = {0, 0, 0};
    for (int guard = 0; guard < 200; ++guard) {
      for (int a = 0; a < 3; ++a) n[a] = std::max(3, static_cast<int>(std::ceil(ext[a] / h)));
      if (static_cast<double>(n[0]) * n[1] * n[2] <= cap_cells && lattice_.fits(n[0], n[1], n[2])) break;
      h *= 1.02;
    }
    if (!lattice_.shape(n[0], n[1], n[2])) return;
    h_ = h;
    inv_h_ = 1.0 / h;
    lo_ = axes_ * qlo;
    ready_ = true;  // for cell_of() below; cleared again on failure
    stats_.blocked_cells = mark_blocked(region);
    const Eigen::Vector3d ug = (axes_.transpose() * (goal_ - lo_)) * inv_h_;
    const int g[3] = {static_cast<int>(ug[0]), static_cast<int>(ug[1]), static_cast<int>(ug[2])};
    const bool ok = lattice_.solve(g[0], g[1], g[2], h_);
    if (ok) goal_offset_m_ = (goal_ - centre(g)).norm();
    stats_.nx = n[0], stats_.ny = n[1], stats_.nz = n[2];
    stats_.cell_m = h_;
    stats_.reached_cells = lattice_.reached();
    ready_ = ok;
    stats_.ready = ok;
  }

  //! Cells wholly inside an inflated obstacle (never the region's outer layer).
  std::int64_t mark_blocked(const geometry::Aabb& region) noexcept {
    std::int64_t blocked = 0;
    for (const Item& it : items_) {
      if (!it.bounds.overlaps(region)) continue;
      // The obstacle's inflated bounds in grid cells.
      Eigen::Vector3d ulo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d uhi = -ulo;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d p((k & 1) ? it.bounds.hi[0] : it.bounds.lo[0], (k & 2) ? it.bounds.hi[1] : it.bounds.lo[1],
                                (k & 4) ? it.bounds.hi[2] : it.bounds.lo[2]);
        const Eigen::Vector3d u = (axes_.transpose() * (p - lo_)) * inv_h_;
        ulo = ulo.cwiseMin(u);
        uhi = uhi.cwiseMax(u);
      }
      int a0[3], a1[3];
      for (int a = 0; a < 3; ++a) {
        a0[a] = std::max(1, static_cast<int>(std::floor(ulo[a])));
        a1[a] = std::min(lattice_.n(a) - 2, static_cast<int>(std::floor(uhi[a])));
      }
      for (int z = a0[2]; z <= a1[2]; ++z)
        for (int y = a0[1]; y <= a1[1]; ++y)
          for (int x = a0[0]; x <= a1[0]; ++x) {
            if (lattice_.blocked(x, y, z)) continue;
            const int cc[3] = {x, y, z};
            if (!(signed_distance(it, centre(cc)) < it.rho_m)) continue;
            bool all = true;
            for (int k = 0; k < 8 && all; ++k) {
              const Eigen::Vector3d p = lo_ + axes_ * (h_ * Eigen::Vector3d(x + (k & 1), y + ((k >> 1) & 1), z + ((k >> 2) & 1)));
              all = signed_distance(it, p) < it.rho_m;
            }
            if (all && lattice_.block(x, y, z)) ++blocked;
          }
    }
    return blocked;
  }

  ObstacleBoundOptions opt_;
  std::vector<Item> items_;
  ObstacleLattice lattice_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  bool has_goal_ = false;
  bool stale_ = true;
  bool ready_ = false;
  Eigen::Matrix3d axes_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double h_ = 1.0, inv_h_ = 1.0;
  double goal_offset_m_ = 0.0;
  ObstacleBoundStats stats_;
};

}  // namespace sbmpo::spacecraft
