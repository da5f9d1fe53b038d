#pragma once
//! @file campaign_csv.hpp
//! The text files of a closed-loop campaign (`sbmpo-plan SCENARIO.yaml --closed-loop --out DIR`):
//!  - `run_csv_text`: DIR/NAME/run-NNN.csv, the executed truth of one run: the trajectory CSV's
//!    columns with the APPLIED controls in ux..tauz (what the truth was integrated with), then
//!    the commanded ones (cmd_ux..cmd_tauz);
//!  - `runs_csv_row`: one row of DIR/NAME.runs.csv per run, header kRunsHeader. A latency that
//!    was never measured (no in-flight replan; no plan at t = 0) is `n/a`, never 0. The column
//!    `run_file_fnv1a64` is the FNV-1a 64-bit digest of that run's run-NNN.csv, and the JSON
//!    records the digest of NAME.runs.csv (`runs_csv_fnv1a64`), so a folder that mixes files of
//!    two campaigns is detected (scripts/verify/verify_campaign.py).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "sbmpo/io/batch_csv.hpp"
#include "sbmpo/io/trajectory_csv.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"

namespace sbmpo::io {

//! FNV-1a, 64 bits, continued from `h` (start with kFnvOffset).
inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnvOffset) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}
inline std::string hex64(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

//! After the trajectory CSV's columns (the APPLIED controls in ux..tauz, what the truth was
//! integrated with): the commanded controls, the guidance mode the row was flown in (nominal,
//! replan, coast, avoid, hold) and the navigation estimate guidance flew it from.
inline constexpr const char* kRunHeaderExtra =
    ",cmd_ux,cmd_uy,cmd_uz,cmd_taux,cmd_tauy,cmd_tauz,mode,est_x,est_y,est_z,est_vx,est_vy,est_vz,est_qw,est_qx,est_qy,"
    "est_qz,est_wx,est_wy,est_wz";

inline std::string run_csv_text(const spacecraft::RunOutcome& r) {
  std::string text = std::string(kTrajectoryHeader) + kRunHeaderExtra + "\n";
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    text += g17(r.times_s[i]);
    for (int k = 0; k < 13; ++k) text += ',' + g17(r.states[i][k]);
    for (int k = 0; k < 6; ++k) text += ',' + g17(r.applied[i][k]);
    for (int k = 0; k < 6; ++k) text += ',' + g17(r.commanded[i][k]);
    text += std::string(",") + (i < r.modes.size() ? spacecraft::to_string(r.modes[i]) : "");
    for (int k = 0; k < 13; ++k) text += ',' + (i < r.estimates.size() ? g17(r.estimates[i][k]) : std::string());
    text += '\n';
  }
  return text;
}

inline constexpr const char* kRunsHeader =
    "run,seed,success,in_goal,collision_free,obstacle_contact,rule_violation,duration_s,delta_v_mps,"
    "final_position_error_m,final_velocity_error_mps,final_attitude_error_deg,final_angular_velocity_error_deg_s,"
    "replans,replans_unsolved,replan_latency_median_s,replan_latency_max_s,initial_plan_latency_s,min_clearance_m,"
    "thrust_scale_x,thrust_scale_y,thrust_scale_z,misalignment_deg,torque_scale_x,torque_scale_y,torque_scale_z,"
    "fallbacks_coast,fallbacks_avoid,fallbacks_hold,fallback_time_s,fallback_min_clearance_m,certification_failures,"
    "replans_uncertified,run_file_fnv1a64\n";

//! `run_file_digest`: fnv1a64 of the run's run-NNN.csv text.
inline std::string runs_csv_row(const spacecraft::RunOutcome& r, std::uint64_t run_file_digest) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const auto g = [](double v) { return std::isfinite(v) ? csv_num(v) : std::string(); };
  const auto b = [](bool v) { return std::string(v ? "1" : "0"); };
  const bool replanned = !r.replan_latency_s.empty();
  const spacecraft::Spread lat = spacecraft::spread(r.replan_latency_s);
  const double mis = 2.0 * std::acos(std::min(1.0, std::fabs(r.draws.thrust_misalignment[0]))) * kDeg;
  std::string row = std::to_string(r.index) + ',' + std::to_string(r.seed) + ',' + b(r.success) + ',' + b(r.in_goal) +
                    ',' + b(r.collision_free) + ',' + b(r.obstacle_contact) + ',' + b(r.rule_violation) + ',' +
                    g(r.duration_s) + ',' + g(r.delta_v_mps) + ',' + g(r.final_errors.position_m) + ',' +
                    g(r.final_errors.velocity_mps) + ',' + g(r.final_errors.attitude_rad * kDeg) + ',' +
                    g(r.final_errors.angular_velocity_radps * kDeg) + ',' + std::to_string(r.replans) + ',' +
                    std::to_string(r.replans_unsolved) + ',' + (replanned ? g(lat.p50) : "n/a") + ',' +
                    (replanned ? g(lat.max) : "n/a") + ',' +
                    (r.initial_plan_attempted ? g(r.initial_plan_latency_s) : "n/a") + ',' + g(r.min_clearance_m);
  for (int k = 0; k < 3; ++k) row += ',' + g(r.draws.thrust_scale[k]);
  row += ',' + g(mis);
  for (int k = 0; k < 3; ++k) row += ',' + g(r.draws.torque_scale[k]);
  for (const spacecraft::FlightMode m :
       {spacecraft::FlightMode::Coast, spacecraft::FlightMode::Avoid, spacecraft::FlightMode::Hold})
    row += ',' + std::to_string(r.fallbacks[static_cast<int>(m)]);
  row += ',' + g(r.fallback_time_s) + ',' + g(r.fallback_min_clearance_m) + ',' + std::to_string(r.certification_failures) +
         ',' + std::to_string(r.replans_uncertified);
  return row + ',' + hex64(run_file_digest) + '\n';
}

}  // namespace sbmpo::io
