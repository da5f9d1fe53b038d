#pragma once
//! @file approach_connector.hpp
//! `ApproachConnector<Dynamics>`: the analytic connection of the facade, aware of the docking
//! approach (approach.hpp). Without approach rules it is the RendezvousConnector, unchanged.
//! With them, it proposes a closed-loop guided approach, simulated through the planner's own
//! model (same integrator, options and dynamics, so the planner's replay is identical), in
//! pieces of `piece_s` seconds with the control held over each:
//!
//!  1. outside the corridor, fly toward the hold point H = port + axis * 1.15 R, R = range_m +
//!     lead_in_m (the cone rule's reach), around the keep-out sphere: when the straight line to
//!     the aim point passes within radius + 10 m of the centre, aim instead 25 deg further round a
//!     circle (in the plane of chaser, centre and aim point, toward the aim point) of radius + 15 m,
//!     or more to stay 4 m outside the cone's range ball around the port;
//!  2. from near the hold point, fly to the staging point S = port + axis * 0.95 range_m
//!     (inside the corridor), the axis line ahead;
//!  3. inside the corridor, descend along the axis: lateral errors damped, the axial speed
//!     0.6 x the closing-speed limit, falling to the goal's contact speed before the plume
//!     range; within the plume range the axial thrust never brakes (a braking thruster exhausts
//!     at the port), so the chaser coasts in at the contact speed.
//!
//! Each piece's velocity command is governed: the speed is the largest of a geometric ladder
//! (x 0.7 per rung) whose predicted piece passes the approach rules' edge check, as the planner
//! will check it (ApproachConstraints::edge_valid: the end state, and passive safety from the
//! states between, 1 s apart by default, so that the mouth of the corridor is crossed slowly
//! enough to be passively safe). The translation command is
//! a = a_ff - a_nat(r, v) + (v_cmd - v) / tau, turned into body thrust and clipped to the thrust
//! box; any firing thruster within the plume range whose exhaust would come within the plume
//! half angle (+ 3 deg) of the line to the port is switched off. The attitude is held on the
//! goal attitude by a PD torque. The proposal ends when the simulated state is in the goal.
//! The planner then checks every piece with the whole checker (obstacles and approach rules)
//! and keeps the connection only when all pass. At most `max_attempts` proposals per plan
//! (each costs a simulated flight of up to 512 pieces).

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "sbmpo/spacecraft/attitude.hpp"
#include "sbmpo/spacecraft/constraints/approach_constraints.hpp"
#include "sbmpo/spacecraft/dynamics/model.hpp"
#include "sbmpo/spacecraft/goal.hpp"
#include "sbmpo/spacecraft/guidance/connector.hpp"
#include "sbmpo/spacecraft/params.hpp"
#include "sbmpo/spacecraft/state.hpp"

namespace sbmpo::spacecraft {

struct ApproachGuidanceOptions {
  double piece_s = 10.0;        //!< duration of each piece in the corridor (3 x this outside), s
  double tau_s = 20.0;          //!< velocity-tracking time constant, s
  double cruise_mps = 0.5;      //!< largest commanded speed, m/s
  double attitude_bandwidth_radps = 0.05;  //!< PD natural frequency of the attitude hold, rad/s
  int max_attempts = 6;         //!< proposals per plan
};

template <class Dynamics = FreeSpace>
class ApproachConnector {
 public:
  using Inner = RendezvousConnector<Dynamics>;
  using Model = SpacecraftModel<NoObstacles, Dynamics>;

  ApproachConnector() = default;
  ApproachConnector(const SpacecraftParams& params, const GoalRegion& goal, const ConnectorOptions& options,
                    const ModelOptions& model_options, const Dynamics& dynamics)
      : inner_(params, goal, options, model_options, dynamics),
        model_(params, NoObstacles{}, model_options, dynamics),
        craft_(params),
        goal_(goal),
        dynamics_(dynamics) {}

  //! The approach rules (off: the inner connector alone) and the drift's mean motion (rad/s).
  void set_approach(const ApproachConstraints& rules, const ApproachGuidanceOptions& o = ApproachGuidanceOptions{}) noexcept {
    rules_ = rules;
    opt_ = o;
  }
  const ApproachConstraints& approach() const noexcept { return rules_; }
  //! Why the last guided proposal was declined: 0 none, 1 no governed speed gives an
  //! acceptable next state, 2 out of pieces, 3 non-finite; the phase (0 hold, 1 stage,
  //! 2 descent) and the state where it stopped.
  struct Report {
    int reason = 0;
    int phase = 0;
    int pieces = 0;
    State at = State::Zero();
  };
  const Report& last_report() const noexcept { return report_; }
  Inner& inner() noexcept { return inner_; }

