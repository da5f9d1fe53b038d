// The guidance loop (spacecraft/flight/guidance.hpp): a plan the checker rejects is never flown;
// when no certified replan is available a verified fallback is, and the approach resumes on the
// first certified replan.
#include <gtest/gtest.h>

#include "flight_fixtures.hpp"
#include "sbmpo/spacecraft/flight/guidance.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
using flight_test::Balls;

namespace {

sc::RendezvousSettings settings(int max_iterations) {
  sc::RendezvousSettings s;
  s.max_iterations = max_iterations;
  s.analytic_connection = max_iterations > 1;  // one expansion and no connection: nothing is found
  s.time_budget_s = 0.0;  // no wall clock: a function of the seed
  return s;
}

sc::GuidanceOptions guidance_options(bool supervise) {
  sc::GuidanceOptions g;
  g.replan_every_s = 30.0;
  g.control_rate_hz = 1.0;
  g.supervise = supervise;
  return g;
}

}  // namespace

TEST(Guidance, APopUpObstacleIsNeverFlownInto) {
  Balls field;
  field.add(Eigen::Vector3d(300.0, 300.0, 300.0), 5.0);
  sc::RendezvousPlanner<Balls> planner;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), field, settings(20000)), sbmpo::Status::Ok);
  const auto nominal = planner.plan(sc::paper_start_state());
  ASSERT_TRUE(nominal.solved());
  for (const bool supervise : {true, false}) {
    SCOPED_TRACE(supervise ? "supervised" : "not supervised");
    ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), field, settings(20000)), sbmpo::Status::Ok);
    sc::Replanner<Balls> rp(planner);
    sc::Guidance<Balls, sc::FreeSpace> g(rp, guidance_options(supervise));
    g.start(nominal, 0.0);
    const sc::State x0 = nominal.states[0];
    const sc::CycleReport& c0 = g.cycle(0.0, x0);
    EXPECT_EQ(c0.mode, sc::FlightMode::Nominal);
    EXPECT_FALSE(c0.certification_failed);
    EXPECT_EQ(c0.replan.cause, sc::ReplanCause::None);

    // A ball appears on the plan's path 60 s ahead, and the planner can no longer find a plan
    // (one expansion, no analytic connection): the plan flown so far is rejected and the replan fails.
    const sc::PlanView plan = sc::adopted_plan_view(rp);
    const sc::State x10 = plan.reference_at(g.supervisor().model(), plan.segment_at(10.0), 10.0);
    const sc::State x70 = plan.reference_at(g.supervisor().model(), plan.segment_at(70.0), 70.0);
    Balls popped = field;
    popped.add(x70.segment<3>(sc::kPos), 3.0);
    ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), popped, settings(1)), sbmpo::Status::Ok);
    const sc::CycleReport& c1 = g.cycle(10.0, x10);
    if (!supervise) {
      EXPECT_EQ(c1.mode, sc::FlightMode::Nominal) << "unsupervised, the rejected plan is flown on";
      continue;
    }
    EXPECT_TRUE(c1.certification_failed);
    EXPECT_EQ(c1.replan.cause, sc::ReplanCause::Certification);
    EXPECT_FALSE(c1.replan.solved);
    EXPECT_TRUE(c1.fallback_entered);
    ASSERT_TRUE(sc::is_fallback(c1.mode));
    EXPECT_NE(c1.mode, sc::FlightMode::Hold) << "in open space a coast or a burn clears";
    // What is flown is verified: its prediction from the estimate is clear.
    const sc::FallbackChoice f = g.fallback();
    EXPECT_TRUE(g.supervisor().predict(x10, f.mode == sc::FlightMode::Avoid ? f.direction_T : Eigen::Vector3d::Zero(),
                                       f.burn_s, nullptr));
    EXPECT_GE(f.predicted_clearance_m, popped.margin_m);

    // Retries every 10 s while the planner still fails: the fallback goes on.
    const sc::CycleReport& c2 = g.cycle(15.0, x10);
    EXPECT_EQ(c2.replan.cause, sc::ReplanCause::None) << "no retry before retry_every_s";
    EXPECT_TRUE(sc::is_fallback(c2.mode));
    const sc::CycleReport& c3 = g.cycle(20.0, x10);
    EXPECT_EQ(c3.replan.cause, sc::ReplanCause::Retry);
    EXPECT_TRUE(sc::is_fallback(c3.mode));

    // The planner can plan again: the next retry adopts a certified plan around the ball.
    ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), popped, settings(20000)), sbmpo::Status::Ok);
    const sc::CycleReport& c4 = g.cycle(30.0, x10);
    EXPECT_EQ(c4.replan.cause, sc::ReplanCause::Retry);
    EXPECT_TRUE(c4.replan.solved) << c4.replan.expansions;
    EXPECT_TRUE(c4.replan.certified);
    EXPECT_TRUE(c4.replan.adopted);
    EXPECT_EQ(c4.mode, sc::FlightMode::Replan);
    EXPECT_TRUE(g.supervisor().certify(sc::adopted_plan_view(rp), 30.0, x10).ok);
    const sc::CycleReport& c5 = g.cycle(31.0, x10);
    EXPECT_EQ(c5.mode, sc::FlightMode::Replan);
    EXPECT_FALSE(c5.certification_failed);
  }
}

