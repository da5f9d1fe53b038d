// sbmpo against OMPL, in one process, on the same problem definitions.
//
//   compare [--quick] [--seeds N] [--budget S] [--logdir DIR] [--no-results]
//
// 1. Table 1 unicycle (sbmpo/models/unicycle.hpp, Table1Scenario): sbmpo; OMPL geometric RRT*
//    in R^2 with the same circles inflated by the robot radius (exact segment checks), at
//    several time budgets; OMPL control RRT and SST on eq. (1) with the same 0.5 s step, control
//    bounds and exact edge checks.
// 2. 6-DOF rendezvous, scenarios (a) and (b) of rendezvous_problem.hpp: sbmpo (RendezvousPlanner
//    facade) and OMPL control SST, RRT and KPIECE1 (projection onto position). OMPL propagates
//    with the very model sbmpo plans with (SpacecraftModel<ObstacleField>::propagate: RK4, the
//    same step, the same obstacle and eq. (10) checks) and has the same goal region.
//
// Each OMPL run stops at its first exact solution or at its time budget. Writes OMPL benchmark
// logs into DIR (default bench/logs), prints the tables and replaces the "compare" (or
// "compare-quick") section of bench/RESULTS.md.
#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench_report.hpp"
#include "table1_problem.hpp"
#ifdef SBMPO_BENCH_RENDEZVOUS
#include "rendezvous_problem.hpp"
#endif

#ifndef SBMPO_BENCH_SOURCE_DIR
#define SBMPO_BENCH_SOURCE_DIR "bench"
#endif

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v, const char* fmt = "%.6g") {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return "inf";
  return bench::format(fmt, v);
}

//! One run of any planner, in the units of its problem.
struct Run {
  bool exact = false;          //!< an exact solution inside the goal region
  bool approximate = false;    //!< OMPL: only an approximate solution
  double time_s = kNaN;        //!< wall time of the run (to the first exact solution if any)
  double first_s = kNaN;       //!< time to the first exact solution
  double cost = kNaN;          //!< path length (m) or duration (s) of the returned solution
  double length_m = kNaN;
  double goal_distance = kNaN; //!< OMPL's solution difference (0 when exact)
  double match_s = kNaN;       //!< RRT*: first time its cost was <= sbmpo's median
  double err_pos = kNaN, err_vel = kNaN, err_att = kNaN, err_rate = kNaN;
  long long states = 0;        //!< tree / graph size
  int status = 0;              //!< ompl::base::PlannerStatus::StatusType
};

//! Run a control planner until its first exact solution or `budget_s`, filling the timing and
//! outcome fields of `r`.
ob::PlannerStatus solve_until_exact(oc::SimpleSetup& ss, double budget_s, Run& r) {
  const auto t0 = Clock::now();
  const ob::PlannerStatus st = ss.solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(budget_s),
      ob::exactSolnPlannerTerminationCondition(ss.getProblemDefinition())));
  r.time_s = since(t0);
  r.exact = ss.haveExactSolutionPath();
  r.approximate = !r.exact && ss.haveSolutionPath();
  if (r.exact) r.first_s = r.time_s;
  return st;
}

struct Series {
  std::string name;      //!< OMPL log planner name
  std::string label;     //!< table label
  double budget_s = 0.0;
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<Run> runs;
};

int status_of(const Run& r) {
  if (r.exact) return ob::PlannerStatus::EXACT_SOLUTION;
  if (r.approximate) return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  return ob::PlannerStatus::TIMEOUT;
}

bench::LogPlanner to_log(const Series& s, bool six_dof) {
  bench::LogPlanner p;
  p.name = s.name;
  p.common = s.settings;
  p.properties = {"time REAL", "solved BOOLEAN", "approximate solution BOOLEAN",
                  "solution difference REAL", "solution length REAL", "status ENUM",
                  "time to first exact solution REAL", "final cost REAL", "graph states INTEGER"};
  if (six_dof)
    for (const char* e : {"final position error REAL", "final velocity error REAL",
                          "final attitude error REAL", "final angular velocity error REAL"})
      p.properties.push_back(e);
  else
    p.properties.push_back("time to match sbmpo length REAL");
  for (const Run& r : s.runs) {
    std::vector<std::string> v = {num(r.time_s),
                                  (r.exact || r.approximate) ? "1" : "0",
                                  r.approximate ? "1" : "0",
                                  num(r.goal_distance),
                                  num(r.length_m),
                                  std::to_string(status_of(r)),
                                  num(r.first_s),
                                  num(r.cost),
                                  std::to_string(r.states)};
    if (six_dof) {
      for (double e : {r.err_pos, r.err_vel, r.err_att, r.err_rate}) v.push_back(num(e));
    } else {
      v.push_back(num(r.match_s));
    }
    p.runs.push_back(v);
  }
  return p;
}

// ============================== Table 1 unicycle ===============================================

