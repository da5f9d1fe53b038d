#pragma once
//! @file edge_sweep.hpp
//! The continuous check of one planner edge against one obstacle: the reference curve of the
//! edge, the bound on how far the integrated motion strays from it, and the sweep that covers
//! the curve with certified poses in bounded work. Eigen only, allocation-free, noexcept.
//!
//! ### The reference curve (EdgeCurve)
//! An edge is one RK4 arc of dt seconds between two planner states. Its reference curve, for s
//! in [0, 1] (t = s dt):
//!  - position: the cubic Hermite curve matching r and v at both ends (a Bezier curve with
//!    control points r0, r0 + v0 dt/3, r1 - v1 dt/3, r1);
//!  - attitude: the slerp (constant-rate geodesic) from q0 to q1.
//! With dt <= 0 (or not finite) the curve is the straight segment and the slerp, and no
//! deviation is added: the caller asks for that curve itself.
//!
//! ### How far the real motion can be from it (the deviation bound, interior points only)
//! The ends are the planner's states, so the curve is exact there. In between:
//!  - attitude: the body rate obeys Euler's equation with the torque held over the step. In the
//!    inertial frame the angular momentum |J w_I| changes at most at the rate of the applied
//!    torque (the gyroscopic term is orthogonal to J w_I), so over the step
//!      |w| <= W = |J^-1| (|J w0| + |J w1| + 2 |J| c + tau T) / 2 + c,
//!    (c the target frame's rate, 0 in free space; tau the torque bound, the gravity gradient
//!    included) and the angular acceleration is at most
//!      alpha = |J^-1| (tau + s W_I^2) + W c,   s = (lambda_max - lambda_min) / 2,
//!    because w_I x J w_I = w_I x (J - j I) w_I for any j. The geodesic-interpolation error of a
//!    curve on SO(3) whose covariant acceleration is bounded by alpha (for a left-trivialised
//!    rate it is exactly w') is alpha T^2 / 8 in the flat case; in the log chart the exponential
//!    map is 1-Lipschitz (SO(3) has non-negative curvature) and the chart adds terms of relative
//!    order (W T)^2, so the bound used is
//!      psi = alpha T^2 / 8 * (1 + (W T)^2)          (rad),
//!    checked against a 256-sub-step integration on random rates, torques and inertias
//!    (tests/constraints/test_edge_sweep.cpp reports the largest ratio seen). For W T > 2 rad the
//!    slerp may not even turn the right way: psi is then pi (every point may be anywhere within
//!    its distance of the centre). A point at distance rho from the centre is displaced by at
//!    most min(psi, 2) rho.
//!  - position: the cubic Hermite interpolation error, T^4/384 max|r''''|, with
//!    r'''' = R (w' x + w x w x) u / m (+ the rotating frame's linear terms): at most
//!    T^4/384 ((alpha + W^2) a + ...), a the thrust acceleration bound.
//! When the caller knows the edge's control (the Checker's optional 4-argument edge_valid, see
//! model.hpp) tau and a are the control's own; otherwise the vehicle's limits.
//!
//! ### The sweep (sweep_edge)
//! D = |dP/ds| + theta rho bounds how far any point of the box (within rho of its centre) moves
//! along the curve per unit s (|dP/ds| from the Bezier hull of the curve, theta the slerp angle),
//! w = deviation(rho) bounds the real motion's distance from the curve. With the obstacle's
//! clearance certificate c(s) at the curve's pose (geometry.hpp), margin m and tolerance tol:
//!  - both end poses must have c >= m (exact states, no slack);
//!  - an interior pose with c >= m + w certifies every pose within (c - m - w + tol) / D of it:
//!    there the real box keeps at least m - tol;
//!  - an interior pose with c < m + w rejects the edge (the witness: a pose of the curve whose
//!    certified clearance is below margin + deviation).
//! Spans are processed depth first from a fixed stack; each certified pose covers at least
//! tol / D of s, so an edge needs at most about D / tol poses per obstacle. The work meter caps
//! the total (one unit per pose, plus the obstacle's own): an edge whose check would exceed it is
//! rejected as WorkLimit (counted by the field). No obstacle can be skipped, however thin and
//! however fast the box moves.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>

#include "sbmpo/spacecraft/constraints/geometry.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

