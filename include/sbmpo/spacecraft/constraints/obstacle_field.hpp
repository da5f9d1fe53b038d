#pragma once
//! @file obstacle_field.hpp
//! The obstacle environment of the spacecraft model: `ObstacleField`, the collision Checker of
//! `SpacecraftModel<Checker>`. Eigen only (no FCL), in the core target; after build() every query
//! is const, noexcept, allocation-free and bounded in work.
//!
//! ### What it checks
//! The chaser is its real box (edge lengths `spacecraft.size_m` along the body axes) at r with
//! attitude q (state.hpp). A pose is valid when the box keeps the Euclidean clearance
//! `clearance_margin_m` from every obstacle, as certified by the obstacle's kind (geometry.hpp:
//! exact for spheres, separating axes + GJK for boxes, GJK for cylinders, a triangle tree with
//! separating axes + GJK for meshes). An edge is valid when edge_sweep.hpp certifies it: the end
//! states at the margin, every point in between at margin - `edge_tolerance_m`, for the real
//! motion (the reference curve widened by the bound on how far the integrated arc strays from
//! it), with no tunnelling. Eq. (10) (imminent_collision.hpp) rejects, when on, the end state of
//! a sampled edge that is doomed by some obstacle; it never applies to state_valid (the start)
//! nor to edge_collision_free (analytic connections are complete trajectories).
//!
//! ### Bounded work
//! Every query runs on a work meter of `max_work_per_query` units (geometry.hpp: one unit per
//! primitive test or tree node). A state or an edge whose check would need more is rejected and
//! counted in stats().work_limit_rejections; an eq. (10) search cut short keeps the state
//! (stats().imminent_undecided) so that the rule stays complete. The worst case of one check is
//! therefore the cap times the costliest unit (20-100 ns: a pose, a GJK iteration, a tree node),
//! measured by bench/bench_fcl.cpp (BM_WorstCaseEdge/k, edges grazing a large obstacle of each
//! kind that run into the cap): 0.09 ms (spheres), 0.18 ms (boxes), 0.27 ms (meshes) and 0.42 ms
//! (cylinders) of CPU time at the default 4096 units on the 2.1 GHz reference machine. The cost scales linearly with the cap. An
//! edge needs about (its motion) / (its clearance above margin + tol) poses per obstacle it
//! grazes, so the cap rejects only long edges that slide along an obstacle within centimetres of
//! the margin (a 200 m edge 3 cm outside the margin of a cylinder: rejected in 0.4 ms).
//!
//! ### Broad phase
//! One static AABB tree per kind over the obstacles' bounds (aabb_tree.hpp), built once. An edge
//! visits the nodes whose box, grown by the reach (half diagonal + margin + the curve's distance
//! from its chord + the deviation bound + tol), meets the chord; a leaf is tested against its
//! bounding sphere before the sweep. The cost of a query is thus proportional to the obstacles
//! near it, not to their number: 100 000 spheres and boxes take 18 MB (137 bytes a sphere, 225 a
//! box, 217 a cylinder, with the tree) and 0.33 s to build, and an edge check among them 4 us
//! (tests/constraints/test_obstacle_field.cpp, HundredThousandObstacles).
//!
//! ### Kinds (a compile-time list, obstacles/kinds.hpp)
//! The field is generated from `obstacles::Kinds`; it never switches on a kind. A kind is a
//! geometry type with exactly this interface (see obstacles/sphere.hpp for the smallest), checked
//! by static_assert (check_obstacle_kind below):
//! @code
//! class MyGeometry {
//!  public:
//!   using Spec = obstacles::MySpec;  // the Problem's value type: kName, validate()
//!   // Configure time (may allocate): nullptr, or the offending field of `spec`.
//!   static const char* build(const Spec& spec, MyGeometry& out);
//!   geometry::Ball bounding_sphere() const noexcept;  // target frame
//!   geometry::Aabb bounds() const noexcept;           // target frame, for the tree
//!   // Clearance certificate between the chaser box (half extents, pose) and the obstacle
//!   // (geometry.hpp): c >= need proves distance >= need, c < 0 is contact; refinement may stop
//!   // once c >= cap. Spends units on `work`.
//!   double clearance(const Eigen::Vector3d& half, const geometry::Pose& pose, double cap,
//!                    geometry::WorkMeter& work) const noexcept;
//!   // Signed distance (negative inside) from a target-frame point, exact below cap or an upper
//!   // bound of it (eq. 10).
//!   double signed_distance(const Eigen::Vector3d& p_T, double cap,
//!                          geometry::WorkMeter& work) const noexcept;
//!   std::size_t memory_bytes() const noexcept;
//! };
//! @endcode
//!
//! ### Threads, copies, statistics
//! A field is a handle: copies share the built obstacles (immutable) and the statistics
//! (relaxed atomic counters), so the copy inside a planner reports through the caller's copy.
//! Every const member may be called from several threads at once. build() is not thread-safe
//! against readers of the same object (it replaces the shared data for this handle only).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sbmpo/spacecraft/constraints/aabb_tree.hpp"
#include "sbmpo/spacecraft/constraints/edge_sweep.hpp"
#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/constraints/imminent_collision.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/kinds.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/problem.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! Configuration of an ObstacleField. Units in the names.
struct ObstacleFieldOptions {
  //! The chaser: its box (size_m) and, for the deviation bound and eq. (10), its mass, inertia,
  //! thrust and torque limits. Default: Table 2.
  SpacecraftParams spacecraft{};
  double clearance_margin_m = 0.0;  //!< kept from every obstacle (m, >= 0)
  double edge_tolerance_m = 0.01;   //!< slack allowed between certified poses of an edge (m, > 0)
  //! Eq. (10): reject the end state of a sampled edge that is doomed by an obstacle. Applied in
  //! free space only (frame_rate_radps == 0): its reachable-set bound ignores the natural
  //! acceleration of a rotating frame, so there it would no longer be complete.
  bool imminent_collision = false;
  //! Work units per query (state_valid, edge_valid, ...): the bound on the time of one check.
  std::int64_t max_work_per_query = 4096;
  //! Rate of a rotating target frame (rad/s; a circular orbit's mean motion), 0 in free space:
  //! enters the bound on the attitude's deviation from the reference curve.
  double frame_rate_radps = 0.0;
  //! The contact rule of the docking approach (README, "Docking approach"): while the chaser's
  //! centre is inside this corridor (approach.hpp: within range_m of the port and within
  //! half_angle_rad of its axis, target frame), the obstacles flagged `target_body` are checked
  //! against the chaser's real box with `contact_margin_m` instead of clearance_margin_m (an
  //! edge uses it when both its end states are inside), and eq. (10) ignores them; everywhere
  //! else the clearance margin holds. Off by default.
  struct ContactCorridor {
    bool enabled = false;
    Eigen::Vector3d port_m = Eigen::Vector3d::Zero();  //!< T
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   //!< unit, out of the port, T
    double half_angle_rad = 0.0;
    double range_m = 0.0;
    double apex_offset_m = 0.0;  //!< the cone's apex lies this far behind the port (approach.hpp)
    bool contains(const Eigen::Vector3d& r) const noexcept {
      if (!enabled) return false;
      if ((r - port_m).norm() > range_m) return false;
      const Eigen::Vector3d rel = r - (port_m - apex_offset_m * axis);
      if (rel.norm() < 1e-9) return true;
      return std::atan2(rel.cross(axis).norm(), rel.dot(axis)) <= half_angle_rad;
    }
  } contact;
  //! Clearance kept from the target's body inside the corridor, m (>= 0). Twice the default
  //! edge tolerance: the points between an edge's certified poses may come edge_tolerance_m
  //! closer, and the body must never be touched.
  double contact_margin_m = 0.02;
};