  void reset(std::uint64_t seed) noexcept {
    inner_.reset(seed);
    attempts_ = 0;
  }
  void set_goal(const GoalRegion& goal) noexcept {
    inner_.set_goal(goal);
    goal_ = goal;
  }

  int operator()(const State& from, Control* u, double* dt_s, int capacity) noexcept {
    if (!rules_.enabled()) return inner_(from, u, dt_s, capacity);
    if (attempts_ >= opt_.max_attempts) return 0;
    ++attempts_;
    return guided(from, u, dt_s, capacity);
  }

 private:
  using Vec3 = Eigen::Vector3d;

  int guided(const State& from, Control* u, double* dt_s, int capacity) noexcept {
    const ApproachRules& a = rules_.rules();
    const Vec3 p = a.port_position_m, ax = a.port_axis;
    const double range = a.cone.enabled ? a.cone.range_m : 30.0;
    const double tan_half = a.cone.enabled ? std::tan(a.cone.half_angle_rad) : 0.2;
    const Vec3 hold = p + ax * (1.15 * (a.cone.enabled ? a.cone.rule_range_m() : range));
    const Vec3 stage = p + ax * (0.95 * range);
    const double plume_r = a.plume.enabled ? a.plume.range_m : 0.0;
    const double v_contact = std::fmax(goal_.velocity_mps.dot(-ax), 0.0);
    State x = from;
    int phase = rules_.in_corridor(x.segment<3>(kPos)) ? 2 : 0;
    for (int k = 0; k < capacity; ++k) {
      if (goal_.contains(x)) return k;
      const Vec3 r = x.segment<3>(kPos), v = x.segment<3>(kVel);
      const Vec3 rel = r - p;
      const double xi = rel.dot(ax);
      const Vec3 lat = rel - xi * ax;
      if (phase == 0 && (r - hold).norm() < 0.1 * range) phase = 1;
      if (phase <= 1 && rules_.in_corridor(r) && lat.norm() < 0.5 * xi * tan_half) phase = 2;
      Vec3 vcmd;
      bool brake_ok = true;
      double hk = phase == 2 ? opt_.piece_s : 3.0 * opt_.piece_s;
      bool last = false;
      if (phase == 2) {
        // The descent: axial speed profile, lateral damping toward the axis.
        double vax;
        const double lim = a.closing_speed.enabled ? a.closing_speed.limit_mps(std::fmax(xi, 0.0)) : 1.0;
        const double zone = plume_r + 1.0;
        if (xi > zone) {
          // Brake gently (5e-4 m/s^2) to the coast speed of the plume zone's edge, reached 4 m
          // before it (braking is still allowed there).
          const double c0 = coast_speed(zone, v_contact);
          vax = std::fmin(0.6 * lim, std::sqrt(c0 * c0 + 2.0 * 5e-4 * std::fmax(xi - zone - 4.0, 0.0)));
        } else {
          vax = coast_speed(std::fmax(xi, 0.0), v_contact);
          brake_ok = false;
        }
        vcmd = -ax * vax - lat / 60.0;
        // The last metres: coast exactly to 0.6 x the position tolerance short of the goal (at
        // the port itself, the cone's apex, no lateral error would be left to the cone rule).
        const double d_goal = (r - goal_.position_m).dot(ax) - 0.6 * goal_.tolerance.position_m;
        const double v_ax = -v.dot(ax);
        if (v_ax > 1e-4 && d_goal > 0.0 && d_goal < 1.5 * v_ax * hk) {
          hk = d_goal / v_ax;
          last = true;
          if (hk < 1e-3) return decline(2, phase, k, x);
        }
      } else {
        const Vec3 target = phase == 0 ? hold : stage;
        const Vec3 aim = phase == 0 ? detour(r, target, true) : target;
        const Vec3 d = aim - r;
        const double dist = d.norm();
        const double end_speed = phase == 1 ? v_contact : 0.0;
        // Arrive slowly: speed proportional to the distance left (time constant 150 s), and
        // slow near the keep-out sphere (the same time constant to its surface).
        double spd = std::fmin(opt_.cruise_mps, end_speed + dist / 150.0);
        if (phase == 1) spd = std::fmin(spd, coast_speed(plume_r + 1.0, v_contact) + 0.01);
        if (a.keep_out.enabled && phase == 0) {
          const double gap = (r - a.keep_out.center_m).norm() - a.keep_out.radius_m;
          spd = std::fmin(spd, std::fmax(0.01, gap / 150.0));
        }
        vcmd = dist > 1e-9 ? Vec3(d / dist * spd) : Vec3::Zero();
      }
      // Govern the speed: the largest rung whose predicted end state is acceptable, and whose
      // commanded velocity would itself be acceptable there (so the chaser never builds up a
      // velocity it could not keep).
      Control c = Control::Zero();
      State next;
      bool found = false;
      // Outside the corridor, when no speed along the command is acceptable (e.g. near the
      // H-bar, where a chaser at rest falls through the target within a quarter orbit), a
      // sideways drift of 0.015 m/s across the axis is tried too: its in-plane CW motion
      // carries the drift past the sphere.
      Vec3 e1 = Vec3::UnitX() - ax.x() * ax;
      if (e1.norm() < 0.5) e1 = Vec3::UnitY() - ax.y() * ax;
      e1.normalize();
      const Vec3 e2 = ax.cross(e1);
      const Vec3 adds[5] = {Vec3::Zero(), 0.015 * e1, -0.015 * e1, 0.015 * e2, -0.015 * e2};
      const int n_adds = phase == 2 ? 1 : 5;
      for (int ad = 0; ad < n_adds && !found; ++ad) {
        double scale = 1.0;
        for (int rung = 0; rung < 14; ++rung, scale *= 0.7) {
          const Vec3 want_v = vcmd * scale + adds[ad];
          c = command(x, want_v, brake_ok);
          if (last) c.segment<3>(kThrust).setZero();
          next = model_.step(x, c, hk);
          if (!next.allFinite()) return decline(3, phase, k, x);
          // The whole piece, as the planner will check it (passive safety between its ends too).
          if (!rules_.edge_valid(x, c, next, hk)) continue;
          if (phase != 2) {
            State want = next;
            want.segment<3>(kVel) = want_v;
            if (rules_.first_violation(want) != ApproachRule::None) continue;
          }
          found = true;
          break;
        }
      }
      if (!found) return decline(1, phase, k, x);
      u[k] = c;
      dt_s[k] = hk;
      x = next;
      if (goal_.contains(x)) return k + 1;
    }
    return decline(2, phase, capacity, x);
  }