//! The vehicle quantities the deviation bound needs, precomputed from SpacecraftParams.
struct MotionBounds {
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  //!< J, body axes
  double inv_inertia_norm = 0.0;  //!< |J^-1|_2, 1 / (kg m^2)
  double inertia_norm = 0.0;      //!< |J|_2 = lambda_max, kg m^2
  double inertia_spread = 0.0;    //!< (lambda_max - lambda_min) / 2, kg m^2
  double max_torque_Nm = 0.0;     //!< |tau| over the torque box, N m
  double max_accel_mps2 = 0.0;    //!< |u| / m over the thrust box, m/s^2
  double frame_rate_radps = 0.0;  //!< rate of a rotating target frame (0: free space), rad/s
  double natural_torque_Nm = 0.0; //!< bound on environmental torques (gravity gradient), N m

  //! From the vehicle; `frame_rate_radps` > 0 for a rotating target frame (a circular orbit of
  //! mean motion n: c = n, and the gravity-gradient torque is at most 3 n^2 s).
  static MotionBounds of(const SpacecraftParams& p, double frame_rate_radps = 0.0) noexcept {
    MotionBounds b;
    if (p.validate() != nullptr) return b;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia_kgm2, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d l = eig.eigenvalues();  // ascending
    b.inertia_kgm2 = p.inertia_kgm2;
    b.inv_inertia_norm = 1.0 / l[0];
    b.inertia_norm = l[2];
    b.inertia_spread = 0.5 * (l[2] - l[0]);
    b.max_torque_Nm = p.max_torque_Nm.norm();
    b.max_accel_mps2 = p.max_thrust_N.norm() / p.mass_kg;
    b.frame_rate_radps = std::isfinite(frame_rate_radps) ? std::fabs(frame_rate_radps) : 0.0;
    b.natural_torque_Nm = 3.0 * b.frame_rate_radps * b.frame_rate_radps * b.inertia_spread;
    return b;
  }
};

//! The reference curve of one edge (file comment) and its deviation bound.
class EdgeCurve {
 public:
  //! False for non-finite input or an unusable quaternion. `torque_Nm` and `accel_mps2` bound
  //! the edge's own control (the vehicle's limits when the control is unknown). With
  //! `attitude` false the attitude part (slerp angle, end rotations) is left for
  //! prepare_attitude(), which pose() and motion() need: a broad phase that finds nothing near
  //! never pays for it.
  bool init(const State& from, const State& to, double dt_s, double torque_Nm, double accel_mps2,
            const MotionBounds& mb, bool attitude = true) noexcept {
    p_[0] = from.segment<3>(kPos);
    p_[3] = to.segment<3>(kPos);
    ab_ = p_[3] - p_[0];
    const bool timed = std::isfinite(dt_s) && dt_s > 0.0;
    if (timed) {
      const Eigen::Vector3d da = dt_s * from.segment<3>(kVel);
      const Eigen::Vector3d db = dt_s * to.segment<3>(kVel);
      p_[1] = p_[0] + da / 3.0;
      p_[2] = p_[3] - db / 3.0;
      dev_ = std::sqrt(std::max((da - ab_).squaredNorm(), (db - ab_).squaredNorm())) / 3.0;
    } else {
      p_[1] = p_[0];
      p_[2] = p_[3];
      dev_ = 0.0;
    }
    const double ab2 = ab_.squaredNorm();
    inv_ab2_ = ab2 > 0.0 ? 1.0 / ab2 : 0.0;
    speed_ = 3.0 * std::sqrt(std::max({(p_[1] - p_[0]).squaredNorm(), (p_[2] - p_[1]).squaredNorm(),
                                       (p_[3] - p_[2]).squaredNorm()}));
    wxyz0_ = from.segment<4>(kQuat);
    wxyz1_ = to.segment<4>(kQuat);
    const double n0 = wxyz0_.squaredNorm(), n1 = wxyz1_.squaredNorm();
    if (!(n0 > 1e-12) || !(n1 > 1e-12) || !std::isfinite(n0) || !std::isfinite(n1)) return false;
    attitude_ready_ = false;
    att_dev_ = 0.0;
    pos_dev_ = 0.0;
    if (timed) deviation_bounds(from, to, dt_s, torque_Nm, accel_mps2, mb);
    if (attitude) prepare_attitude();
    return std::isfinite(dev_) && std::isfinite(speed_) && std::isfinite(ab2) &&
           std::isfinite(pos_dev_) && std::isfinite(att_dev_);
  }

