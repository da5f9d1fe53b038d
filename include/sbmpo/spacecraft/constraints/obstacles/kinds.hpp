#pragma once
//! @file kinds.hpp
//! The list of obstacle kinds. Each kind is one file in this folder holding its Problem value
//! type (`Spec`, with `kName` and `validate()`) and its compiled geometry (the interface is
//! documented in obstacle_field.hpp). The Problem's variant and the ObstacleField are both
//! generated from this list, so adding a kind is: its file, one entry here, and its YAML reader.

#include <cstddef>
#include <type_traits>
#include <variant>

#include "sbmpo/spacecraft/constraints/obstacles/box.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/cylinder.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/mesh.hpp"
#include "sbmpo/spacecraft/constraints/obstacles/sphere.hpp"

namespace sbmpo::spacecraft::obstacles {

//! A compile-time list of obstacle geometries.
template <class... Geometries>
struct KindList {
  static constexpr std::size_t size = sizeof...(Geometries);
};

//! Every obstacle kind, in the order of the Problem's variant (problem.hpp).
using Kinds = KindList<SphereGeometry, BoxGeometry, CylinderGeometry, MeshGeometry>;

//! std::variant of the kinds' value types.
template <class List>
struct SpecVariant;
template <class... G>
struct SpecVariant<KindList<G...>> {
  using type = std::variant<typename G::Spec...>;
};

//! The geometry of the kind whose value type is `Spec` (void when the list has none).
template <class Spec, class List = Kinds>
struct GeometryOf {
  using type = void;
};
template <class Spec, class First, class... Rest>
struct GeometryOf<Spec, KindList<First, Rest...>> {
  using type = std::conditional_t<std::is_same_v<typename First::Spec, Spec>, First,
                                  typename GeometryOf<Spec, KindList<Rest...>>::type>;
};

}  // namespace sbmpo::spacecraft::obstacles
