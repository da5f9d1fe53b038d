#pragma once
//! @file campaign_json.hpp
//! DIR/NAME.closed_loop.json, the summary of a closed-loop campaign (README, "Closed loop"):
//! the settings it ran with (seed included: `seed` is the campaign's, `planner_seed` the
//! planner's), the verdicts (`successes`, `collisions` = runs that touched an obstacle,
//! `rule_violations` = runs that broke another rule of the checker without contact, `aborted`),
//! the spreads, and `runs_csv_fnv1a64`, the digest of NAME.runs.csv (campaign_csv.hpp). A
//! statistic over nothing (no in-flight replan, no plan at t = 0) is null, never 0.

#include <cstdint>
#include <string>

#include "sbmpo/io/campaign_csv.hpp"
#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/io/summary_json.hpp"
#include "sbmpo/spacecraft/closed_loop.hpp"

namespace sbmpo::io {

//! What the campaign JSON says beyond the summary of its runs.
struct CampaignInfo {
  std::string scenario_file, name, mode, dynamics;
  int campaign_runs = 0;
  std::uint64_t seed = 0, planner_seed = 0;
  int run_index = -1;           //!< --run N, or -1
  int shard_k = 0, shard_n = 1; //!< --shard K/N
  double nominal_delta_v_mps = 0.0;
  double nominal_plan_latency_s = 0.0;  //!< planning_time_s of the nominal plan (measured)
  double wall_time_s = 0.0;
  int jobs = 1;
  std::uint64_t runs_csv_digest = 0;
  spacecraft::GoalRegion::Tolerance tolerance;
};

inline Json spread_json(const spacecraft::Spread& s, double scale, bool p99, bool measured = true) {
  if (!measured) return nullptr;
  Json j;
  j["median"] = s.p50 * scale;
  if (p99) j["p99"] = s.p99 * scale;
  else j["p95"] = s.p95 * scale;
  j["max"] = s.max * scale;
  return j;
}

inline Json campaign_json(const CampaignInfo& info, const ClosedLoopSettings& cl, const spacecraft::CampaignSummary& sum,
                          bool open_loop) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  Json j;
  j["scenario"] = info.scenario_file;
  j["name"] = info.name;
  j["mode"] = info.mode;
  j["dynamics"] = info.dynamics;
  j["runs"] = sum.runs;
  j["campaign_runs"] = info.campaign_runs;
  j["seed"] = info.seed;
  j["planner_seed"] = info.planner_seed;
  if (info.run_index >= 0) j["run"] = info.run_index;
  if (info.shard_n > 1) j["shard"] = std::to_string(info.shard_k) + "/" + std::to_string(info.shard_n);
  j["replan_every_s"] = cl.replan_every_s;
  j["replan_budget_s"] = cl.replan_budget_s;
  j["replan_budget_expansions"] = cl.replan_budget_expansions;
  j["replan_budget"] = cl.replan_budget_expansions > 0 ? "expansions" : "wall_clock";  // which one the replans used
  j["control_rate_hz"] = cl.control_rate_hz;
  j["thrust_reserve"] = cl.thrust_reserve;
  j["abort_horizon_s"] = cl.abort_horizon_s;
  j["certify_clearance_fraction"] = cl.certify_clearance_fraction;
  j["approach_margin"] = cl.approach_margin;
  j["replan_goal_scale"] = cl.replan_goal_scale;
  j["replan_improve_iterations"] = cl.replan_improve_iterations;
  const auto& d = cl.dispersions;
  j["dispersions"] = {{"start_position_m", d.start_position_m},
                      {"start_velocity_mps", d.start_velocity_mps},
                      {"start_attitude_deg", d.start_attitude_deg},
                      {"start_angular_velocity_deg_s", d.start_angular_velocity_deg_s},
                      {"navigation_position_m", d.navigation_position_m},
                      {"navigation_velocity_mps", d.navigation_velocity_mps},
                      {"navigation_attitude_deg", d.navigation_attitude_deg},
                      {"navigation_angular_velocity_deg_s", d.navigation_angular_velocity_deg_s},
                      {"thrust_scale", d.thrust_scale},
                      {"thrust_misalignment_deg", d.thrust_misalignment_deg},
                      {"torque_scale", d.torque_scale},
                      {"navigation_correlation_s", d.navigation_correlation_s},
                      {"navigation_bias", d.navigation_bias},
                      {"navigation_range_reference_m", d.navigation_range_reference_m},
                      {"navigation_range_floor", d.navigation_range_floor}};
  j["success_rate"] = sum.success_rate();
  j["successes"] = sum.successes;
  j["failures"] = sum.runs - sum.successes;
  j["in_goal"] = sum.in_goal;
  j["collisions"] = sum.collisions;
  j["rule_violations"] = sum.rule_violations;
  j["aborted"] = sum.aborted;
  j["nominal_delta_v_mps"] = info.nominal_delta_v_mps;
  j["nominal_plan_latency_s"] = info.nominal_plan_latency_s;
  j["delta_v_mps"] = spread_json(sum.delta_v_mps, 1.0, false);
  // L1: sum over the body axes of |F_k| dt / m, what six body-axis thrusters burn (L2 above:
  // one gimballed engine).
  j["propellant_delta_v_mps"] = spread_json(sum.propellant_delta_v_mps, 1.0, false);
  j["delta_v_p95_over_nominal"] =
      info.nominal_delta_v_mps > 0.0 ? Json(sum.delta_v_mps.p95 / info.nominal_delta_v_mps) : Json(nullptr);
  const auto p3 = [](const spacecraft::Spread& sp, double scale) {
    return Json{{"p50", sp.p50 * scale}, {"p95", sp.p95 * scale}, {"max", sp.max * scale}};
  };
  Json fe;
  fe["position_m"] = p3(sum.position_error_m, 1.0);
  fe["velocity_mps"] = p3(sum.velocity_error_mps, 1.0);
  fe["attitude_deg"] = p3(sum.attitude_error_rad, kDeg);
  fe["angular_velocity_deg_s"] = p3(sum.rate_error_radps, kDeg);
  j["final_error"] = fe;
  const auto& tol = info.tolerance;
  j["goal_tolerance"] = {{"position_m", tol.position_m},
                         {"velocity_mps", tol.velocity_mps},
                         {"attitude_deg", tol.attitude_rad * kDeg},
                         {"angular_velocity_deg_s", tol.angular_velocity_radps * kDeg}};
  j["replans_per_run"] = spread_json(sum.replans_per_run, 1.0, false);
  j["replans_total"] = sum.replans_total;
  j["replans_unsolved"] = sum.replans_unsolved;
  j["replans_warm_incumbent"] = sum.replans_warm;
  j["replan_latency_s"] = spread_json(sum.replan_latency_s, 1.0, true, sum.replans_total > 0);
  if (!open_loop) {
    j["initial_plan_latency_s"] = spread_json(sum.initial_plan_latency_s, 1.0, true, sum.initial_plans > 0);
    j["initial_plans_unsolved"] = sum.initial_plans_unsolved;
  }
  j["replan_expansions"] = spread_json(sum.replan_expansions, 1.0, true, sum.replans_total > 0);
  // thread CPU time of the guidance cycles, free of the preemption the wall clock counts
  j["replan_cycle_cpu_s"] = spread_json(sum.replan_cycle_cpu_s, 1.0, true, sum.replans_total > 0);
  j["cycle_cpu_s"] = spread_json(sum.cycle_cpu_s, 1.0, true);
  j["duration_s"] = spread_json(sum.duration_s, 1.0, false);
  j["fallbacks"] = {{"coast", sum.fallbacks[static_cast<int>(spacecraft::FlightMode::Coast)]},
                    {"avoid", sum.fallbacks[static_cast<int>(spacecraft::FlightMode::Avoid)]},
                    {"hold", sum.fallbacks[static_cast<int>(spacecraft::FlightMode::Hold)]}};
  j["runs_with_fallback"] = sum.runs_with_fallback;
  j["fallbacks_unverified"] = sum.fallbacks_unverified;
  if (std::isfinite(sum.worst_fallback_clearance_m)) j["worst_fallback_clearance_m"] = sum.worst_fallback_clearance_m;
  else j["worst_fallback_clearance_m"] = nullptr;
  j["certification_failures"] = sum.certification_failures;
  j["uncertified_cycles"] = sum.uncertified_cycles;
  j["replans_uncertified"] = sum.replans_uncertified;
  if (std::isfinite(sum.worst_clearance_m)) j["worst_obstacle_clearance_m"] = sum.worst_clearance_m;
  else j["worst_obstacle_clearance_m"] = nullptr;
  j["wall_time_s"] = info.wall_time_s;
  j["jobs"] = info.jobs;
  j["runs_csv_fnv1a64"] = hex64(info.runs_csv_digest);
  return j;
}

}  // namespace sbmpo::io