  //! The end attitudes, the slerp angle and the end rotations (idempotent).
  void prepare_attitude() noexcept {
    if (attitude_ready_) return;
    geometry::unit_quaternion(wxyz0_, q0_);  // init() checked both are usable
    geometry::unit_quaternion(wxyz1_, q1_);
    double d = q0_.dot(q1_);
    if (d < 0.0) {
      q1_.coeffs() = -q1_.coeffs();
      d = -d;
    }
    theta_ = 2.0 * std::acos(std::min(d, 1.0));
    R0_ = q0_.toRotationMatrix();
    R1_ = q1_.toRotationMatrix();
    attitude_ready_ = true;
  }

  //! The curve's pose at s in [0, 1] (after prepare_attitude()).
  geometry::Pose pose(double s) const noexcept {
    geometry::Pose out;
    if (s <= 0.0) {
      out.p = p_[0];
      out.R = R0_;
    } else if (s >= 1.0) {
      out.p = p_[3];
      out.R = R1_;
    } else {
      const double u = 1.0 - s;
      out.p = (u * u * u) * p_[0] + (3.0 * u * u * s) * p_[1] + (3.0 * u * s * s) * p_[2] +
              (s * s * s) * p_[3];
      out.R = q0_.slerp(s, q1_).toRotationMatrix();
    }
    return out;
  }

  //! Bound on how far a point within `radius_m` of the centre moves per unit s (m; after
  //! prepare_attitude()).
  double motion(double radius_m) const noexcept { return speed_ + theta_ * radius_m; }
  //! Bound on the distance between the real and the reference position of such a point (m).
  double deviation(double radius_m) const noexcept {
    return pos_dev_ + std::min(att_dev_, 2.0) * radius_m;
  }
  //! The curve lies within chord_deviation() of the chord segment start()..end().
  double chord_deviation() const noexcept { return dev_; }
  const Eigen::Vector3d& start() const noexcept { return p_[0]; }
  const Eigen::Vector3d& end() const noexcept { return p_[3]; }
  const Eigen::Vector3d& chord() const noexcept { return ab_; }
  double inv_chord2() const noexcept { return inv_ab2_; }
  double turn_rad() const noexcept { return theta_; }
  double attitude_deviation_rad() const noexcept { return att_dev_; }
  double position_deviation_m() const noexcept { return pos_dev_; }
  //! AABB of the Bezier control points grown by `reach`: contains every point within reach of
  //! the curve.
  geometry::Aabb bounds(double reach) const noexcept {
    geometry::Aabb b;
    for (const Eigen::Vector3d& p : p_) b.grow(p);
    b.lo.array() -= reach;
    b.hi.array() += reach;
    return b;
  }

 private:
  void deviation_bounds(const State& from, const State& to, double T, double torque_Nm,
                        double accel_mps2, const MotionBounds& mb) noexcept {
    constexpr double kPi = 3.14159265358979323846;
    const double kj = mb.inv_inertia_norm, c = mb.frame_rate_radps;
    const double tau = std::fabs(torque_Nm) + mb.natural_torque_Nm;
    const double h0 = (mb.inertia_kgm2 * from.segment<3>(kOmega)).norm();
    const double h1 = (mb.inertia_kgm2 * to.segment<3>(kOmega)).norm();
    const double HI = 0.5 * (h0 + h1 + 2.0 * mb.inertia_norm * c + tau * T);
    const double WI = kj * HI;  // inertial rate bound
    const double W = WI + c;    // rate relative to the target frame
    const double alpha = kj * (tau + mb.inertia_spread * WI * WI) + W * c;
    const double WT = W * T;
    att_dev_ = WT > 2.0 ? kPi : alpha * T * T / 8.0 * (1.0 + WT * WT);
    if (!(kj > 0.0)) att_dev_ = kPi;  // no vehicle data: assume nothing
    // Position: cubic Hermite error T^4/384 max |r''''|.
    const double a = std::fabs(accel_mps2);
    double r4 = (alpha + W * W) * a;
    if (c > 0.0) {  // rotating frame: the linear terms K_r r + K_v v, |K_r| <= 3c^2, |K_v| <= 2c
      const double rmax = std::max(p_[0].norm(), p_[3].norm()) + dev_ + speed_;
      const double vmax = std::max(from.segment<3>(kVel).norm(), to.segment<3>(kVel).norm()) + a * T;
      const double a2 = a + 3.0 * c * c * rmax + 2.0 * c * vmax;
      const double a3 = W * a + 3.0 * c * c * vmax + 2.0 * c * a2;
      r4 += 3.0 * c * c * a2 + 2.0 * c * a3;
    }
    pos_dev_ = T * T * T * T / 384.0 * r4;
  }

