#pragma once
//! @file samplers.hpp
//! Control samplers for step 2 of SBMPO ("sample input space"). Each meets the Sampler
//! interface of concepts.hpp and writes controls that satisfy the box constraints given.

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sbmpo/rng.hpp"

namespace sbmpo {

namespace detail {
//! An int index as std::array's size_type (no sign-conversion warning; i >= 0 by construction).
constexpr std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }
}  // namespace detail

namespace detail {
template <class C, class = void>
struct control_dim_impl {
  static constexpr int value = static_cast<int>(std::tuple_size<C>::value);
};
template <class C>
struct control_dim_impl<C, std::void_t<decltype(C::SizeAtCompileTime)>> {
  static constexpr int value = static_cast<int>(C::SizeAtCompileTime);
};
template <class C, class = void>
struct has_eigen_size : std::false_type {};
template <class C>
struct has_eigen_size<C, std::void_t<decltype(C::SizeAtCompileTime)>>
    : std::bool_constant<(C::SizeAtCompileTime > 0)> {};
template <class C, class = void>
struct has_tuple_size : std::false_type {};
template <class C>
struct has_tuple_size<C, std::void_t<decltype(std::tuple_size<C>::value)>> : std::true_type {};
//! True for fixed-size vectors: Eigen fixed-size matrices and std::array-like types.
template <class C>
struct has_fixed_dim : std::bool_constant<has_eigen_size<C>::value || has_tuple_size<C>::value> {};
}  // namespace detail

//! Compile-time dimension of a fixed-size vector type (Eigen fixed vector or std::array).
template <class C>
inline constexpr int vector_dim = detail::control_dim_impl<C>::value;

//! Seeded uniform random sampler over the box [lower, upper]. The same seed gives the same
//! sequence, hence a bit-identical plan.
template <class Control>
class UniformBoxSampler {
 public:
  static constexpr int kDim = vector_dim<Control>;
  static_assert(kDim > 0, "UniformBoxSampler needs a fixed-size Control");

  UniformBoxSampler() {
    for (int i = 0; i < kDim; ++i) {
      lo_[detail::idx(i)] = -1.0;
      hi_[detail::idx(i)] = 1.0;
    }
  }
  UniformBoxSampler(const Control& lower, const Control& upper) {
    for (int i = 0; i < kDim; ++i) {
      lo_[detail::idx(i)] = static_cast<double>(lower[i]);
      hi_[detail::idx(i)] = static_cast<double>(upper[i]);
    }
  }
  void reset(std::uint64_t seed) noexcept { rng_.reseed(seed); }
  template <class State>
  void operator()(const State& /*from*/, std::uint32_t /*node*/, int /*k*/, int /*n*/,
                  Control& out) noexcept {
    for (int i = 0; i < kDim; ++i) out[i] = lo_[detail::idx(i)] + (hi_[detail::idx(i)] - lo_[detail::idx(i)]) * rng_.uniform01();
  }
  double lower(int i) const noexcept { return lo_[detail::idx(i)]; }
  double upper(int i) const noexcept { return hi_[detail::idx(i)]; }

 private:
  std::array<double, kDim> lo_{}, hi_{};
  Rng rng_{1};
};

//! Low-discrepancy sampler. The n controls of one expansion are the first n points of the
//! Halton sequence (bases 2, 3, 5, ...), shifted by a per-vertex Cranley-Patterson rotation
//! hashed from (seed, node_id), so the set differs from vertex to vertex but is evenly spread
//! within each expansion.
template <class Control>
class HaltonSampler {
 public:
  static constexpr int kDim = vector_dim<Control>;
  static_assert(kDim > 0 && kDim <= 16, "HaltonSampler supports 1 to 16 control dimensions");