const sbmpo::models::Table1Scenario kT1;

//! Exact straight-segment check of the inflated circles (what the sbmpo model does per edge).
class SegmentValidator : public ob::MotionValidator {
 public:
  explicit SegmentValidator(const ob::SpaceInformationPtr& si) : ob::MotionValidator(si) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const double* p = a->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* q = b->as<ob::RealVectorStateSpace::StateType>()->values;
    const bool ok = kT1.model.segment_free(p[0], p[1], q[0], q[1]);
    if (ok) ++valid_;
    else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      si_->copyState(last.first, a);
      last.second = 0.0;
    }
    return ok;
  }
};

double disc_distance(double x, double y) {
  return std::max(0.0, std::hypot(x - kT1.goal.goal_x_m, y - kT1.goal.goal_y_m) - kT1.goal.goal_radius_m);
}

Run run_rrtstar(double budget_s, double sbmpo_length) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds b(2);
  b.setLow(0, kT1.model.x_min_m);
  b.setHigh(0, kT1.model.x_max_m);
  b.setLow(1, kT1.model.y_min_m);
  b.setHigh(1, kT1.model.y_max_m);
  space->setBounds(b);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker([](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return kT1.model.point_free(v[0], v[1]);
  });
  si->setMotionValidator(std::make_shared<SegmentValidator>(si));
  ob::ScopedState<> start(space), goal(space);
  start[0] = kT1.start[0];
  start[1] = kT1.start[1];
  goal[0] = kT1.goal.goal_x_m;
  goal[1] = kT1.goal.goal_y_m;
  ss.setStartAndGoalStates(start, goal, kT1.goal.goal_radius_m);
  ss.getProblemDefinition()->setOptimizationObjective(
      std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto planner = std::make_shared<og::RRTstar>(si);
  ss.setPlanner(planner);
  ss.setup();
  Run r;
  Clock::time_point t0;
  ss.getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost c) {
        const double t = since(t0);
        if (std::isnan(r.first_s)) r.first_s = t;
        if (std::isnan(r.match_s) && c.value() <= sbmpo_length) r.match_s = t;
      });
  t0 = Clock::now();
  const ob::PlannerStatus st = ss.solve(ob::timedPlannerTerminationCondition(budget_s));
  r.time_s = since(t0);
  r.exact = ss.haveExactSolutionPath();
  r.approximate = !r.exact && ss.haveSolutionPath();
  if (ss.haveSolutionPath()) {
    r.length_m = ss.getSolutionPath().length();
    r.cost = r.length_m;
    r.goal_distance = ss.getProblemDefinition()->getSolutionDifference();
    if (r.exact) r.goal_distance = 0.0;
  }
  ob::PlannerData pd(si);
  planner->getPlannerData(pd);
  r.states = static_cast<long long>(pd.numVertices());
  r.status = static_cast<ob::PlannerStatus::StatusType>(st);
  return r;
}

//! Eq. (1) as an OMPL propagator; an edge that leaves the free space yields a NaN state, which
//! the validity checker rejects (so OMPL's per-step validity test is the sbmpo edge test).
class UnicyclePropagator : public oc::StatePropagator {
 public:
  explicit UnicyclePropagator(const oc::SpaceInformationPtr& si) : oc::StatePropagator(si) {}
  void propagate(const ob::State* s, const oc::Control* c, double duration,
                 ob::State* result) const override {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    const double* u = c->as<oc::RealVectorControlSpace::ControlType>()->values;
    using sbmpo::models::Unicycle;
    Unicycle::State x(se2->getX(), se2->getY(), se2->getYaw());
    const int steps = std::max(1, static_cast<int>(std::lround(duration / kT1.step_s)));
    bool ok = true;
    for (int k = 0; k < steps && ok; ++k) {
      Unicycle::State next;
      ok = kT1.model.propagate(x, Unicycle::Control(u[0], u[1]), kT1.step_s, next);
      x = next;
    }
    auto* out = result->as<ob::SE2StateSpace::StateType>();
    out->setX(ok ? x[0] : kNaN);
    out->setY(ok ? x[1] : kNaN);
    out->setYaw(x[2]);
    si_->getStateSpace()->as<ob::SE2StateSpace>()->as<ob::SO2StateSpace>(1)->enforceBounds(
        out->as<ob::SO2StateSpace::StateType>(1));
  }
};

class DiscGoal : public ob::GoalRegion {
 public:
  explicit DiscGoal(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) { setThreshold(1e-12); }
  double distanceGoal(const ob::State* s) const override {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return disc_distance(se2->getX(), se2->getY());
  }
};