  //! The axial speed (m/s) to have at `xi` metres out along the axis so that coasting (natural
  //! acceleration only, no braking) arrives at the port at `v_end`: v^2 = v_end^2 - 2 W(xi), W
  //! the work per unit mass of the natural acceleration along -axis over [0, xi] (it is linear
  //! in position, so W is quadratic in xi). Free space: v_end.
  double coast_speed(double xi, double v_end) const noexcept {
    if constexpr (!Dynamics::kRotatingFrame) {
      (void)xi;
      return v_end;
    } else {
      const ApproachRules& a = rules_.rules();
      const Vec3 vel = -a.port_axis * v_end;
      const double alpha = dynamics_.natural_acceleration_mps2(a.port_position_m, vel).dot(-a.port_axis);
      const double beta =
          dynamics_.natural_acceleration_mps2(a.port_position_m + a.port_axis, vel).dot(-a.port_axis) - alpha;
      const double W = alpha * xi + 0.5 * beta * xi * xi;
      return std::sqrt(std::fmax(v_end * v_end - 2.0 * W, 0.25 * v_end * v_end));
    }
  }

  int decline(int reason, int phase, int pieces, const State& at) noexcept {
    report_ = Report{reason, phase, pieces, at};
    return 0;
  }

  //! Aim point: `target`, or a point beside the keep-out sphere when the line to it passes close.
  Vec3 detour(const Vec3& r, const Vec3& target, bool avoid_ball) const noexcept {
    const ApproachRules& a = rules_.rules();
    if (!a.keep_out.enabled) return target;
    const Vec3 c = a.keep_out.center_m;
    const double R = a.keep_out.radius_m;
    const Vec3 d = target - r;
    const double L2 = d.squaredNorm();
    if (!(L2 > 0.0)) return target;
    const double t = std::fmin(1.0, std::fmax(0.0, (c - r).dot(d) / L2));
    const Vec3 closest = r + t * d;
    bool blocked = (closest - c).norm() < R + 10.0;
    if (a.cone.enabled && avoid_ball && !blocked) {  // nor through the cone's range ball around the port
      const Vec3 pp = a.port_position_m;
      const double tp = std::fmin(1.0, std::fmax(0.0, (pp - r).dot(d) / L2));
      blocked = (r + tp * d - pp).norm() < a.cone.rule_range_m() + 2.0;
    }
    if (!blocked) return target;
    // Blocked: aim 25 deg further round a circle about the centre (at least the current
    // distance) in the plane of the chaser, the centre and the target, toward the target.
    const Vec3 u1 = (r - c).normalized();
    Vec3 u2 = (target - c) - (target - c).dot(u1) * u1;
    if (u2.norm() < 1e-6) u2 = u1.unitOrthogonal();
    u2.normalize();
    // Outside the sphere and outside the cone's range ball around the port (its far side is
    // |p - c| + range_m from the centre), where the cone rule would apply.
    double rad = std::fmax(R + 15.0, (r - c).norm());
    if (a.cone.enabled) rad = std::fmax(rad, (a.port_position_m - c).norm() + a.cone.rule_range_m() + 4.0);
    const double phi = 25.0 * 3.14159265358979323846 / 180.0;
    return c + rad * (std::cos(phi) * u1 + std::sin(phi) * u2);
  }

