// A plan depends only on its inputs and its seed: the same facade planning again, and fresh
// facades, give bit-identical results for every objective, with the analytic connection on and
// off, with the anytime improvement on (stopped by iterations, not by the clock). Before the
// connector's attempt counter was reset per plan, the minimum-time plan alternated between two
// answers on one object (212.87 s and 215.99 s).
#include <gtest/gtest.h>

#include <cstring>

#include "sbmpo/spacecraft/rendezvous.hpp"

namespace sc = sbmpo::spacecraft;

namespace {

bool same_bits(const sc::RendezvousPlanner<>::ResultType& a,
               const sc::RendezvousPlanner<>::ResultType& b) {
  if (a.status != b.status || a.states.size() != b.states.size() || a.nodes != b.nodes ||
      a.iterations != b.iterations)
    return false;
  for (std::size_t i = 0; i < a.states.size(); ++i)
    if (std::memcmp(a.states[i].data(), b.states[i].data(), sizeof(double) * 13) != 0) return false;
  for (std::size_t i = 0; i < a.controls.size(); ++i)
    if (std::memcmp(a.controls[i].data(), b.controls[i].data(), sizeof(double) * 6) != 0) return false;
  for (std::size_t i = 0; i < a.times_s.size(); ++i)
    if (std::memcmp(&a.times_s[i], &b.times_s[i], sizeof(double)) != 0) return false;
  return std::memcmp(&a.cost, &b.cost, sizeof(double)) == 0;
}

sc::RendezvousSettings settings(sc::Objective o, bool connect) {
  sc::RendezvousSettings s;
  s.objective = o;
  s.analytic_connection = connect;
  s.guided_samples = 6;
  s.samples_per_expansion = 12;
  s.corner_samples = 4;
  s.heuristic_weight = 2.0;
  s.improve_iterations = 300;
  s.max_iterations = 4000;
  s.time_budget_s = 0.0;
  return s;
}

}  // namespace

TEST(ScDeterminism, RepeatedAndFreshPlansAreBitIdentical) {
  for (sc::Objective o : {sc::Objective::MinTime, sc::Objective::MinDistance, sc::Objective::MinFuel}) {
    for (bool connect : {true, false}) {
      SCOPED_TRACE(testing::Message() << "objective " << static_cast<int>(o) << " connect " << connect);
      const sc::RendezvousSettings s = settings(o, connect);
      sc::RendezvousPlanner<> one;
      ASSERT_EQ(one.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s),
                sbmpo::Status::Ok);
      const auto first = one.plan(sc::paper_start_state());  // a copy
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(first, one.plan(sc::paper_start_state())));
      // a plan from elsewhere in between does not change the next one
      sc::State other = sc::paper_start_state();
      other[sc::kPos] += 20.0;
      (void)one.plan(other);
      EXPECT_TRUE(same_bits(first, one.plan(sc::paper_start_state())));
      for (int k = 0; k < 2; ++k) {
        sc::RendezvousPlanner<> fresh;
        ASSERT_EQ(fresh.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s),
                  sbmpo::Status::Ok);
        EXPECT_TRUE(same_bits(first, fresh.plan(sc::paper_start_state())));
      }
      // reconfiguring the same object (memory reused) gives the same plan too
      ASSERT_EQ(one.configure(sc::SpacecraftParams{}, sc::paper_goal(), sc::NoObstacles{}, s),
                sbmpo::Status::Ok);
      EXPECT_TRUE(same_bits(first, one.plan(sc::paper_start_state())));
    }
  }
}