template <class P>
Run run_unicycle_control(double budget_s) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, kT1.model.x_min_m);
  b.setHigh(0, kT1.model.x_max_m);
  b.setLow(1, kT1.model.y_min_m);
  b.setHigh(1, kT1.model.y_max_m);
  space->setBounds(b);
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds cb(2);
  cb.setLow(0, 0.0);
  cb.setHigh(0, kT1.v_max_mps);
  cb.setLow(1, -kT1.w_max_radps);
  cb.setHigh(1, kT1.w_max_radps);
  cspace->setBounds(cb);
  oc::SimpleSetup ss(cspace);
  const oc::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStatePropagator(std::make_shared<UnicyclePropagator>(si));
  ss.setStateValidityChecker([](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return std::isfinite(se2->getX()) && kT1.model.point_free(se2->getX(), se2->getY());
  });
  si->setPropagationStepSize(kT1.step_s);
  si->setMinMaxControlDuration(1, 10);
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(kT1.start[0], kT1.start[1]);
  start->setYaw(kT1.start[2]);
  ss.setStartState(start);
  ss.setGoal(std::make_shared<DiscGoal>(si));
  auto planner = std::make_shared<P>(si);
  ss.setPlanner(planner);
  ss.setup();
  Run r;
  const ob::PlannerStatus st = solve_until_exact(ss, budget_s, r);
  if (ss.haveSolutionPath()) {
    oc::PathControl path = ss.getSolutionPath();
    path.interpolate();  // one state per 0.5 s step: eq. (1) moves on straight segments
    double len = 0.0;
    for (std::size_t i = 1; i < path.getStateCount(); ++i) {
      const auto* a = path.getState(i - 1)->as<ob::SE2StateSpace::StateType>();
      const auto* c = path.getState(i)->as<ob::SE2StateSpace::StateType>();
      len += std::hypot(c->getX() - a->getX(), c->getY() - a->getY());
    }
    r.length_m = r.cost = len;
    const auto* last = path.getStates().back()->as<ob::SE2StateSpace::StateType>();
    r.goal_distance = disc_distance(last->getX(), last->getY());
  }
  ob::PlannerData pd(si);
  planner->getPlannerData(pd);
  r.states = static_cast<long long>(pd.numVertices());
  r.status = static_cast<ob::PlannerStatus::StatusType>(st);
  return r;
}

// ============================== 6-DOF rendezvous ===============================================
#ifdef SBMPO_BENCH_RENDEZVOUS

namespace sc = bench::sc;

//! State space: position (m) x velocity (m/s) x SO(3) x body rate (rad/s). The weights make a
//! tolerance's worth of each error comparable (2 m ~ 0.1 m/s ~ 10 deg ~ 1 deg/s).
struct SpacecraftSpace {
  std::shared_ptr<ob::CompoundStateSpace> space;
  static void to_sbmpo(const ob::State* s, sc::State& x) {
    const auto* c = s->as<ob::CompoundState>();
    const double* p = c->as<ob::RealVectorStateSpace::StateType>(0)->values;
    const double* v = c->as<ob::RealVectorStateSpace::StateType>(1)->values;
    const auto* q = c->as<ob::SO3StateSpace::StateType>(2);
    const double* w = c->as<ob::RealVectorStateSpace::StateType>(3)->values;
    for (int i = 0; i < 3; ++i) {
      x[sc::kPos + i] = p[i];
      x[sc::kVel + i] = v[i];
      x[sc::kOmega + i] = w[i];
    }
    x[sc::kQuat] = q->w;  // sbmpo: (w, x, y, z); OMPL SO3: x, y, z, w fields
    x[sc::kQuat + 1] = q->x;
    x[sc::kQuat + 2] = q->y;
    x[sc::kQuat + 3] = q->z;
  }
  static void to_ompl(const sc::State& x, ob::State* s) {
    auto* c = s->as<ob::CompoundState>();
    double* p = c->as<ob::RealVectorStateSpace::StateType>(0)->values;
    double* v = c->as<ob::RealVectorStateSpace::StateType>(1)->values;
    auto* q = c->as<ob::SO3StateSpace::StateType>(2);
    double* w = c->as<ob::RealVectorStateSpace::StateType>(3)->values;
    for (int i = 0; i < 3; ++i) {
      p[i] = x[sc::kPos + i];
      v[i] = x[sc::kVel + i];
      w[i] = x[sc::kOmega + i];
    }
    q->w = x[sc::kQuat];
    q->x = x[sc::kQuat + 1];
    q->y = x[sc::kQuat + 2];
    q->z = x[sc::kQuat + 3];
  }
};

