//! Plans flown open loop through on-off thrusters (include/sbmpo/spacecraft/sim/thrusters.hpp):
//! each plan's commands are cut into control periods of at most --period-s seconds, each period
//! pulse-width modulated, and the pieces flown in the planner's own model (ModelPlant, RK4 4x
//! finer than the plan) and, for HCW scenarios, in the two-body truth with J2. Prints a Markdown
//! table of the final position miss against the scenario's goal, m (* = outside the goal's
//! position or velocity tolerance).
//!
//!   pwm_plans [--period-s 1] SCENARIO.yaml PLAN.csv [SCENARIO.yaml PLAN.csv ...]
//!
//! PLAN.csv is what `sbmpo-plan SCENARIO.yaml --out PLAN.csv` writes (row i's control held over
//! [t_i, t_i+1)); the flight starts from the plan's first row.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sbmpo/io/scenario_yaml.hpp"
#include "sbmpo/spacecraft/sim/sim.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

struct Plan {
  std::vector<double> t;
  std::vector<sc::State> x;
  std::vector<sc::Control> u;
};

bool read_plan(const std::string& path, Plan& p, std::string& err) {
  std::ifstream in(path);
  if (!in) {
    err = path + ": cannot open";
    return false;
  }
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() < 20) {
      err = path + ": a row with fewer than 20 columns";
      return false;
    }
    p.t.push_back(v[0]);
    sc::State x;
    for (int i = 0; i < 13; ++i) x[i] = v[static_cast<std::size_t>(1 + i)];
    sc::Control u;
    for (int i = 0; i < 6; ++i) u[i] = v[static_cast<std::size_t>(14 + i)];
    p.x.push_back(x);
    p.u.push_back(u);
  }
  if (p.t.size() < 2) {
    err = path + ": fewer than two rows";
    return false;
  }
  return true;
}

//! Fly the plan's controls through `act` (periods of at most period_s) from its first row.
template <class Plant, class Actuator>
sc::State fly(Plant& plant, Actuator& act, const Plan& p, double period_s) {
  plant.reset(p.x.front(), 0.0);
  sc::ActuatorPiece pieces[sc::kMaxActuatorPieces];
  for (std::size_t i = 0; i + 1 < p.t.size(); ++i) {
    const double dt = p.t[i + 1] - p.t[i];
    const int m = std::max(1, static_cast<int>(std::ceil(dt / period_s - 1e-9)));
    for (int k = 0; k < m; ++k) sim::fly_period(plant, act, p.u[i], dt / m, pieces);
  }
  return plant.state();
}

struct Config {
  const char* name;
  double min_impulse_Ns;
  sim::PulseAlignment align;
  sim::BelowMinimum below;
  bool two_body;
};

}  // namespace

int main(int argc, char** argv) {
  double period_s = 1.0;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--period-s") && i + 1 < argc) {
      period_s = std::atof(argv[++i]);
    } else {
      args.emplace_back(argv[i]);
    }
  }
  if (args.empty() || args.size() % 2 != 0 || !(period_s > 0.0)) {
    std::fprintf(stderr, "usage: pwm_plans [--period-s S] SCENARIO.yaml PLAN.csv [...]\n");
    return 2;
  }
  const Config configs[] = {
      {"throttle", 0.0, sim::PulseAlignment::Centred, sim::BelowMinimum::Accumulate, false},
      {"0.01 drop", 0.01, sim::PulseAlignment::Centred, sim::BelowMinimum::Drop, false},
      {"0.01 accumulate", 0.01, sim::PulseAlignment::Centred, sim::BelowMinimum::Accumulate, false},
      {"0.01 round", 0.01, sim::PulseAlignment::Centred, sim::BelowMinimum::Round, false},
      {"0.01 round, leading", 0.01, sim::PulseAlignment::Leading, sim::BelowMinimum::Round, false},
      {"0.001 drop", 0.001, sim::PulseAlignment::Centred, sim::BelowMinimum::Drop, false},
      {"0.001 accumulate", 0.001, sim::PulseAlignment::Centred, sim::BelowMinimum::Accumulate, false},
      {"0.001 round", 0.001, sim::PulseAlignment::Centred, sim::BelowMinimum::Round, false},
      {"two-body J2, throttle", 0.0, sim::PulseAlignment::Centred, sim::BelowMinimum::Round, true},
      {"two-body J2, 0.01 round", 0.01, sim::PulseAlignment::Centred, sim::BelowMinimum::Round, true},
  };
  std::printf("Control period %.3g s (each plan segment cut into equal periods no longer); minimum impulse N s and "
              "the rule below it; centred pulses unless leading; planner's model unless two-body. Final position miss, "
              "m; * outside the goal's position or velocity tolerance.\n\n| plan |",
              period_s);
  for (const Config& c : configs) std::printf(" %s |", c.name);
  std::printf("\n|---|");
  for (std::size_t k = 0; k < sizeof configs / sizeof configs[0]; ++k) std::printf("---|");
  std::printf("\n");
  for (std::size_t a = 0; a < args.size(); a += 2) {
    sbmpo::io::LoadedScenario s;
    try {
      s = sbmpo::io::read_scenario(args[a]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    Plan plan;
    std::string err;
    if (!read_plan(args[a + 1], plan, err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    const sc::Problem& pr = s.problem;
    const bool hcw = pr.dynamics.model == sc::DynamicsChoice::Model::Hcw;
    const sc::Hcw dyn(pr.dynamics.mean_motion_radps, pr.dynamics.gravity_gradient);
    std::printf("| %s |", pr.name.c_str());
    for (const Config& c : configs) {
      sim::ThrusterOptions o;
      o.min_impulse_Ns = c.min_impulse_Ns;
      o.alignment = c.align;
      o.below_minimum = c.below;
      sim::ThrusterActuator act(o, pr.spacecraft, 1);
      sc::State end;
      if (c.two_body) {
        if (!hcw) {
          std::printf(" - |");
          continue;
        }
        sim::TruthOptions t;
        t.model = sim::TruthModel::TwoBody;
        t.two_body.j2 = true;
        sim::TwoBodyPlant plant(pr.spacecraft, sim::two_body_options_for(t, dyn));
        end = fly(plant, act, plan, period_s);
      } else if (hcw) {
        sc::ModelPlant<sc::Hcw> plant(pr.spacecraft, pr.planner.model, dyn, 4);
        end = fly(plant, act, plan, period_s);
      } else {
        sc::ModelPlant<sc::FreeSpace> plant(pr.spacecraft, pr.planner.model, sc::FreeSpace{}, 4);
        end = fly(plant, act, plan, period_s);
      }
      const sc::GoalErrors e = pr.goal.errors(end);
      const bool in = e.position_m <= pr.goal.tolerance.position_m && e.velocity_mps <= pr.goal.tolerance.velocity_mps;
      std::printf(" %.3g%s |", e.position_m, in ? "" : "*");
    }
    std::printf("\n");
  }
  return 0;
}