//! Counters shared by every copy of a field (relaxed atomics; approximate under contention).
struct ObstacleFieldStats {
  std::uint64_t work_limit_rejections = 0;  //!< states / edges rejected because the cap ran out
  std::uint64_t imminent_rejections = 0;    //!< end states rejected by eq. (10)
  std::uint64_t imminent_undecided = 0;     //!< eq. (10) searches cut by the cap (state kept)
};

//! The lowest clearance found along a trajectory (min_clearance_along).
struct ClearanceAlong {
  double clearance_m = geometry::kInf;  //!< certificate value (m); < 0: contact
  int obstacle = -1;                    //!< index in the Problem's obstacle list, -1: none
  double time_s = 0.0;                  //!< where along the trajectory
};

namespace detail::obstacle_field {
template <class G, class = void>
struct has_spec : std::false_type {};
template <class G>
struct has_spec<G, std::void_t<typename G::Spec, decltype(G::Spec::kName),
                               decltype(std::declval<const typename G::Spec&>().validate())>>
    : std::true_type {};
template <class G, class = void>
struct has_build : std::false_type {};
template <class G>
struct has_build<G, std::void_t<decltype(static_cast<const char*>(
                        G::build(std::declval<const typename G::Spec&>(), std::declval<G&>())))>>
    : std::true_type {};
template <class G, class = void>
struct has_bounds : std::false_type {};
template <class G>
struct has_bounds<G, std::void_t<decltype(geometry::Ball(std::declval<const G&>().bounding_sphere())),
                                 decltype(geometry::Aabb(std::declval<const G&>().bounds()))>>
    : std::true_type {};
template <class G, class = void>
struct has_clearance : std::false_type {};
template <class G>
struct has_clearance<G, std::void_t<decltype(static_cast<double>(std::declval<const G&>().clearance(
                            std::declval<const Eigen::Vector3d&>(), std::declval<const geometry::Pose&>(),
                            0.0, std::declval<geometry::WorkMeter&>())))>> : std::true_type {};
template <class G, class = void>
struct has_signed_distance : std::false_type {};
template <class G>
struct has_signed_distance<G, std::void_t<decltype(static_cast<double>(std::declval<const G&>().signed_distance(
                                  std::declval<const Eigen::Vector3d&>(), 0.0,
                                  std::declval<geometry::WorkMeter&>())))>> : std::true_type {};
template <class G, class = void>
struct has_memory_bytes : std::false_type {};
template <class G>
struct has_memory_bytes<G, std::void_t<decltype(static_cast<std::size_t>(std::declval<const G&>().memory_bytes()))>>
    : std::true_type {};
}  // namespace detail::obstacle_field