SpacecraftSpace make_space(const bench::Rendezvous& s) {
  SpacecraftSpace out;
  auto pos = std::make_shared<ob::RealVectorStateSpace>(3);
  auto vel = std::make_shared<ob::RealVectorStateSpace>(3);
  auto rot = std::make_shared<ob::SO3StateSpace>();
  auto rate = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds pb(3), vb(3), wb(3);
  const Eigen::Vector3d a = s.start.segment<3>(sc::kPos), g = s.goal.position_m;
  for (int i = 0; i < 3; ++i) {
    pb.setLow(i, std::min(a[i], g[i]) - 40.0);
    pb.setHigh(i, std::max(a[i], g[i]) + 40.0);
  }
  vb.setLow(-2.0);
  vb.setHigh(2.0);
  wb.setLow(-0.2);
  wb.setHigh(0.2);
  pos->setBounds(pb);
  vel->setBounds(vb);
  rate->setBounds(wb);
  out.space = std::make_shared<ob::CompoundStateSpace>();
  out.space->addSubspace(pos, 1.0);
  out.space->addSubspace(vel, 20.0);
  out.space->addSubspace(rot, 11.5);
  out.space->addSubspace(rate, 115.0);
  return out;
}

//! The sbmpo model's propagate() (RK4, same step, same obstacle and eq. (10) checks) as an OMPL
//! propagator. A rejected edge yields a NaN state, rejected by the validity checker.
class SpacecraftPropagator : public oc::StatePropagator {
 public:
  SpacecraftPropagator(const oc::SpaceInformationPtr& si, const bench::Model& model, double step_s)
      : oc::StatePropagator(si), model_(model), step_s_(step_s) {}
  void propagate(const ob::State* s, const oc::Control* c, double duration,
                 ob::State* result) const override {
    sc::State x, next;
    SpacecraftSpace::to_sbmpo(s, x);
    const double* uv = c->as<oc::RealVectorControlSpace::ControlType>()->values;
    sc::Control u;
    for (int i = 0; i < 6; ++i) u[i] = uv[i];
    const int steps = std::max(1, static_cast<int>(std::lround(duration / step_s_)));
    bool ok = std::isfinite(x[0]);
    for (int k = 0; k < steps && ok; ++k) {
      ok = model_.propagate(x, u, step_s_, next);
      x = next;
    }
    if (!ok) x[sc::kPos] = kNaN;
    SpacecraftSpace::to_ompl(x, result);
  }

 private:
  const bench::Model& model_;
  double step_s_;
};

//! The same goal region as sbmpo's: distance = the largest error over its tolerance, so the
//! region is distance <= 1.
class RendezvousGoal : public ob::GoalRegion {
 public:
  RendezvousGoal(const ob::SpaceInformationPtr& si, const sc::GoalRegion& g) : ob::GoalRegion(si), g_(g) {
    setThreshold(1.0);
  }
  double distanceGoal(const ob::State* s) const override {
    sc::State x;
    SpacecraftSpace::to_sbmpo(s, x);
    if (!std::isfinite(x[0])) return kInf;
    const sc::GoalErrors e = g_.errors(x);
    return std::max({e.position_m / g_.tolerance.position_m, e.velocity_mps / g_.tolerance.velocity_mps,
                     e.attitude_rad / g_.tolerance.attitude_rad,
                     e.angular_velocity_radps / g_.tolerance.angular_velocity_radps});
  }
  bool isSatisfied(const ob::State* s, double* distance) const override {
    sc::State x;
    SpacecraftSpace::to_sbmpo(s, x);
    if (distance != nullptr) *distance = distanceGoal(s);
    return std::isfinite(x[0]) && g_.contains(x);
  }

 private:
  sc::GoalRegion g_;
};

class PositionProjection : public ob::ProjectionEvaluator {
 public:
  explicit PositionProjection(const ob::StateSpacePtr& space) : ob::ProjectionEvaluator(space) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_.assign(3, 5.0); }
  void project(const ob::State* s, Eigen::Ref<Eigen::VectorXd> out) const override {
    const double* p = s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
    for (int i = 0; i < 3; ++i) out[i] = p[i];
  }
};

enum class OmplPlanner { SST, RRT, KPIECE1 };