  //! Body thrust and torque for a commanded velocity (target frame): natural acceleration
  //! cancelled, velocity error over tau, clipped to the box, plume-filtered; attitude PD.
  Control command(const State& x, const Vec3& vcmd, bool brake_ok) const noexcept {
    const Vec3 r = x.segment<3>(kPos), v = x.segment<3>(kVel);
    const Quat q = x.segment<4>(kQuat);
    // Outside the plume zone's pieces (3 x piece_s long) the tracking is slower, for stability.
    Vec3 acc = (vcmd - v) / (brake_ok ? std::fmax(opt_.tau_s, 1.5 * opt_.piece_s) : opt_.tau_s);
    const ApproachRules& a = rules_.rules();
    if constexpr (Dynamics::kRotatingFrame) {
      Vec3 nat = dynamics_.natural_acceleration_mps2(r, v);
      // In the plume zone the axial natural acceleration is not cancelled: the coast profile
      // (coast_speed) counts on it.
      if (!brake_ok) nat -= nat.dot(a.port_axis) * a.port_axis;
      acc -= nat;
    }
    if (!brake_ok) {
      // Never push away from the port along the axis (that thruster exhausts at the port).
      const double along = acc.dot(a.port_axis);
      if (along > 0.0) acc -= along * a.port_axis;
    }
    const Eigen::Matrix3d R = rotation_matrix(q);
    Vec3 thrust = R.transpose() * (acc * craft_.mass_kg);
    // Scale into the box (keeps the direction).
    double s = 1.0;
    for (int i = 0; i < 3; ++i)
      if (std::fabs(thrust[i]) > craft_.max_thrust_N[i]) s = std::fmin(s, craft_.max_thrust_N[i] / std::fabs(thrust[i]));
    thrust *= s;
    if (a.plume.enabled) {
      const Vec3 to_port = a.port_position_m - r;
      const double rho = to_port.norm();
      if (rho <= a.plume.range_m + 1.0 && rho > 1e-9) {
        const double lim = a.plume.half_angle_rad + 3.0 * 3.14159265358979323846 / 180.0;
        for (int k = 0; k < 3; ++k) {
          if (thrust[k] == 0.0) continue;
          const Vec3 exhaust = (thrust[k] > 0.0 ? -1.0 : 1.0) * R.col(k);
          if (std::atan2(exhaust.cross(to_port).norm(), exhaust.dot(to_port)) < lim) thrust[k] = 0.0;
        }
      }
    }
    // Attitude PD toward the goal attitude, body rate toward the goal's.
    const double wn = opt_.attitude_bandwidth_radps;
    const Vec3 err = attitude_error_rad(q, goal_.attitude);
    const Vec3 w = x.segment<3>(kOmega) - goal_.angular_velocity_radps;
    Vec3 torque = craft_.inertia_kgm2 * (-wn * wn * err - 2.0 * 0.9 * wn * w);
    for (int i = 0; i < 3; ++i)
      torque[i] = std::fmax(-craft_.max_torque_Nm[i], std::fmin(craft_.max_torque_Nm[i], torque[i]));
    Control c;
    c.segment<3>(kThrust) = thrust;
    c.segment<3>(kTorque) = torque;
    return c;
  }

  Inner inner_{};
  Model model_{};
  SpacecraftParams craft_{};
  GoalRegion goal_{};
  Dynamics dynamics_{};
  ApproachConstraints rules_{};
  ApproachGuidanceOptions opt_{};
  int attempts_ = 0;
  Report report_{};
};

}  // namespace sbmpo::spacecraft
