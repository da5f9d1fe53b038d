//! Writes flights of the two-body truth for the independent verifier to replay
//! (scripts/verify/tests/test_truth_replay.py, ctest -R verify_truth_replay):
//!
//!   write_truth_runs OUTDIR
//!
//! Each flight is OUTDIR/NAME.csv (the plan CSV layout: t, the 13 relative-state columns in T,
//! then the APPLIED body thrust and torque held from that row to the next; one row per actuator
//! piece) and OUTDIR/NAME.json (the truth's settings, the spacecraft, and the tolerance the
//! agreement is held to). The flights are made to exercise what a replay can get wrong: J2, an
//! eccentric target, the gravity-gradient torque, an asymmetric body slewing, pulse-width
//! modulated thrust with noise (controls switching within each control period), a day's coast.
//! Exit status 0 when every file was written, 1 otherwise (one line on stderr).
#include <cmath>
#include <cstdio>
#include <string>

#include "sbmpo/spacecraft/sim/sim.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

struct Flight {
  std::string name;
  sim::TwoBodyOptions truth;
  sc::SpacecraftParams craft;
  sc::State start;
  double duration_s = 0.0;
  double period_s = 1.0;
  bool controlled = true;  //!< a PD law through the thrusters; false: a coast
  sim::ThrusterOptions thrusters;
  double position_tol_m = 0.0, velocity_tol_mps = 0.0, attitude_tol_rad = 0.0, rate_tol_radps = 0.0;
};

//! The commanded control: thrust toward a point moving along -y from y0 to y1 and a torque
//! slewing the body to a yaw that grows with time (body axes).
sc::Control pd_command(const sc::State& x, double t, const Flight& f) {
  const double y0 = f.start[sc::kPos + 1], y1 = 0.1 * y0;
  const double s = std::min(1.0, t / f.duration_s);
  const Eigen::Vector3d ref(0.0, y0 + s * (y1 - y0), 0.0);
  const Eigen::Vector3d vref(0.0, (y1 - y0) / f.duration_s, 0.0);
  const Eigen::Vector3d a_T = -4e-4 * (x.segment<3>(sc::kPos) - ref) - 4e-2 * (x.segment<3>(sc::kVel) - vref);
  const sc::Quat q = x.segment<4>(sc::kQuat);
  sc::Control u = sc::Control::Zero();
  u.segment<3>(sc::kThrust) = f.craft.mass_kg * sc::rotate(sc::quat_conjugate(q), a_T);
  const sc::Quat q_ref = sc::quat_from_euler_zyx_rad(0.6 * s, 0.2 * s, 0.0);
  const Eigen::Vector3d phi = sc::attitude_error_rad(q, q_ref);
  u.segment<3>(sc::kTorque) = -0.02 * phi - 0.6 * x.segment<3>(sc::kOmega);
  for (int k = 0; k < 6; ++k) {
    const double lim = k < 3 ? f.craft.max_thrust_N[k] : f.craft.max_torque_Nm[k - 3];
    u[k] = std::max(-lim, std::min(lim, u[k]));
  }
  return u;
}

void row(std::FILE* out, double t, const sc::State& x, const sc::Control& u) {
  std::fprintf(out, "%.17g", t);
  for (int i = 0; i < 13; ++i) std::fprintf(out, ",%.17g", x[i]);
  for (int i = 0; i < 6; ++i) std::fprintf(out, ",%.17g", u[i]);
  std::fprintf(out, "\n");
}