Run run_rendezvous_ompl(const bench::Rendezvous& s, OmplPlanner which, double budget_s) {
  const bench::Model model = bench::model_for(s);
  SpacecraftSpace sp = make_space(s);
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(sp.space, 6);
  sc::Control lo, hi;
  bench::control_box(s.vehicle, lo, hi);
  ob::RealVectorBounds cb(6);
  for (int i = 0; i < 6; ++i) {
    cb.setLow(i, lo[i]);
    cb.setHigh(i, hi[i]);
  }
  cspace->setBounds(cb);
  oc::SimpleSetup ss(cspace);
  const oc::SpaceInformationPtr si = ss.getSpaceInformation();
  const double step = s.settings.step_s;
  ss.setStatePropagator(std::make_shared<SpacecraftPropagator>(si, model, step));
  ss.setStateValidityChecker([&model, &sp](const ob::State* st) {
    sc::State x;
    SpacecraftSpace::to_sbmpo(st, x);
    return std::isfinite(x[0]) && sp.space->satisfiesBounds(st) && model.is_valid(x);
  });
  si->setPropagationStepSize(step);
  si->setMinMaxControlDuration(1, 10);
  ob::ScopedState<> start(sp.space);
  SpacecraftSpace::to_ompl(s.start, start.get());
  ss.setStartState(start);
  ss.setGoal(std::make_shared<RendezvousGoal>(si, s.goal));
  sp.space->registerDefaultProjection(std::make_shared<PositionProjection>(sp.space));
  ob::PlannerPtr planner;
  switch (which) {
    case OmplPlanner::SST: planner = std::make_shared<oc::SST>(si); break;
    case OmplPlanner::RRT: planner = std::make_shared<oc::RRT>(si); break;
    case OmplPlanner::KPIECE1: {
      auto k = std::make_shared<oc::KPIECE1>(si);
      k->setProjectionEvaluator(std::make_shared<PositionProjection>(sp.space));
      planner = k;
      break;
    }
  }
  ss.setPlanner(planner);
  ss.setup();
  Run r;
  const ob::PlannerStatus st = solve_until_exact(ss, budget_s, r);
  if (ss.haveSolutionPath()) {
    oc::PathControl path = ss.getSolutionPath();
    path.interpolate();
    double len = 0.0;
    sc::State a, b;
    for (std::size_t i = 1; i < path.getStateCount(); ++i) {
      SpacecraftSpace::to_sbmpo(path.getState(i - 1), a);
      SpacecraftSpace::to_sbmpo(path.getState(i), b);
      len += (b.segment<3>(sc::kPos) - a.segment<3>(sc::kPos)).norm();
    }
    r.length_m = len;
    double duration = 0.0;
    for (double t : path.getControlDurations()) duration += t;
    r.cost = s.settings.objective == sc::Objective::MinDistance ? len : duration;
    SpacecraftSpace::to_sbmpo(path.getStates().back(), b);
    const sc::GoalErrors e = s.goal.errors(b);
    r.err_pos = e.position_m;
    r.err_vel = e.velocity_mps;
    r.err_att = e.attitude_rad;
    r.err_rate = e.angular_velocity_radps;
    r.goal_distance = r.exact ? 0.0 : ss.getProblemDefinition()->getSolutionDifference();
  }
  ob::PlannerData pd(si);
  planner->getPlannerData(pd);
  r.states = static_cast<long long>(pd.numVertices());
  r.status = static_cast<ob::PlannerStatus::StatusType>(st);
  return r;
}

Run run_rendezvous_sbmpo(const bench::Rendezvous& s, std::uint64_t seed, bool connect) {
  bench::Rendezvous c = s;
  c.settings.seed = seed;
  c.settings.analytic_connection = connect;
  c.settings.time_budget_s = 30.0;
  bench::SbmpoRendezvous p(c);
  if (!p.ok()) {
    std::fprintf(stderr, "sbmpo: invalid settings: %s\n", p.invalid_parameter());
    std::exit(2);
  }
  const bench::SbmpoRun o = p.plan();
  Run r;
  r.exact = o.solved;
  r.time_s = o.time_s;
  if (o.solved) r.first_s = o.time_s;
  r.length_m = o.path_length_m;
  r.cost = s.settings.objective == sc::Objective::MinDistance ? o.path_length_m : o.duration_s;
  r.err_pos = o.errors.position_m;
  r.err_vel = o.errors.velocity_mps;
  r.err_att = o.errors.attitude_rad;
  r.err_rate = o.errors.angular_velocity_radps;
  const sc::GoalRegion::Tolerance& tol = s.goal.tolerance;
  r.goal_distance = o.solved ? 0.0
                             : std::max({o.errors.position_m / tol.position_m,
                                         o.errors.velocity_mps / tol.velocity_mps,
                                         o.errors.attitude_rad / tol.attitude_rad,
                                         o.errors.angular_velocity_radps / tol.angular_velocity_radps});
  r.states = o.nodes;
  r.status = status_of(r);
  return r;
}
#endif

// ============================== reporting =======================================================

struct Summary {
  int exact = 0, n = 0;
  double first = kNaN, cost = kNaN, time = kNaN, goal_dist = kNaN, match = kNaN;
  double e_pos = kNaN, e_vel = kNaN, e_att = kNaN, e_rate = kNaN;
  int matched = 0;
};

Summary summarize(const Series& s) {
  Summary m;
  std::vector<double> first, cost, time, gd, match, ep, ev, ea, er;
  for (const Run& r : s.runs) {
    ++m.n;
    time.push_back(r.time_s);
    if (r.exact) {
      ++m.exact;
      first.push_back(r.first_s);
    }
    if (!std::isnan(r.cost)) cost.push_back(r.cost);
    if (!r.exact && !std::isnan(r.goal_distance)) gd.push_back(r.goal_distance);
    if (!std::isnan(r.match_s)) {
      ++m.matched;
      match.push_back(r.match_s);
    }
    if (!std::isnan(r.err_pos)) {
      ep.push_back(r.err_pos);
      ev.push_back(r.err_vel);
      ea.push_back(r.err_att);
      er.push_back(r.err_rate);
    }
  }
  m.first = bench::median(first);
  m.cost = bench::median(cost);
  m.time = bench::median(time);
  if (!gd.empty()) m.goal_dist = *std::min_element(gd.begin(), gd.end());
  m.match = bench::median(match);
  m.e_pos = bench::median(ep);
  m.e_vel = bench::median(ev);
  m.e_att = bench::median(ea);
  m.e_rate = bench::median(er);
  return m;
}

