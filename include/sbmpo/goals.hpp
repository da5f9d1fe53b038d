#pragma once
//! @file goals.hpp
//! Generic goal regions (meet the Goal interface of concepts.hpp).

#include <array>
#include <cstddef>
#include <cmath>

namespace sbmpo {

//! Goal = every listed state component within its tolerance of the target value:
//! |x[index[j]] - target[j]| <= tolerance[j] for j < count. Fixed capacity, no allocation.
template <class State, int MaxComponents = 16>
struct ComponentToleranceGoal {
  int count = 0;
  std::array<int, MaxComponents> index{};
  std::array<double, MaxComponents> target{};
  std::array<double, MaxComponents> tolerance{};

  //! Add the requirement |x[i] - value| <= tol. Returns *this for chaining.
  ComponentToleranceGoal& require(int i, double value, double tol) noexcept {
    if (count < MaxComponents) {
      const auto c = static_cast<std::size_t>(count);
      index[c] = i;
      target[c] = value;
      tolerance[c] = tol;
      ++count;
    }
    return *this;
  }
  bool contains(const State& x) const noexcept {
    for (std::size_t j = 0; j < static_cast<std::size_t>(count); ++j)
      if (!(std::fabs(static_cast<double>(x[index[j]]) - target[j]) <= tolerance[j])) return false;
    return true;
  }
};

}  // namespace sbmpo
