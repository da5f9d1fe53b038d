//! How far the planner's HCW model is from the two-body truth: a chaser starts at 200 m, 1 km
//! and 5 km from the target in four geometries and coasts; its HCW motion (the closed-form CW
//! solution, exact for HCW) is compared with the two-body truth, without and with J2
//! (include/sbmpo/spacecraft/sim/two_body.hpp), over 30 minutes and over a day. Prints a
//! Markdown table of the largest position difference in each window (and writes it to OUT).
//!
//!   truth_divergence [--altitude-km 400] [--inclination-deg 51.6] [--out FILE]
//!
//! Geometries (all in the target's LVLH frame, HCW initial conditions):
//!   V-bar hold    r = (0, -d, 0), at rest        (an HCW equilibrium)
//!   R-bar         r = (-d, 0, 0), at rest        (drifts ahead: the orbit below is faster)
//!   cross-track   r = (0, 0, d), at rest         (oscillates across the orbit plane)
//!   2:1 ellipse   r = (d/2, 0, 0), v = (0, -n d, 0): the closed relative orbit of
//!                 along-track semi-axis d (a passive-safety ellipse)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "sbmpo/spacecraft/sim/two_body.hpp"

namespace sc = sbmpo::spacecraft;
namespace sim = sbmpo::spacecraft::sim;

namespace {

struct Geometry {
  const char* name;
  Eigen::Vector3d r_unit;   // r0 / d
  Eigen::Vector3d v_unit;   // v0 / (n d)
};

//! Largest |r_truth - r_cw| over [0, 1800 s] and over [0, 86400 s], sampled every 10 s.
void divergence(const sc::Hcw& hcw, const sim::TwoBodyOptions& o, const sc::TranslationState& x0, double& m30,
                double& mday) {
  sim::TwoBodyPlant p(sc::SpacecraftParams{}, o);
  sc::State s = sc::State::Zero();
  s.head<6>() = x0;
  s[sc::kQuat] = 1.0;
  p.reset(s, 0.0);
  m30 = mday = 0.0;
  const double dt = 10.0;
  for (int k = 1; k * dt <= 86400.0 + 1e-9; ++k) {
    p.advance(sc::Control::Zero(), dt);
    const double t = k * dt;
    const double e = (p.state().segment<3>(sc::kPos) - (hcw.transition(t) * x0).head<3>()).norm();
    if (t <= 1800.0 + 1e-9) m30 = std::max(m30, e);
    mday = std::max(mday, e);
  }
  if (!p.ok()) std::fprintf(stderr, "integration failed: %s\n", sbmpo::adaptive_status_name(p.status()));
}

std::string fmt(double v) {
  char b[32];
  if (v < 0.01)
    std::snprintf(b, sizeof b, "%.1e", v);
  else if (v < 100.0)
    std::snprintf(b, sizeof b, "%.3g", v);
  else
    std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  double altitude_km = 400.0, inc_deg = 51.6;
  const char* out_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--altitude-km") && more) {
      altitude_km = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--inclination-deg") && more) {
      inc_deg = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && more) {
      out_path = argv[++i];
    } else {
      std::fprintf(stderr, "usage: truth_divergence [--altitude-km KM] [--inclination-deg DEG] [--out FILE]\n");
      return 2;
    }
  }
  if (!(altitude_km >= 150.0 && altitude_km <= 40000.0)) {
    std::fprintf(stderr, "--altitude-km: must be in [150, 40000]\n");
    return 2;
  }
  const sc::Hcw hcw = sc::Hcw::for_altitude_km(altitude_km);
  const double n = hcw.mean_motion_radps;
  const Geometry geos[] = {{"V-bar hold", {0, -1, 0}, {0, 0, 0}},
                           {"R-bar (below)", {-1, 0, 0}, {0, 0, 0}},
                           {"cross-track", {0, 0, 1}, {0, 0, 0}},
                           {"2:1 ellipse", {0.5, 0, 0}, {0, -1, 0}}};
  std::string table;
  char line[512];
  std::snprintf(line, sizeof line,
                "Circular target orbit at %.0f km (n = %.6e rad/s, i = %.1f deg); largest |r_two_body - r_HCW|, m, "
                "sampled every 10 s; two-body tolerance 1e-10.\n\n",
                altitude_km, n, inc_deg);
  table += line;
  table += "| geometry | d | 30 min, point mass | 30 min, J2 | 1 day, point mass | 1 day, J2 |\n";
  table += "|---|---|---|---|---|---|\n";
  for (const Geometry& g : geos) {
    for (double d : {200.0, 1000.0, 5000.0}) {
      sc::TranslationState x0;
      x0 << d * g.r_unit, n * d * g.v_unit;
      double r[4];
      for (int j2 = 0; j2 < 2; ++j2) {
        sim::TwoBodyOptions o;
        o.mean_motion_radps = n;
        o.j2 = j2 == 1;
        o.target.inclination_rad = inc_deg * sim::kPi / 180.0;
        divergence(hcw, o, x0, r[j2], r[2 + j2]);
      }
      std::snprintf(line, sizeof line, "| %s | %.0f m | %s | %s | %s | %s |\n", g.name, d, fmt(r[0]).c_str(),
                    fmt(r[1]).c_str(), fmt(r[2]).c_str(), fmt(r[3]).c_str());
      table += line;
    }
  }
  std::fputs(table.c_str(), stdout);
  if (out_path) {
    std::FILE* f = std::fopen(out_path, "w");
    if (!f || std::fputs(table.c_str(), f) < 0 || std::fclose(f) != 0) {
      std::fprintf(stderr, "%s: cannot write\n", out_path);
      return 1;
    }
  }
  return 0;
}