//! OMPL's version from its numeric macros (Debian's config.h leaves OMPL_VERSION empty).
std::string ompl_version() {
  return bench::format("%d.%d.%d", OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION);
}

std::string ms(double s) { return std::isnan(s) ? "-" : bench::format("%.3g", s * 1e3); }
std::string val(double v, const char* f = "%.2f") { return std::isnan(v) ? "-" : bench::format(f, v); }

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, write_results = true, update_results = false;
  int seeds = -1;
  double budget_s = -1.0;
  std::string logdir = std::string(SBMPO_BENCH_BINARY_DIR) + "/logs";
  std::string cmdline = "bench/compare";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    cmdline += " " + a;
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      cmdline += std::string(" ") + argv[i + 1];
      return argv[++i];
    };
    if (a == "--quick") quick = true;
    else if (a == "--no-results") write_results = false;
    else if (a == "--update-results") update_results = true;
    else if (a == "--seeds") seeds = std::atoi(next().c_str());
    else if (a == "--budget") budget_s = std::atof(next().c_str());
    else if (a == "--logdir") logdir = next();
    else {
      std::fprintf(stderr, "usage: compare [--quick] [--seeds N] [--budget S] [--logdir DIR] [--no-results] [--update-results]\n");
      return 2;
    }
  }
  if (seeds < 1) seeds = quick ? 2 : 5;
  if (budget_s <= 0.0) budget_s = quick ? 1.0 : 10.0;
  const int t1_seeds = quick ? 5 : 20;
  const std::vector<double> rrtstar_budgets = quick ? std::vector<double>{0.05, 0.1}
                                                    : std::vector<double>{0.05, 0.1, 1.0};
  const double t1_control_budget = quick ? 0.5 : 1.0;

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(1);
  bench::make_dirs(logdir);
  const bench::Machine mach = bench::machine();
  const std::string commit = bench::git_commit(SBMPO_BENCH_SOURCE_DIR);
  std::string md = "## sbmpo vs OMPL " + ompl_version() + " (" + bench::now_string() + ")\n\n";
  md += "Command: `" + cmdline + "` — machine: " + mach.cpu_model + ", " + std::to_string(mach.cores) +
        " logical CPUs (shared) — commit " + commit + ". Medians over the runs of this one " +
        "invocation; every OMPL run stops at its first exact solution or its budget. OMPL logs: `" +
        logdir + "`.\n\n";

  // ---------------- Table 1 ----------------
  {
    const auto t_start = Clock::now();
    Series sb{"sbmpo", "sbmpo", 0.0, {{"samples_per_expansion", "12"}, {"step_s", "0.5"}}, {}};
    for (int seed = 1; seed <= t1_seeds; ++seed) {
      auto planner = bench::make_table1_planner(kT1, static_cast<std::uint64_t>(seed));
      planner->plan(kT1.start, kT1.goal);  // warm-up: first touch of the preallocated pools
      const auto& r = planner->plan(kT1.start, kT1.goal);
      Run run;
      run.exact = r.solved();
      run.time_s = r.planning_time_s;
      if (run.exact) run.first_s = r.planning_time_s;
      run.length_m = run.cost = r.cost;
      run.goal_distance = run.exact ? 0.0 : kNaN;
      run.states = r.nodes;
      sb.runs.push_back(run);
    }
    const Summary ssb = summarize(sb);
    std::vector<Series> all{sb};
    for (double b : rrtstar_budgets) {
      Series s{"geometric_RRTstar_" + bench::format("%gs", b), bench::format("OMPL RRT* (%g s)", b), b,
               {{"budget_s", bench::format("%g", b)}}, {}};
      for (int seed = 1; seed <= t1_seeds; ++seed) s.runs.push_back(run_rrtstar(b, ssb.cost));
      all.push_back(s);
    }
    {
      Series s{"control_RRT", "OMPL control RRT", t1_control_budget, {{"control_duration_steps", "1-10"}}, {}};
      for (int seed = 1; seed <= t1_seeds; ++seed) s.runs.push_back(run_unicycle_control<oc::RRT>(t1_control_budget));
      all.push_back(s);
      Series t{"control_SST", "OMPL control SST", t1_control_budget, {{"control_duration_steps", "1-10"}}, {}};
      for (int seed = 1; seed <= t1_seeds; ++seed) t.runs.push_back(run_unicycle_control<oc::SST>(t1_control_budget));
      all.push_back(t);
    }
    bench::LogExperiment e;
    e.name = "table1_unicycle";
    e.setup = "Table1Scenario of sbmpo/models/unicycle.hpp: 10 m field, start (1,1,0), goal disc r=0.2 m at "
              "(6.5,6.0), 3 circles, robot radius 0.1 m, v in [0,1] m/s, w in [-1.2,1.2] rad/s, step 0.5 s.\n"
              "RRT*: R^2, exact segment checks, first-solution time from the intermediate-solution callback.\n";
    e.seed = 1;  // ompl::RNG::setSeed(1), once per process
    e.time_limit_s = rrtstar_budgets.back();
    e.memory_limit_mb = 0.0;
    e.runs_per_planner = t1_seeds;
    e.total_time_s = since(t_start);
    for (const Series& s : all) e.planners.push_back(to_log(s, false));
    const std::string log = logdir + (quick ? "/table1_unicycle_quick.log" : "/table1_unicycle.log");
    if (!bench::write_ompl_log(log, e, "OMPL version " + ompl_version()))
      std::fprintf(stderr, "cannot write %s\n", log.c_str());

    md += "### Table 1 unicycle (paper: SBMPO 7.39 m in 1.9 ms, RRT* 8.28 m in 50.0 ms)\n\n";
    md += bench::format("%d runs per planner (sbmpo: seeds 1-%d).\n\n", t1_seeds, t1_seeds);
    md += "| planner | budget | exact | median time to first solution (ms) | median path (m) at return | "
          "time to path <= sbmpo's median (ms, runs) | time to first / sbmpo's |\n|---|---|---|---|---|---|---|\n";
    std::printf("\nTable 1 unicycle, %d runs each\n%-22s %8s %6s %12s %10s %16s %10s\n", t1_seeds, "planner",
                "budget", "exact", "first_ms", "path_m", "match_ms(runs)", "ratio");
    for (const Series& s : all) {
      const Summary m = summarize(s);
      const bool rrt_star = s.name.rfind("geometric_RRTstar", 0) == 0;
      const std::string ratio = (!std::isnan(m.first) && !std::isnan(ssb.first) && s.name != "sbmpo")
                                    ? bench::format("%.3gx", m.first / ssb.first)
                                    : "-";
      const std::string match = rrt_star ? bench::format("%s (%d/%d)", ms(m.match).c_str(), m.matched, m.n) : "-";
      md += bench::format("| %s | %s | %d/%d | %s | %s | %s | %s |\n", s.label.c_str(),
                          s.budget_s > 0 ? bench::format("%g s", s.budget_s).c_str() : "-", m.exact, m.n,
                          ms(m.first).c_str(), val(m.cost, "%.3f").c_str(), match.c_str(), ratio.c_str());
      std::printf("%-22s %8s %3d/%-3d %12s %10s %16s %10s\n", s.label.c_str(),
                  s.budget_s > 0 ? bench::format("%gs", s.budget_s).c_str() : "-", m.exact, m.n,
                  ms(m.first).c_str(), val(m.cost, "%.3f").c_str(), match.c_str(), ratio.c_str());
    }
    md += "\nsbmpo's time is plan() after one warm-up plan (pools touched); OMPL's includes no setup. "
          "For RRT* the path column is the cost at the end of its budget; control RRT/SST stop at their "
          "first exact solution, except that OMPL 1.5's SST hands its solution to the problem definition "
          "only when solve() returns, so its time is its budget. A ratio > 1 means OMPL took longer than sbmpo.\n\n";
  }