bool write(const std::string& dir, const Flight& f) {
  sim::TwoBodyPlant plant(f.craft, f.truth);
  if (!plant.ok()) {
    std::fprintf(stderr, "%s: %s\n", f.name.c_str(), plant.error());
    return false;
  }
  const std::string csv = dir + "/" + f.name + ".csv", json = dir + "/" + f.name + ".json";
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "%s: cannot write\n", csv.c_str());
    return false;
  }
  std::fprintf(out, "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ux,uy,uz,taux,tauy,tauz\n");
  plant.reset(f.start, 0.0);
  sim::ThrusterActuator act(f.thrusters, f.craft, 2024);
  const int periods = static_cast<int>(std::lround(f.duration_s / f.period_s));
  double t = 0.0;
  for (int k = 0; k < periods; ++k) {
    const sc::Control cmd = f.controlled ? pd_command(plant.state(), plant.time_s(), f) : sc::Control::Zero();
    sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
    const int n = act.apply(cmd, f.period_s, pieces);
    for (int i = 0; i < n; ++i) {
      const sc::ActuatorPiece& p = pieces[i];
      row(out, t, plant.state(), p.applied_body);
      plant.advance(p.applied_body, p.duration_s);
      t += p.duration_s;
    }
  }
  row(out, t, plant.state(), sc::Control::Zero());
  const bool closed = std::fclose(out) == 0;
  if (!plant.ok() || !closed) {
    std::fprintf(stderr, "%s: the flight failed (%s)\n", f.name.c_str(), sbmpo::adaptive_status_name(plant.status()));
    return false;
  }
  std::FILE* js = std::fopen(json.c_str(), "w");
  if (js == nullptr) {
    std::fprintf(stderr, "%s: cannot write\n", json.c_str());
    return false;
  }
  const sim::OrbitElements& el = plant.elements();
  const double deg = 180.0 / sim::kPi;
  const Eigen::Matrix3d& j = f.craft.inertia_kgm2;
  std::fprintf(js,
               "{\n  \"name\": \"%s\",\n  \"truth\": {\"model\": \"two_body\", \"j2\": %s, \"gravity_gradient\": %s, "
               "\"tolerance\": %.17g,\n    \"elements\": {\"semi_major_axis_m\": %.17g, \"eccentricity\": %.17g, "
               "\"inclination_deg\": %.17g, \"raan_deg\": %.17g, \"arg_perigee_deg\": %.17g, \"true_anomaly_deg\": %.17g}},\n"
               "  \"spacecraft\": {\"mass_kg\": %.17g, \"inertia_kgm2\": [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], "
               "[%.17g, %.17g, %.17g]]},\n"
               "  \"agreement\": {\"position_m\": %g, \"velocity_mps\": %g, \"attitude_rad\": %g, \"rate_radps\": %g},\n"
               "  \"steps\": {\"accepted\": %ld, \"rejected\": %ld}\n}\n",
               f.name.c_str(), f.truth.j2 ? "true" : "false", f.truth.gravity_gradient ? "true" : "false", f.truth.tolerance,
               el.semi_major_axis_m, el.eccentricity, el.inclination_rad * deg, el.raan_rad * deg, el.arg_perigee_rad * deg,
               el.true_anomaly_rad * deg, f.craft.mass_kg, j(0, 0), j(0, 1), j(0, 2), j(1, 0), j(1, 1), j(1, 2), j(2, 0),
               j(2, 1), j(2, 2), f.position_tol_m, f.velocity_tol_mps, f.attitude_tol_rad, f.rate_tol_radps,
               plant.steps_accepted(), plant.steps_rejected());
  return std::fclose(js) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_truth_runs OUTDIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const double n400 = sc::Hcw::for_altitude_km(400.0).mean_motion_radps;
  sc::State start = sc::State::Zero();
  start[sc::kQuat] = 1.0;

  // 1. A 15-minute controlled approach from 200 m behind, J2, a slightly eccentric target, PWM
  //    thrusters with a 0.01 N s minimum impulse and 2 % pulse noise, a slewing asymmetric body.
  Flight a;
  a.name = "approach_pwm_j2";
  a.truth.mean_motion_radps = n400;
  a.truth.j2 = true;
  a.truth.target.eccentricity = 0.001;
  a.truth.target.arg_perigee_rad = 0.4;
  a.craft.inertia_kgm2 = Eigen::Vector3d(14.0, 17.0, 20.0).asDiagonal();
  a.start = start;
  a.start.segment<3>(sc::kPos) = Eigen::Vector3d(3.0, -200.0, -2.0);
  a.start.segment<3>(sc::kVel) = Eigen::Vector3d(0.002, 0.05, 0.001);
  // Measured agreement (2026-12): 4.6e-8 m, 7e-11 m/s, 8e-15 rad, 9e-18 rad/s; the tolerances
  // are the C++ truth's own error at its default tolerance (1e-10) with a margin.
  a.duration_s = 900.0;
  a.period_s = 6.0;
  a.thrusters.min_impulse_Ns = 0.01;
  a.thrusters.noise = 0.02;
  a.position_tol_m = 1e-6;
  a.velocity_tol_mps = 1e-9;
  a.attitude_tol_rad = 1e-10;
  a.rate_tol_radps = 1e-12;

  // 2. A day's coast 1 km off, J2, e = 0.05, the gravity-gradient torque on a tumbling body.
  Flight b;
  b.name = "coast_day_j2_eccentric";
  b.truth.mean_motion_radps = n400;
  b.truth.j2 = true;
  b.truth.gravity_gradient = true;
  b.truth.target.semi_major_axis_m = 7.2e6;
  b.truth.target.eccentricity = 0.05;
  b.truth.target.inclination_rad = 97.0 * sim::kPi / 180.0;
  b.truth.target.raan_rad = 1.0;
  b.truth.target.true_anomaly_rad = 2.0;
  b.craft.inertia_kgm2 = Eigen::Vector3d(10.0, 16.0, 21.0).asDiagonal();
  b.craft.inertia_kgm2(0, 2) = b.craft.inertia_kgm2(2, 0) = 0.7;
  b.start = start;
  b.start.segment<3>(sc::kPos) = Eigen::Vector3d(-600.0, 800.0, 100.0);
  b.start.segment<3>(sc::kVel) = Eigen::Vector3d(0.1, 0.5, -0.05);
  b.start.segment<4>(sc::kQuat) = sc::quat_from_euler_zyx_rad(0.3, -1.0, 2.0);
  b.start.segment<3>(sc::kOmega) = Eigen::Vector3d(0.01, -0.004, 0.006);
  b.duration_s = 86400.0;
  b.period_s = 900.0;
  b.controlled = false;
  // Measured: 3.7e-6 m, 5e-10 m/s, 2.8e-7 rad, 4e-10 rad/s after the day (177 km travelled, a
  // tumbling asymmetric body whose attitude error grows with time).
  b.position_tol_m = 1e-4;
  b.velocity_tol_mps = 1e-8;
  b.attitude_tol_rad = 2e-6;
  b.rate_tol_radps = 4e-9;

  // 3. Five minutes of leading pulses on a circular two-body orbit without J2, large torques.
  Flight c = a;
  c.name = "slew_leading_pulses";
  c.truth = sim::TwoBodyOptions{};
  c.truth.mean_motion_radps = n400;
  c.truth.target.inclination_rad = 0.0;
  c.duration_s = 300.0;
  c.period_s = 2.0;
  c.thrusters.alignment = sim::PulseAlignment::Leading;
  c.thrusters.noise = 0.0;

  bool ok = true;
  for (const Flight* f : {&a, &b, &c}) ok = write(dir, *f) && ok;
  return ok ? 0 : 1;
}