//! Compile-time check of the obstacle-kind interface documented above.
template <class G>
struct check_obstacle_kind {
  static_assert(detail::obstacle_field::has_spec<G>::value,
                "obstacle kind must provide: using Spec = ... (with kName and validate())");
  static_assert(detail::obstacle_field::has_build<G>::value,
                "obstacle kind must provide: static const char* build(const Spec&, Kind& out)");
  static_assert(detail::obstacle_field::has_bounds<G>::value,
                "obstacle kind must provide: geometry::Ball bounding_sphere() const and "
                "geometry::Aabb bounds() const");
  static_assert(detail::obstacle_field::has_clearance<G>::value,
                "obstacle kind must provide: double clearance(const Eigen::Vector3d& half, const "
                "geometry::Pose&, double cap, geometry::WorkMeter&) const noexcept");
  static_assert(detail::obstacle_field::has_signed_distance<G>::value,
                "obstacle kind must provide: double signed_distance(const Eigen::Vector3d& p_T, "
                "double cap, geometry::WorkMeter&) const noexcept");
  static_assert(detail::obstacle_field::has_memory_bytes<G>::value,
                "obstacle kind must provide: std::size_t memory_bytes() const");
  static constexpr bool value = true;
};

template <class Kinds>
class BasicObstacleField;

template <class... G>
class BasicObstacleField<obstacles::KindList<G...>> {
  static_assert(sizeof...(G) > 0, "ObstacleField: the kind list is empty");
  static_assert((check_obstacle_kind<G>::value && ...), "obstacle kind interface check");

 public:
  using Kinds = obstacles::KindList<G...>;

  //! No obstacles, default options.
  BasicObstacleField() { (void)apply(ObstacleFieldOptions{}); }

