#pragma once
//! @file detail/yaml_truth.hpp
//! The truth keys of the `closed_loop:` block (detail/yaml_reader.hpp reads the rest):
//!   truth:       {model: planner | two_body, j2: bool, eccentricity: [0, 1),
//!                 inclination_deg: [0, 180], tolerance: [1e-14, 1e-4]}
//!   thrusters:   {min_impulse_Ns: >= 0 (0 = throttle), policy: round | accumulate | drop,
//!                 noise: [0, 0.5]}
//!   dispersions: navigation_correlation_s (>= 0 s, 0 = white), navigation_bias (bool),
//!                navigation_range_reference_m (>= 0 m, 0 = off), navigation_range_floor ([0, 1])
//! Every failure is one ScenarioError naming the key path. Written against yaml_reader.hpp's
//! Reader and Item (template parameters, so this file needs only their names at instantiation).

#include <string>

#include "sbmpo/io/closed_loop.hpp"

namespace sbmpo::io::detail::yaml {

inline std::string num(double v);  // yaml_reader.hpp

//! A number of `it` in [lo, hi] (hi_open: [lo, hi)), else a one-line error naming the key.
template <class Reader, class Item>
double number_in(const Reader& rd, const Item& it, double lo, double hi, bool hi_open = false) {
  const double v = rd.number(it);
  if (!(v >= lo) || !(hi_open ? v < hi : v <= hi))
    rd.fail(it.path, "must be in [" + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]") + ", got " + num(v));
  return v;
}

//! closed_loop.truth, closed_loop.thrusters and the four navigation keys of
//! closed_loop.dispersions (file comment) of the closed_loop mapping `cl` into `c`.
template <class Reader, class Item>
void read_closed_loop_truth(const Reader& rd, const Item& cl, ClosedLoopSettings& c) {
  if (const Item t = rd.child(cl, "truth"); Reader::present(t) && !t.node.IsNull()) {
    rd.expect_map(t, {"model", "j2", "eccentricity", "inclination_deg", "tolerance"});
    if (const Item k = rd.child(t, "model"); Reader::present(k)) c.truth.model = rd.choice(k, {"planner", "two_body"});
    if (const Item k = rd.child(t, "j2"); Reader::present(k)) c.truth.j2 = rd.boolean(k);
    if (const Item k = rd.child(t, "eccentricity"); Reader::present(k)) c.truth.eccentricity = number_in(rd, k, 0.0, 1.0, true);
    if (const Item k = rd.child(t, "inclination_deg"); Reader::present(k))
      c.truth.inclination_deg = number_in(rd, k, 0.0, 180.0);
    if (const Item k = rd.child(t, "tolerance"); Reader::present(k)) c.truth.tolerance = number_in(rd, k, 1e-14, 1e-4);
    if (c.truth.model == "planner")
      for (const char* key : {"j2", "eccentricity", "inclination_deg", "tolerance"})
        if (const Item k = rd.child(t, key); Reader::present(k))
          rd.fail(k.path, "is a two_body setting: it needs closed_loop.truth.model: two_body");
  }
  if (const Item t = rd.child(cl, "thrusters"); Reader::present(t) && !t.node.IsNull()) {
    rd.expect_map(t, {"min_impulse_Ns", "policy", "noise"});
    if (const Item k = rd.child(t, "min_impulse_Ns"); Reader::present(k))
      c.thrusters.min_impulse_Ns = number_in(rd, k, 0.0, 1e3);
    if (const Item k = rd.child(t, "policy"); Reader::present(k))
      c.thrusters.policy = rd.choice(k, {"round", "accumulate", "drop"});
    if (const Item k = rd.child(t, "noise"); Reader::present(k)) c.thrusters.noise = number_in(rd, k, 0.0, 0.5);
  }
  if (const Item d = rd.child(cl, "dispersions"); Reader::present(d) && d.node.IsMap()) {
    if (const Item k = rd.child(d, "navigation_correlation_s"); Reader::present(k))
      c.dispersions.navigation_correlation_s = number_in(rd, k, 0.0, 1e7);
    if (const Item k = rd.child(d, "navigation_bias"); Reader::present(k)) c.dispersions.navigation_bias = rd.boolean(k);
    if (const Item k = rd.child(d, "navigation_range_reference_m"); Reader::present(k))
      c.dispersions.navigation_range_reference_m = number_in(rd, k, 0.0, 1e9);
    if (const Item k = rd.child(d, "navigation_range_floor"); Reader::present(k)) {
      c.dispersions.navigation_range_floor = number_in(rd, k, 0.0, 1.0);
      if (!(c.dispersions.navigation_range_reference_m > 0.0))
        rd.fail(k.path, "applies only with closed_loop.dispersions.navigation_range_reference_m > 0");
    }
  }
}

}  // namespace sbmpo::io::detail::yaml
