#pragma once
//! @file random.hpp
//! The random numbers of a closed-loop run, reproducible from one 64-bit run seed.
//!
//! std::mt19937_64 (whose output sequence the C++ standard fixes) and Gaussians by Box-Muller
//! written here (std::normal_distribution is implementation-defined), so a run is reproduced
//! from its seed alone on any standard library. A campaign gives run k the seed
//! run_seed(campaign_seed, k); inside a run, each random model (the start dispersion, the
//! actuators, the navigation, ...) draws from its OWN stream, stream_seed(run_seed, stream),
//! so that a model which draws more or fewer numbers shifts no other model's draws.

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace sbmpo::spacecraft {

//! splitmix64's finaliser: a bijective mix of 64 bits.
inline std::uint64_t splitmix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

//! The seed of run `index` of a campaign seeded `campaign_seed`.
inline std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t index) noexcept {
  return splitmix64(splitmix64(campaign_seed) ^ (index * 0xD1B54A32D192ED03ULL + 1));
}

//! The random streams of one run (stream_seed's second argument). The start dispersion uses the
//! run seed itself (stream 0).
enum class RandomStream : std::uint64_t { Start = 0, Actuator = 1, Navigation = 2, Plant = 3 };

//! The seed of stream `s` of the run seeded `run_seed_value` (the run seed itself for Start).
inline std::uint64_t stream_seed(std::uint64_t run_seed_value, RandomStream s) noexcept {
  const auto k = static_cast<std::uint64_t>(s);
  if (k == 0) return run_seed_value;
  return splitmix64(run_seed_value ^ splitmix64(0xA0761D6478BD642FULL * k));
}

//! A standard normal from two 53-bit uniforms in (0, 1) (Box-Muller, cosine branch): two
//! generator outputs per draw.
inline double gaussian(std::mt19937_64& g) noexcept {
  const double u1 = (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

//! Three independent N(0, sigma²) draws; always drawn, also for sigma = 0, so the sequence does
//! not depend on which dispersions are on.
inline Eigen::Vector3d gaussian3(std::mt19937_64& g, double sigma) noexcept {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = sigma * gaussian(g);
  return v;
}

}  // namespace sbmpo::spacecraft