  Eigen::Vector3d p_[4];
  Eigen::Vector4d wxyz0_ = Eigen::Vector4d(1, 0, 0, 0), wxyz1_ = Eigen::Vector4d(1, 0, 0, 0);
  bool attitude_ready_ = false;
  Eigen::Vector3d ab_ = Eigen::Vector3d::Zero();
  double inv_ab2_ = 0.0;
  double dev_ = 0.0;
  double speed_ = 0.0;
  Eigen::Quaterniond q0_ = Eigen::Quaterniond::Identity(), q1_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity(), R1_ = Eigen::Matrix3d::Identity();
  double theta_ = 0.0;
  double att_dev_ = 0.0;
  double pos_dev_ = 0.0;
};

enum class SweepResult : std::uint8_t {
  Free,       //!< certified: the margin (less tol between the ends) is kept along the edge
  Blocked,    //!< a witness pose (file comment) violates margin (+ deviation inside)
  WorkLimit,  //!< the work meter ran out first: the edge is rejected without a verdict
};

//! Sweep `curve` against one obstacle (file comment). `clearance(const Pose&, double cap)`
//! returns the obstacle's certificate at a pose and spends units on `work`; `radius_m` bounds
//! the distance of the box's points from its centre (its half diagonal), `margin_m` >= 0 and
//! `tol_m` > 0.
template <class Clearance>
SweepResult sweep_edge(const EdgeCurve& curve, double margin_m, double radius_m, double tol_m,
                       Clearance&& clearance, geometry::WorkMeter& work) noexcept {
  const double D = curve.motion(radius_m);
  const double w = curve.deviation(radius_m);
  const double m = margin_m;
  const double all = m + w + D;  // a certificate this large covers the whole edge
  const double c1 = clearance(curve.pose(1.0), all);
  if (work.exhausted()) return SweepResult::WorkLimit;
  if (!(c1 >= m)) return SweepResult::Blocked;
  const double c0 = clearance(curve.pose(0.0), all);
  if (work.exhausted()) return SweepResult::WorkLimit;
  if (!(c0 >= m)) return SweepResult::Blocked;
  if (!(D > 0.0)) {  // one pose all along: only the deviation matters
    return std::min(c0, c1) >= m + w ? SweepResult::Free : SweepResult::Blocked;
  }
  // The ends certify a neighbourhood too (the curve is exact at the ends).
  const double lo = c0 >= m + w ? (c0 - m - w + tol_m) / D : 0.0;
  const double hi = c1 >= m + w ? 1.0 - (c1 - m - w + tol_m) / D : 1.0;
  if (!(lo < hi)) return SweepResult::Free;
  struct Span {
    double a, b;
  };
  constexpr int kStack = 64;
  Span stack[kStack];
  int top = 0;
  stack[top++] = {lo, hi};
  while (top > 0) {
    const Span sp = stack[--top];
    const double sc = 0.5 * (sp.a + sp.b);
    const double half = 0.5 * (sp.b - sp.a);
    const double cover = m + w + D * half - tol_m;  // certificate that covers the whole span
    work.spend(1);                                   // the pose itself (Bezier point, slerp)
    const double c = clearance(curve.pose(sc), cover);
    if (work.exhausted()) return SweepResult::WorkLimit;
    if (c >= cover) continue;
    if (!(c >= m + w)) return SweepResult::Blocked;
    const double r = (c - m - w + tol_m) / D;  // >= tol / D
    if (top + 2 > kStack) return SweepResult::WorkLimit;  // needs D / tol > 2^60: not reachable
    if (sc + r < sp.b) stack[top++] = {sc + r, sp.b};
    if (sc - r > sp.a) stack[top++] = {sp.a, sc - r};
  }
  return SweepResult::Free;
}

}  // namespace sbmpo::spacecraft