  HaltonSampler(const Control& lower, const Control& upper) {
    for (int i = 0; i < kDim; ++i) {
      lo_[detail::idx(i)] = static_cast<double>(lower[i]);
      hi_[detail::idx(i)] = static_cast<double>(upper[i]);
    }
  }
  void reset(std::uint64_t seed) noexcept { seed_ = seed; }
  template <class State>
  void operator()(const State& /*from*/, std::uint32_t node, int k, int /*n*/,
                  Control& out) noexcept {
    static constexpr int kPrimes[16] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    std::uint64_t h = seed_ ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(node) + 1));
    for (int i = 0; i < kDim; ++i) {
      const double shift = static_cast<double>(splitmix64(h) >> 11) * 0x1.0p-53;
      double v = radical_inverse(static_cast<std::uint64_t>(k) + 1, kPrimes[i]) + shift;
      if (v >= 1.0) v -= 1.0;
      out[i] = lo_[detail::idx(i)] + (hi_[detail::idx(i)] - lo_[detail::idx(i)]) * v;
    }
  }
  //! Van der Corput radical inverse of `index` in `base`, in [0, 1).
  static double radical_inverse(std::uint64_t index, int base) noexcept {
    const double inv = 1.0 / base;
    double f = inv, r = 0.0;
    while (index > 0) {
      r += f * static_cast<double>(index % static_cast<std::uint64_t>(base));
      index /= static_cast<std::uint64_t>(base);
      f *= inv;
    }
    return r;
  }

 private:
  std::array<double, kDim> lo_{}, hi_{};
  std::uint64_t seed_ = 1;
};

//! A fixed user set of controls; the k-th sample of every expansion is set[k % size].
//! Memory is taken at construction, never while sampling.
template <class Control>
class FixedSetSampler {
 public:
  FixedSetSampler() = default;
  explicit FixedSetSampler(std::vector<Control> set) : set_(std::move(set)) {}
  void reset(std::uint64_t /*seed*/) noexcept {}
  template <class State>
  void operator()(const State& /*from*/, std::uint32_t /*node*/, int k, int /*n*/,
                  Control& out) noexcept {
    if (!set_.empty()) out = set_[static_cast<std::size_t>(k) % set_.size()];
  }
  std::size_t size() const noexcept { return set_.size(); }
  const std::vector<Control>& controls() const noexcept { return set_; }

 private:
  std::vector<Control> set_;
};

//! The 2^d corners of the box [lower, upper] (the bang-bang controls), plus the centre when
//! `with_centre` is set. d must be at most 16.
template <class Control>
std::vector<Control> box_corners(const Control& lower, const Control& upper,
                                 bool with_centre = false) {
  constexpr int d = vector_dim<Control>;
  static_assert(d > 0 && d <= 16, "box_corners supports 1 to 16 dimensions");
  std::vector<Control> out;
  out.reserve((std::size_t{1} << d) + 1);
  for (std::uint32_t m = 0; m < (1u << d); ++m) {
    Control c = lower;
    for (int i = 0; i < d; ++i) c[i] = ((m >> i) & 1u) ? upper[i] : lower[i];
    out.push_back(c);
  }
  if (with_centre) {
    Control c = lower;
    for (int i = 0; i < d; ++i) c[i] = 0.5 * (lower[i] + upper[i]);
    out.push_back(c);
  }
  return out;
}

//! The first `first_count` samples of each expansion come from `First`, the rest from `Second`
//! (for example the bang-bang corners, then uniform random samples).
template <class First, class Second>
class CompositeSampler {
 public:
  CompositeSampler(First first, Second second, int first_count)
      : a_(std::move(first)), b_(std::move(second)), na_(first_count) {}
  void reset(std::uint64_t seed) noexcept {
    a_.reset(seed);
    b_.reset(seed ^ 0xA5A5A5A5DEADBEEFull);
  }
  template <class State, class Control>
  void operator()(const State& from, std::uint32_t node, int k, int n, Control& out) noexcept {
    if (k < na_)
      a_(from, node, k, na_ < n ? na_ : n, out);
    else
      b_(from, node, k - na_, n - na_, out);
  }
  First& first() noexcept { return a_; }
  Second& second() noexcept { return b_; }

 private:
  First a_;
  Second b_;
  int na_;
};

}  // namespace sbmpo
