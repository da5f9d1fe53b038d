#pragma once
//! @file limits.hpp
//! The library's hard bounds on every count, horizon and period whose work grows with it, each
//! derived from what it costs, enforced where the work happens (not only by the YAML reader's
//! Problem::validate), so that the worst single call has a documented bound. The settings layer
//! (problem.hpp, the YAML reader) points its ranges at these constants.
//!
//! | constant | bound | what it bounds | why this value |
//! | --- | --- | --- | --- |
//! | kMinReplanPeriod_s | 1e-3 s | closed-loop replan period | one replan per period: a 1 e4 s run replans at most 1e7 times |
//! | kMaxReplanPeriod_s | 1e5 s | closed-loop replan period | longer than any plan (max_time_factor x the nominal duration) |
//! | kMaxRefinement | 64 | truth RK4 sub-steps per planner sub-step | 16x the default 4; refinement x substeps stays far below INT_MAX |
//! | kMaxTruthSubsteps | 1 << 20 | truth sub-steps of one flown segment | 1e6 RK4 steps, about 0.1 s of work |
//! | kMaxSimulationSteps | 1e7 | loop passes of one simulated run | each pass is one segment or one replan |
//! | kMaxCampaignRuns | 1e6 | runs of a campaign | runs are streamed: memory per run is about 200 B |
//! | kMaxPassiveSafetyHorizon_s | 1e6 s | approach.passive_safety.horizon_s | about 180 LEO orbits; the decision's work is metered anyway |
//! | kMaxDriftEvaluations | 16384 | drift evaluations of one passive-safety decision | about 1 ms per state check; beyond it the state counts as unsafe |
//! | kMaxDriftReportSamples | 65536 | samples of the reported passive-safety margin | about 4 ms per reported state |
//! | kMinMeanMotion_radps | 1e-6 rad/s | HCW mean motion | a 73-day orbit, far beyond GEO (7.3e-5); below it (a denormal, say) the connection's closed forms lose their precision |
//! | kMaxMeanMotion_radps | 0.01 rad/s (inclusive) | HCW mean motion | faster than a 10-minute orbit is no Earth orbit |
//! | kMaxModelSubsteps | 4096 | RK4 sub-steps of one planning edge (model.substeps) | the rotation rule's own cap in substeps_for; one edge then costs about 0.5 ms |

namespace sbmpo::spacecraft::limits {

inline constexpr double kMinReplanPeriod_s = 1e-3;
inline constexpr double kMaxReplanPeriod_s = 1e5;
inline constexpr int kMaxRefinement = 64;
inline constexpr int kMaxTruthSubsteps = 1 << 20;
inline constexpr long long kMaxSimulationSteps = 10000000;
inline constexpr int kMaxCampaignRuns = 1000000;
inline constexpr int kMaxModelSubsteps = 4096;
inline constexpr double kMinMeanMotion_radps = 1e-6;
inline constexpr double kMaxMeanMotion_radps = 0.01;

//! True when n is a mean motion HCW accepts: finite, kMinMeanMotion_radps <= n <= kMaxMeanMotion_radps.
inline constexpr bool mean_motion_ok(double n) noexcept { return n >= kMinMeanMotion_radps && n <= kMaxMeanMotion_radps; }
inline constexpr double kMaxPassiveSafetyHorizon_s = 1e6;
inline constexpr int kMaxDriftEvaluations = 16384;
inline constexpr int kMaxDriftReportSamples = 65536;

}  // namespace sbmpo::spacecraft::limits
