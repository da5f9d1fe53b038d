#pragma once
//! @file campaign_summary.hpp
//! A closed-loop campaign's statistics over its runs (run_outcome.hpp): rates, spreads
//! (median, p95, p99, max) of the figures, replan counts.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sbmpo/spacecraft/flight/run_outcome.hpp"

namespace sbmpo::spacecraft {

//! p-quantile (p in [0, 1]) by linear interpolation between order statistics; 0 when empty.
inline double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Spread {
  double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};
inline Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  s.p50 = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  s.p99 = quantile(v, 0.99);
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

//! A campaign's statistics over its runs.
struct CampaignSummary {
  int runs = 0, successes = 0, in_goal = 0;
  int collisions = 0;       //!< runs whose truth touched an obstacle
  int rule_violations = 0;  //!< runs whose truth broke another rule of the checker (approach), no contact
  int aborted = 0;          //!< runs stopped by a limits.hpp bound
  int initial_plans = 0;    //!< runs that planned at t = 0 (replan_at_start)
  Spread delta_v_mps, position_error_m, velocity_error_mps, attitude_error_rad, rate_error_radps;
  Spread replans_per_run, replan_latency_s, replan_expansions, duration_s, initial_plan_latency_s;
  Spread replan_cycle_cpu_s, cycle_cpu_s;  //!< thread CPU time of guidance cycles with / without a replan
  int replans_unsolved = 0, replans_warm = 0, replans_total = 0, initial_plans_unsolved = 0;
  double worst_clearance_m = std::numeric_limits<double>::infinity();
  int replans_uncertified = 0, certification_failures = 0, uncertified_cycles = 0;
  int fallbacks[kFlightModes] = {};  //!< fallbacks entered, by kind, over all runs
  int runs_with_fallback = 0;        //!< runs that entered at least one fallback
  int fallbacks_unverified = 0;      //!< fallbacks entered with no candidate verified
  //! Lowest truth clearance while a fallback was flown, over all runs, m (+inf: none flown).
  double worst_fallback_clearance_m = std::numeric_limits<double>::infinity();
  double success_rate() const noexcept { return runs > 0 ? static_cast<double>(successes) / runs : 0.0; }
};

inline CampaignSummary summarize(const std::vector<RunOutcome>& runs) {
  CampaignSummary s;
  std::vector<double> dv, pe, ve, ae, we, rp, lat, ex, du, init, rcpu, cpu;
  for (const RunOutcome& r : runs) {
    ++s.runs;
    s.successes += r.success ? 1 : 0;
    s.in_goal += r.in_goal ? 1 : 0;
    s.collisions += (!r.collision_free && !r.rule_violation) ? 1 : 0;  // unclassified counts as contact
    s.rule_violations += (!r.collision_free && r.rule_violation) ? 1 : 0;
    s.aborted += r.aborted ? 1 : 0;
    s.replans_unsolved += r.replans_unsolved;
    s.replans_warm += r.replans_warm;
    s.replans_total += r.replans;
    s.initial_plans_unsolved += (r.initial_plan_attempted && !r.initial_plan_solved) ? 1 : 0;
    if (r.initial_plan_attempted) {
      init.push_back(r.initial_plan_latency_s);
      ++s.initial_plans;
    }
    s.worst_clearance_m = std::min(s.worst_clearance_m, r.min_clearance_m);
    s.replans_uncertified += r.replans_uncertified;
    s.certification_failures += r.certification_failures;
    s.uncertified_cycles += r.uncertified_cycles;
    for (int k = 0; k < kFlightModes; ++k) s.fallbacks[k] += r.fallbacks[k];
    s.runs_with_fallback += r.fallbacks_total() > 0 ? 1 : 0;
    s.fallbacks_unverified += r.fallbacks_unverified;
    s.worst_fallback_clearance_m = std::min(s.worst_fallback_clearance_m, r.fallback_min_clearance_m);
    dv.push_back(r.delta_v_mps);
    pe.push_back(r.final_errors.position_m);
    ve.push_back(r.final_errors.velocity_mps);
    ae.push_back(r.final_errors.attitude_rad);
    we.push_back(r.final_errors.angular_velocity_radps);
    rp.push_back(static_cast<double>(r.replans));
    du.push_back(r.duration_s);
    lat.insert(lat.end(), r.replan_latency_s.begin(), r.replan_latency_s.end());
    ex.insert(ex.end(), r.replan_expansions.begin(), r.replan_expansions.end());
    rcpu.insert(rcpu.end(), r.replan_cycle_cpu_s.begin(), r.replan_cycle_cpu_s.end());
    cpu.insert(cpu.end(), r.cycle_cpu_s.begin(), r.cycle_cpu_s.end());
  }
  s.delta_v_mps = spread(dv);
  s.position_error_m = spread(pe);
  s.velocity_error_mps = spread(ve);
  s.attitude_error_rad = spread(ae);
  s.rate_error_radps = spread(we);
  s.replans_per_run = spread(rp);
  s.replan_latency_s = spread(lat);
  s.replan_expansions = spread(ex);
  s.replan_cycle_cpu_s = spread(rcpu);
  s.cycle_cpu_s = spread(cpu);
  s.duration_s = spread(du);
  s.initial_plan_latency_s = spread(init);
  return s;
}

}  // namespace sbmpo::spacecraft
