// Two planners planning at once, in two threads, built with -fsanitize=thread by CI (.ci/run):
// the library keeps no shared mutable state (no statics written by plan(), no global RNG), so
// ThreadSanitizer reports no race and each thread's plan is bit-identical to the same plan made
// alone. Obstacles: the obstacle field of paper scenario (b), one copy per planner, and one
// shared read-only field planned in by both threads at once (checkers are const in plan()).
// Exit status 0 on success; ThreadSanitizer's own report and exit code on a race.
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "sbmpo/spacecraft/constraints/obstacle_field.hpp"
#include "sbmpo/spacecraft/rendezvous.hpp"
#include "sbmpo/spacecraft/scenarios.hpp"

namespace sc = sbmpo::spacecraft;
using Planner = sc::RendezvousPlanner<sc::ObstacleField>;

namespace {

sc::RendezvousSettings settings(sc::Objective o, std::uint64_t seed) {
  sc::RendezvousSettings s;  // the library defaults, stopped by iterations only (not the clock)
  s.objective = o;
  s.seed = seed;
  s.max_iterations = 20000;
  s.improve_iterations = 300;
  s.time_budget_s = 0.0;
  return s;
}

sc::ObstacleField field_b() {
  sc::Problem p;  // the defaults: the paper's spacecraft, 0.5 m clearance, eq. (10) on
  for (const auto& sph : sc::paper_clutter(1)) {
    sc::Obstacle o;
    o.shape = sc::obstacles::Sphere{sph.center_m, sph.radius_m};
    p.obstacles.push_back(o);
  }
  sc::ObstacleField f;
  if (sc::make_obstacle_field(p, f)) std::fprintf(stderr, "two_planners: field build failed\n");
  return f;
}

struct Outcome {
  sbmpo::Status status{};
  std::vector<double> bits;
};

Outcome plan_once(const sc::ObstacleField& field, sc::Objective o, std::uint64_t seed) {
  Planner p;
  Outcome out;
  if (p.configure(sc::SpacecraftParams{}, sc::paper_goal(), field, settings(o, seed)) != sbmpo::Status::Ok) {
    out.status = sbmpo::Status::InvalidParameters;
    return out;
  }
  const auto& r = p.plan(sc::paper_start_state());
  out.status = r.status;
  for (const auto& x : r.states) out.bits.insert(out.bits.end(), x.data(), x.data() + x.size());
  for (const auto& u : r.controls) out.bits.insert(out.bits.end(), u.data(), u.data() + u.size());
  out.bits.push_back(r.cost);
  return out;
}

bool same(const Outcome& a, const Outcome& b) {
  return a.status == b.status && a.bits.size() == b.bits.size() &&
         std::memcmp(a.bits.data(), b.bits.data(), a.bits.size() * sizeof(double)) == 0;
}

}  // namespace

int main() {
  const sc::ObstacleField shared = field_b();
  const Outcome alone_t = plan_once(shared, sc::Objective::MinTime, 1);
  const Outcome alone_d = plan_once(shared, sc::Objective::MinDistance, 2);
  Outcome par_t, par_d;
  std::thread a([&] { par_t = plan_once(shared, sc::Objective::MinTime, 1); });
  std::thread b([&] { par_d = plan_once(shared, sc::Objective::MinDistance, 2); });
  a.join();
  b.join();
  const bool identical = same(alone_t, par_t) && same(alone_d, par_d);
  const bool solved = alone_t.status == sbmpo::Status::Solved && alone_d.status == sbmpo::Status::Solved;
  std::printf("two_planners: min-time %s, min-distance %s; the parallel plans are %s the sequential ones\n",
              sbmpo::to_string(alone_t.status), sbmpo::to_string(alone_d.status),
              identical ? "bit-identical to" : "DIFFERENT from");
  return identical && solved ? 0 : 1;
}