  //! Build from `obstacles` (a Problem's list) with `options`. Allocates. On error the field is
  //! left empty (valid, no obstacles, default options) and the error names the offending field
  //! as the YAML does (`obstacles[3].sphere.radius`, `spacecraft`, `planner.clearance_m`, ...).
  ProblemError build(const std::vector<Obstacle>& obstacles, const ObstacleFieldOptions& options) {
    data_.reset();
    if (ProblemError e = apply(options)) {
      (void)apply(ObstacleFieldOptions{});
      return e;
    }
    auto d = std::make_shared<Data>();
    d->where.reserve(obstacles.size());
    d->target_body.reserve(obstacles.size());
    static const char* const kUnsupported = "";
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const Obstacle& o = obstacles[i];
      const char* bad = std::visit(
          [&](const auto& spec) -> const char* {
            using Spec = std::decay_t<decltype(spec)>;
            constexpr std::size_t k = kind_of<Spec>();
            if constexpr (k == sizeof...(G)) {
              return kUnsupported;  // a field built for fewer kinds (e.g. spheres only)
            } else {
              auto& set = std::get<k>(d->sets);
              std::tuple_element_t<k, std::tuple<G...>> geo;
              if (const char* f = decltype(geo)::build(spec, geo)) return f;
              set.items.push_back(std::move(geo));
              set.source.push_back(static_cast<std::uint32_t>(i));
              d->where.push_back({static_cast<std::uint8_t>(k), static_cast<std::uint32_t>(set.items.size() - 1)});
              return nullptr;
            }
          },
          o.shape);
      if (bad != nullptr) {
        (void)apply(ObstacleFieldOptions{});
        const std::string where = "obstacles[" + std::to_string(i) + "]." + o.kind_name();
        if (bad == kUnsupported) return ProblemError{where, "is a kind this obstacle field does not hold"};
        return ProblemError{where + "." + bad, "is not usable"};
      }
      d->target_body.push_back(o.target_body ? 1 : 0);
    }
    std::apply([](auto&... set) { (set.finish(), ...); }, d->sets);
    data_ = std::move(d);
    return {};
  }

  const ObstacleFieldOptions& options() const noexcept { return options_; }
  std::size_t num_obstacles() const noexcept { return data_ ? data_->where.size() : 0; }
  //! Whether obstacle i (Problem order) is part of the target's body (for the approach rules).
  bool target_body(std::size_t i) const noexcept {
    return data_ && i < data_->target_body.size() && data_->target_body[i] != 0;
  }
  //! Bytes held by the built obstacles and their trees (not counting this handle).
  std::size_t memory_bytes() const noexcept {
    if (!data_) return 0;
    std::size_t n = sizeof(Data) + data_->where.capacity() * sizeof(Where) + data_->target_body.capacity();
    std::apply([&](const auto&... set) { ((n += set.memory_bytes()), ...); }, data_->sets);
    return n;
  }

  ObstacleFieldStats stats() const noexcept {
    ObstacleFieldStats s;
    if (!data_) return s;
    s.work_limit_rejections = data_->work_limit.load(std::memory_order_relaxed);
    s.imminent_rejections = data_->imminent.load(std::memory_order_relaxed);
    s.imminent_undecided = data_->undecided.load(std::memory_order_relaxed);
    return s;
  }
  void reset_stats() const noexcept {
    if (!data_) return;
    data_->work_limit.store(0, std::memory_order_relaxed);
    data_->imminent.store(0, std::memory_order_relaxed);
    data_->undecided.store(0, std::memory_order_relaxed);
  }

  // ---- the Checker interface (model.hpp) ----------------------------------------------------

  //! True when the box at `x` keeps the margin from every obstacle (eq. 10 does not apply).
  bool state_valid(const State& x) const noexcept {
    geometry::Pose pose;
    if (!pose_of(x, pose)) return false;
    geometry::WorkMeter work{0, options_.max_work_per_query};
    const bool ok = !find_violation(pose, work, nullptr);
    if (work.exhausted()) return count_limit();
    return ok;
  }

  //! A sampled edge: collision-free (edge_collision_free) and, with eq. (10) on, `to` not doomed.
  bool edge_valid(const State& from, const State& to, double dt_s) const noexcept {
    return edge_check(from, to, dt_s, motion_.max_torque_Nm, motion_.max_accel_mps2, true);
  }
  //! As above with the edge's control known (thrust N, torque N m in the body frame): tighter
  //! deviation bounds. SpacecraftModel calls this overload.
  bool edge_valid(const State& from, const Control& u, const State& to, double dt_s) const noexcept {
    return edge_check(from, to, dt_s, u.segment<3>(kTorque).norm(), thrust_accel(u), true);
  }
  //! The geometric part alone (analytic connections).
  bool edge_collision_free(const State& from, const State& to, double dt_s) const noexcept {
    return edge_check(from, to, dt_s, motion_.max_torque_Nm, motion_.max_accel_mps2, false);
  }
  bool edge_collision_free(const State& from, const Control& u, const State& to,
                           double dt_s) const noexcept {
    return edge_check(from, to, dt_s, u.segment<3>(kTorque).norm(), thrust_accel(u), false);
  }

  // ---- queries for the CLI and the summaries -----------------------------------------------

  //! The lowest Problem index of an obstacle whose margin the box at `x` violates, or -1 (also
  //! for a state with no usable pose). Not bounded by the work cap.
  int first_violation(const State& x) const noexcept {
    geometry::Pose pose;
    if (!pose_of(x, pose)) return -1;
    geometry::WorkMeter work;
    int first = -1;
    find_violation(pose, work, &first);
    return first;
  }

  //! Clearance certificate (m) of the box at `x` against obstacle `i` (Problem order): the
  //! Euclidean distance (exact for spheres, else to 1e-7 m + 1e-6 of it, from below); < 0 on
  //! contact. +infinity for an index out of range or a state with no usable pose.
  double clearance(const State& x, std::size_t i) const noexcept {
    geometry::Pose pose;
    if (!data_ || i >= data_->where.size() || !pose_of(x, pose)) return geometry::kInf;
    const Where wh = data_->where[i];
    double out = geometry::kInf;
    geometry::WorkMeter work;
    for_each_set([&](const auto& set, std::size_t k) {
      if (k != wh.kind) return true;
      out = set.items[wh.index].clearance(half_, pose, geometry::kInf, work);
      return false;
    });
    return out;
  }

  //! The lowest clearance certificate of the box at `x` over every obstacle, and which one.
  double min_clearance(const State& x, int* obstacle = nullptr) const noexcept {
    geometry::Pose pose;
    if (obstacle) *obstacle = -1;
    if (!pose_of(x, pose)) return geometry::kInf;
    return nearest_clearance(pose, obstacle);
  }

  //! The lowest clearance along a trajectory (the planner's Result: states and their times):
  //! at every state, and along each edge's reference curve at poses that no point of the box
  //! moves more than `resolution_m` between (default: the edge tolerance; at most 4096 poses per
  //! edge). For summaries: not bounded by the work cap.
  ClearanceAlong min_clearance_along(const std::vector<State>& states, const std::vector<double>& times_s,
                                     double resolution_m = 0.0) const noexcept {
    ClearanceAlong out;
    const double res = resolution_m > 0.0 ? resolution_m : options_.edge_tolerance_m;
    const auto probe = [&](const geometry::Pose& pose, double t) noexcept {
      int which = -1;
      const double c = nearest_clearance(pose, &which);
      if (c < out.clearance_m) {
        out.clearance_m = c;
        out.obstacle = which;
        out.time_s = t;
      }
    };
    for (std::size_t i = 0; i < states.size(); ++i) {
      const double t0 = i < times_s.size() ? times_s[i] : 0.0;
      geometry::Pose pose;
      if (pose_of(states[i], pose)) probe(pose, t0);
      if (i + 1 >= states.size()) break;
      const double t1 = i + 1 < times_s.size() ? times_s[i + 1] : t0;
      EdgeCurve curve;
      if (!curve.init(states[i], states[i + 1], t1 - t0, 0.0, 0.0, MotionBounds{})) continue;
      const double n = std::ceil(curve.motion(rho_) / res);
      const int steps = n >= 4096.0 ? 4096 : std::max(1, static_cast<int>(n));
      for (int k = 1; k < steps; ++k) {
        const double s = static_cast<double>(k) / steps;
        probe(curve.pose(s), t0 + s * (t1 - t0));
      }
    }
    return out;
  }

  //! Whether eq. (10) (file comment of imminent_collision.hpp) rejects `x`: doomed by some
  //! obstacle. Bounded by the work cap (a search cut short answers false).
  bool doomed(const State& x) const noexcept {
    if (options_.frame_rate_radps > 0.0) return false;  // free space only (see the options)
    geometry::WorkMeter work{0, options_.max_work_per_query};
    return doomed_impl(x, work) == Doom::Doomed;
  }

 private:
  struct Where {
    std::uint8_t kind;
    std::uint32_t index;
  };

  template <class Geo>
  struct KindSet {
    std::vector<Geo> items;
    std::vector<std::uint32_t> source;  // Problem index of each item
    std::vector<geometry::Ball> balls;
    geometry::AabbTree tree;
    void finish() {
      balls.resize(items.size());
      std::vector<geometry::Aabb> boxes(items.size());
      for (std::size_t i = 0; i < items.size(); ++i) {
        balls[i] = items[i].bounding_sphere();
        boxes[i] = items[i].bounds();
      }
      tree.build(boxes);
      items.shrink_to_fit();
      source.shrink_to_fit();
    }
    std::size_t memory_bytes() const noexcept {
      std::size_t n = tree.memory_bytes() + source.capacity() * sizeof(std::uint32_t) +
                      balls.capacity() * sizeof(geometry::Ball);
      for (const Geo& g : items) n += g.memory_bytes();
      return n + (items.capacity() - items.size()) * sizeof(Geo);
    }
  };

  struct Data {
    std::tuple<KindSet<G>...> sets;
    std::vector<Where> where;  // Problem index -> (kind, position in its set)
    std::vector<unsigned char> target_body;
    std::atomic<std::uint64_t> work_limit{0}, imminent{0}, undecided{0};
  };

  enum class Doom { Kept, Doomed, Undecided };

  template <class Spec, std::size_t I = 0>
  static constexpr std::size_t kind_of() noexcept {
    if constexpr (I == sizeof...(G)) {
      return I;
    } else if constexpr (std::is_same_v<typename std::tuple_element_t<I, std::tuple<G...>>::Spec, Spec>) {
      return I;
    } else {
      return kind_of<Spec, I + 1>();
    }
  }

  //! f(set, kind index) for every kind in list order while f returns true.
  template <class F>
  bool for_each_set(F&& f) const noexcept {
    if (!data_) return true;
    return for_each_set_impl(f, std::index_sequence_for<G...>{});
  }
  template <class F, std::size_t... I>
  bool for_each_set_impl(F& f, std::index_sequence<I...>) const noexcept {
    return (f(std::get<I>(data_->sets), I) && ...);
  }

  ProblemError apply(const ObstacleFieldOptions& o) {
    if (o.spacecraft.validate() != nullptr)
      return ProblemError{std::string("spacecraft.") + o.spacecraft.validate(), "is not usable"};
    if (!(o.clearance_margin_m >= 0.0) || !std::isfinite(o.clearance_margin_m))
      return ProblemError{"planner.clearance_m", "must be finite and >= 0"};
    if (!(o.edge_tolerance_m > 0.0) || !std::isfinite(o.edge_tolerance_m))
      return ProblemError{"edge_tolerance_m", "must be finite and > 0"};
    if (o.max_work_per_query < 16) return ProblemError{"max_work_per_query", "must be >= 16"};
    if (!(o.contact_margin_m >= 0.0) || !std::isfinite(o.contact_margin_m))
      return ProblemError{"contact_margin_m", "must be finite and >= 0"};
    if (!(o.frame_rate_radps >= 0.0) || !std::isfinite(o.frame_rate_radps))
      return ProblemError{"dynamics.mean_motion_rad_s", "must be finite and >= 0"};
    options_ = o;
    half_ = 0.5 * o.spacecraft.size_m;
    rho_ = half_.norm();
    delta_ = o.clearance_margin_m + half_.minCoeff();
    motion_ = MotionBounds::of(o.spacecraft, o.frame_rate_radps);
    accel_ = max_acceleration_mps2(o.spacecraft.max_thrust_N, o.spacecraft.mass_kg);
    inv_mass_ = 1.0 / o.spacecraft.mass_kg;
    return {};
  }

  double thrust_accel(const Control& u) const noexcept {
    return u.segment<3>(kThrust).norm() * inv_mass_;
  }

  static bool pose_of(const State& x, geometry::Pose& pose) noexcept {
    Eigen::Quaterniond q;
    if (!x.segment<3>(kPos).allFinite() || !geometry::unit_quaternion(x.segment<4>(kQuat), q)) return false;
    pose.p = x.segment<3>(kPos);
    pose.R = q.toRotationMatrix();
    return true;
  }

  //! The contact rule: obstacle `source` (Problem index) is part of the target's body and the
  //! chaser is inside the corridor.
  bool contact_relief(std::uint32_t source, bool in_corridor) const noexcept {
    return in_corridor && data_->target_body[source] != 0;
  }

  bool count_limit() const noexcept {
    if (data_) data_->work_limit.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  //! True when some obstacle's margin is violated at `pose`. With `first` set, visits every
  //! candidate and stores the lowest Problem index; otherwise stops at the first.
  bool find_violation(const geometry::Pose& pose, geometry::WorkMeter& work, int* first) const noexcept {
    const double m = options_.clearance_margin_m;
    const double reach = rho_ + m;
    const bool in_corridor = options_.contact.contains(pose.p);
    bool found = false;
    for_each_set([&](const auto& set, std::size_t) {
      return set.tree.visit(
          [&](const geometry::Aabb& b) noexcept { return geometry::point_aabb_distance(pose.p, b) <= reach; },
          [&](std::uint32_t k) noexcept {
            work.spend(1);
            const geometry::Ball& ball = set.balls[k];
            const double lim = ball.r + reach;
            if ((ball.c - pose.p).squaredNorm() > lim * lim) return !work.exhausted();
            const double mk = contact_relief(set.source[k], in_corridor) ? options_.contact_margin_m : m;
            if (set.items[k].clearance(half_, pose, mk, work) >= mk) return !work.exhausted();
            found = true;
            if (first == nullptr) return false;
            const int idx = static_cast<int>(set.source[k]);
            if (*first < 0 || idx < *first) *first = idx;
            return true;
          },
          work);
    });
    return found;
  }

  double nearest_clearance(const geometry::Pose& pose, int* obstacle) const noexcept {
    double best = geometry::kInf;
    geometry::WorkMeter work;
    for_each_set([&](const auto& set, std::size_t) {
      set.tree.nearest(
          [&](const geometry::Aabb& b) noexcept { return geometry::point_aabb_distance(pose.p, b) - rho_; },
          [&](std::uint32_t k, double& b) noexcept {
            const double c = set.items[k].clearance(half_, pose, b, work);
            if (c < b) {
              b = c;
              if (obstacle) *obstacle = static_cast<int>(set.source[k]);
            }
          },
          best, work);
      return true;
    });
    return best;
  }

  bool edge_check(const State& from, const State& to, double dt_s, double torque_Nm,
                  double accel_mps2, bool pruning) const noexcept {
    EdgeCurve curve;
    if (!curve.init(from, to, dt_s, torque_Nm, accel_mps2, motion_, false)) return false;
    if (!data_) return true;
    geometry::WorkMeter work{0, options_.max_work_per_query};
    const double m = options_.clearance_margin_m, tol = options_.edge_tolerance_m;
    const double reach = rho_ + m + curve.chord_deviation() + curve.deviation(rho_) + tol;
    const Eigen::Vector3d& a = curve.start();
    const Eigen::Vector3d& b = curve.end();
    const geometry::SegmentSlabs chord(a, b);
    const bool in_corridor = options_.contact.contains(from.segment<3>(kPos)) &&
                             options_.contact.contains(to.segment<3>(kPos));
    SweepResult verdict = SweepResult::Free;
    for_each_set([&](const auto& set, std::size_t) {
      return set.tree.visit(
          [&](const geometry::Aabb& box) noexcept { return chord.hits(box, reach); },
          [&](std::uint32_t k) noexcept {
            work.spend(1);
            const geometry::Ball& ball = set.balls[k];
            const double lim = ball.r + reach;
            if (geometry::point_segment_distance2(ball.c, a, curve.chord(), curve.inv_chord2()) > lim * lim)
              return !work.exhausted();
            const auto& g = set.items[k];
            curve.prepare_attitude();
            const double mk = contact_relief(set.source[k], in_corridor) ? options_.contact_margin_m : m;
            verdict = sweep_edge(
                curve, mk, rho_, tol,
                [&](const geometry::Pose& p, double cap) noexcept { return g.clearance(half_, p, cap, work); },
                work);
            return verdict == SweepResult::Free && !work.exhausted();
          },
          work);
    });
    if (work.exhausted() || verdict == SweepResult::WorkLimit) return count_limit();
    if (verdict != SweepResult::Free) return false;
    if (!pruning || !options_.imminent_collision || options_.frame_rate_radps > 0.0) return true;
    const Doom d = doomed_impl(to, work);
    if (d == Doom::Doomed) {
      data_->imminent.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (d == Doom::Undecided) data_->undecided.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  Doom doomed_impl(const State& x, geometry::WorkMeter& work) const noexcept {
    if (!data_) return Doom::Kept;
    const Eigen::Vector3d r0 = x.segment<3>(kPos), v = x.segment<3>(kVel);
    const double v2 = v.squaredNorm();
    const double a = accel_;
    if (!(v2 > 0.0) || !std::isfinite(v2) || !r0.allFinite() || !(a > 0.0)) return Doom::Kept;
    // Only obstacles with sd(r0) < v^2 / (2 a) + delta can doom (imminent_collision.hpp).
    const double reach = v2 / (2.0 * a) + delta_;
    const bool in_corridor = options_.contact.contains(r0);
    bool doomed = false;
    for_each_set([&](const auto& set, std::size_t) {
      return set.tree.visit(
          [&](const geometry::Aabb& b) noexcept { return geometry::point_aabb_distance(r0, b) < reach; },
          [&](std::uint32_t k) noexcept {
            work.spend(1);
            const geometry::Ball& ball = set.balls[k];
            if ((ball.c - r0).norm() - ball.r >= reach) return !work.exhausted();
            if (contact_relief(set.source[k], in_corridor)) return !work.exhausted();
            const auto& g = set.items[k];
            doomed = doomed_by_obstacle(
                [&](const Eigen::Vector3d& p) noexcept { return g.signed_distance(p, geometry::kInf, work); },
                r0, v, a, delta_, 2.0 * ball.r);
            return !doomed && !work.exhausted();
          },
          work);
    });
    if (doomed) return Doom::Doomed;
    return work.exhausted() ? Doom::Undecided : Doom::Kept;
  }

  std::shared_ptr<Data> data_;
  ObstacleFieldOptions options_;
  Eigen::Vector3d half_ = Eigen::Vector3d::Constant(0.5);  // chaser half extents (m)
  double rho_ = 0.0;                                       // chaser half diagonal (m)
  double delta_ = 0.0;                                     // eq. (10): margin + inscribed radius
  double accel_ = 0.0;                                     // eq. (10): |u_max| / m
  double inv_mass_ = 0.0;
  MotionBounds motion_;
};

//! The obstacle field over every kind of obstacles/kinds.hpp. Flight code that needs fewer kinds
//! can instantiate BasicObstacleField<obstacles::KindList<obstacles::SphereGeometry>> and the like:
//! build() then refuses the other kinds with an error naming the obstacle.
using ObstacleField = BasicObstacleField<obstacles::Kinds>;

//! The options a Problem implies: its chaser, planner.clearance_m, planner.imminent_collision
//! and, for a rotating target frame, its rate.
inline ObstacleFieldOptions obstacle_field_options(const Problem& problem) noexcept {
  ObstacleFieldOptions o;
  o.spacecraft = problem.spacecraft;
  o.clearance_margin_m = problem.planner.clearance_m;
  o.imminent_collision = problem.planner.imminent_collision;
  o.frame_rate_radps =
      problem.dynamics.model == DynamicsChoice::Model::Hcw ? problem.dynamics.mean_motion_radps : 0.0;
  const ApproachRules& a = problem.approach;
  if (a.enabled && a.cone.enabled) {
    o.contact.enabled = true;
    o.contact.port_m = a.port_position_m;
    o.contact.axis = a.port_axis;
    o.contact.half_angle_rad = a.cone.half_angle_rad;
    o.contact.range_m = a.cone.range_m;
    o.contact.apex_offset_m = a.cone.apex_offset_m;
  }
  return o;
}

//! Fill `field` with the obstacles of `problem` (allocates). Returns the offending field, named
//! as the YAML names it, on failure (the field is then empty).
inline ProblemError make_obstacle_field(const Problem& problem, ObstacleField& field) {
  return field.build(problem.obstacles, obstacle_field_options(problem));
}

}  // namespace sbmpo::spacecraft