#ifdef SBMPO_BENCH_RENDEZVOUS
  // ---------------- 6-DOF rendezvous ----------------
  for (const bench::Rendezvous& s : {bench::scenario_a(), bench::scenario_b()}) {
    const auto t_start = Clock::now();
    const bool min_dist = s.settings.objective == sc::Objective::MinDistance;
    std::vector<Series> all;
    Series sb{"sbmpo", "sbmpo (facade, analytic connection on)", 0.0,
              {{"step_s", bench::format("%g", s.settings.step_s)},
               {"heuristic_weight", bench::format("%g", s.settings.heuristic_weight)},
               {"samples_per_expansion", std::to_string(s.settings.samples_per_expansion)}},
              {}};
    for (int seed = 1; seed <= seeds; ++seed) sb.runs.push_back(run_rendezvous_sbmpo(s, seed, true));
    all.push_back(sb);
    Series sn{"sbmpo_no_connection", "sbmpo (analytic connection off)", 30.0, sb.settings, {}};
    for (int seed = 1; seed <= seeds; ++seed) sn.runs.push_back(run_rendezvous_sbmpo(s, seed, false));
    all.push_back(sn);
    const std::pair<OmplPlanner, const char*> ompls[] = {
        {OmplPlanner::SST, "control_SST"}, {OmplPlanner::RRT, "control_RRT"}, {OmplPlanner::KPIECE1, "control_KPIECE1"}};
    for (const auto& op : ompls) {
      Series o{op.second, std::string("OMPL ") + (op.second + 8), budget_s,
               {{"control_duration_steps", "1-10"}, {"propagation_step_s", bench::format("%g", s.settings.step_s)}},
               {}};
      for (int seed = 1; seed <= seeds; ++seed) o.runs.push_back(run_rendezvous_ompl(s, op.first, budget_s));
      all.push_back(o);
    }
    bench::LogExperiment e;
    e.name = "rendezvous_" + s.name;
    e.setup = bench::format(
        "Scenario %s of bench/rendezvous_problem.hpp (mirrors examples/scenarios/paper-*.yaml): start "
        "(-101.0,-87.5,-111.2) m at rest, yaw/pitch/roll (-45,-25,0) deg; goal origin at rest, aligned; "
        "tolerances 2 m, 0.1 m/s, 10 deg, 1 deg/s; %zu spheres; step %g s (RK4); ObstacleField, 0.5 m "
        "margin, eq. (10).\nOMPL: SE: R3 x R3 x SO3 x R3, weights 1/20/11.5/115; same propagate() and checks.\n",
        s.name.c_str(), s.spheres.size(), s.settings.step_s);
    e.seed = 1;
    e.time_limit_s = budget_s;
    e.runs_per_planner = seeds;
    e.total_time_s = since(t_start);
    for (const Series& x : all) e.planners.push_back(to_log(x, true));
    const std::string log = logdir + "/rendezvous_" + s.name + (quick ? "_quick.log" : ".log");
    if (!bench::write_ompl_log(log, e, "OMPL version " + ompl_version()))
      std::fprintf(stderr, "cannot write %s\n", log.c_str());

    const Summary ssb = summarize(all[0]);
    double best_ompl = kNaN;
    for (std::size_t i = 2; i < all.size(); ++i) {
      const Summary m = summarize(all[i]);
      if (!std::isnan(m.first) && (std::isnan(best_ompl) || m.first < best_ompl)) best_ompl = m.first;
    }
    md += "### Rendezvous " + s.name + bench::format(" (%zu spheres, %s)\n\n", s.spheres.size(),
                                                     min_dist ? "cost = path length, m" : "cost = duration, s");
    md += bench::format("%d seeds per planner; OMPL budget %g s per run; sbmpo budget 30 s.\n\n", seeds, budget_s);
    md += "| planner | exact | median time to first exact (ms) | median cost | median final errors "
          "(m, m/s, deg, deg/s) | best goal distance when not exact (tolerance units) | median graph size |\n"
          "|---|---|---|---|---|---|---|\n";
    std::printf("\nRendezvous %s, %d runs each\n%-40s %6s %12s %10s %34s %10s\n", s.name.c_str(), seeds,
                "planner", "exact", "first_ms", "cost", "errors (m, m/s, deg, deg/s)", "best_gd");
    for (const Series& x : all) {
      const Summary m = summarize(x);
      std::vector<double> st;
      for (const Run& r : x.runs) st.push_back(static_cast<double>(r.states));
      const std::string errs = std::isnan(m.e_pos) ? "-"
                                                   : bench::format("%.3g, %.3g, %.3g, %.3g", m.e_pos, m.e_vel,
                                                                   m.e_att * 180.0 / M_PI, m.e_rate * 180.0 / M_PI);
      md += bench::format("| %s | %d/%d | %s | %s | %s | %s | %.0f |\n", x.label.c_str(), m.exact, m.n,
                          ms(m.first).c_str(), val(m.cost).c_str(), errs.c_str(),
                          m.exact == m.n ? "-" : val(m.goal_dist, "%.2f").c_str(), bench::median(st));
      std::printf("%-40s %3d/%-3d %12s %10s %34s %10s\n", x.label.c_str(), m.exact, m.n, ms(m.first).c_str(),
                  val(m.cost).c_str(), errs.c_str(), m.exact == m.n ? "-" : val(m.goal_dist, "%.2f").c_str());
    }
    if (std::isnan(best_ompl)) {
      md += bench::format("\nNo OMPL planner found an exact solution within %g s in any run; the ratio of "
                          "OMPL's time to first exact solution over sbmpo's median is therefore > %g s / %s ms "
                          "= %.3gx.\n\n",
                          budget_s, budget_s, ms(ssb.first).c_str(), budget_s / ssb.first);
    } else {
      md += bench::format("\nOMPL's best median time to first exact solution / sbmpo's: %.0fx.\n\n",
                          best_ompl / ssb.first);
    }
  }
#else
  md += "The 6-DOF rendezvous comparison was not built (needs sbmpo::fcl and the rendezvous facade).\n\n";
#endif

  std::printf("\nOMPL logs written to %s\n", logdir.c_str());
  if (write_results)
    if (!bench::publish_section(quick ? "compare-quick" : "compare", md, update_results)) return 1;
  return 0;
}