TEST(Guidance, WhenNoFallbackIsVerifiedAContactFreePlanIsFlownOn) {
  // 1 m/s along +x, 5 s before passing 0.3 m from a ball: the plan keeps the planner's 0.2 m but
  // not the 0.6 m guidance certifies with, and at that speed no fallback keeps 0.6 m either (a
  // burn moves the chaser 0.13 m sideways in 5 s). With a contact checker (no margin) the plan,
  // contact-free, is flown on; without one, the fallback clear the longest.
  Balls planned;
  planned.margin_m = 0.2;
  planned.add(Eigen::Vector3d(0.0, 1.3, 0.0), 1.0);
  Balls certify = planned, contact = planned;
  certify.margin_m = 0.6;
  contact.margin_m = 0.0;
  sc::RendezvousPlanner<Balls> planner;
  ASSERT_EQ(planner.configure(sc::SpacecraftParams{}, sc::paper_goal(), planned, settings(1)), sbmpo::Status::Ok);
  sbmpo::Result<sc::State, sc::Control> plan;
  plan.status = sbmpo::Status::Solved;
  sc::State x0 = flight_test::at_rest(Eigen::Vector3d(-5.0, 0.0, 0.0));
  x0[sc::kVel] = 1.0;
  for (int k = 0; k <= 4; ++k) {
    sc::State x = x0;
    x[sc::kPos] += 5.0 * k;
    plan.states.push_back(x);
    plan.times_s.push_back(5.0 * k);
    if (k < 4) plan.controls.push_back(sc::Control::Zero());
  }
  for (const bool with_contact : {true, false}) {
    SCOPED_TRACE(with_contact ? "with a contact checker" : "without");
    sc::Replanner<Balls> rp(planner);
    sc::Guidance<Balls, sc::FreeSpace> g(rp, guidance_options(true), sc::SpacecraftParams{}, &certify,
                                         with_contact ? &contact : nullptr);
    g.start(plan, 0.0);
    const sc::CycleReport& c = g.cycle(0.0, x0);
    EXPECT_TRUE(c.certification_failed);
    EXPECT_FALSE(c.replan.solved);
    EXPECT_FALSE(g.supervisor().choose_fallback(x0, Eigen::Vector3d(-1.0, 0.0, 0.0)).verified);
    if (with_contact) {
      EXPECT_TRUE(c.flying_uncertified);
      EXPECT_FALSE(c.fallback_entered);
      EXPECT_EQ(c.mode, sc::FlightMode::Nominal);
    } else {
      EXPECT_FALSE(c.flying_uncertified);
      EXPECT_TRUE(c.fallback_entered);
      EXPECT_FALSE(c.fallback.verified);
      EXPECT_TRUE(sc::is_fallback(c.mode));
    }
  }
}
