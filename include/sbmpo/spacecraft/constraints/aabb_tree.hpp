#pragma once
//! @file aabb_tree.hpp
//! A static bounding-volume hierarchy of axis-aligned boxes: built once at configure time (it
//! allocates then), queried without allocation afterwards. It is the broad phase of the
//! obstacle field (one tree per obstacle kind, over the obstacles' bounds) and the structure of
//! a mesh obstacle (over its triangles).
//!
//! Build: top-down median split of the item centroids along the widest axis, at most
//! `kLeafSize` items per leaf. The tree is balanced by construction: depth <= log2(n / 4) + 2,
//! so the traversal stack below (64 entries, on the call stack) never overflows for any n that
//! fits in memory. Memory: about 2 n / kLeafSize nodes of 56 bytes plus 4 bytes per item.
//! Queries are const and thread-safe; each node visited costs one unit of the WorkMeter.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/geometry.hpp"

namespace sbmpo::spacecraft::geometry {

class AabbTree {
 public:
  static constexpr std::uint32_t kLeafSize = 4;

  struct Node {
    Aabb box;
    std::uint32_t first = 0;  //!< internal: index of the left child (right = first + 1); leaf: first item slot
    std::uint32_t count = 0;  //!< 0: internal node; else the number of items in the leaf
  };

  //! Build over `boxes` (item i has bounds boxes[i]). Allocates; replaces any previous tree.
  void build(const std::vector<Aabb>& boxes) {
    nodes_.clear();
    order_.resize(boxes.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (boxes.empty()) return;
    nodes_.reserve(2 * (boxes.size() / kLeafSize + 1));
    std::vector<Eigen::Vector3d> centre(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) centre[i] = boxes[i].center();
    struct Job {
      std::uint32_t node, begin, end;
    };
    std::vector<Job> jobs;
    nodes_.push_back(Node{});
    jobs.push_back({0, 0, static_cast<std::uint32_t>(boxes.size())});
    while (!jobs.empty()) {
      const Job j = jobs.back();
      jobs.pop_back();
      Aabb box, cbox;
      for (std::uint32_t k = j.begin; k < j.end; ++k) {
        box.grow(boxes[order_[k]]);
        cbox.grow(centre[order_[k]]);
      }
      nodes_[j.node].box = box;
      const std::uint32_t n = j.end - j.begin;
      if (n <= kLeafSize) {
        nodes_[j.node].first = j.begin;
        nodes_[j.node].count = n;
        continue;
      }
      int axis = 0;
      const Eigen::Vector3d ext = cbox.hi - cbox.lo;
      if (ext.y() > ext[axis]) axis = 1;
      if (ext.z() > ext[axis]) axis = 2;
      const std::uint32_t mid = j.begin + n / 2;
      std::nth_element(order_.begin() + j.begin, order_.begin() + mid, order_.begin() + j.end,
                       [&](std::uint32_t a, std::uint32_t b) {
                         return centre[a][axis] < centre[b][axis];
                       });
      const auto left = static_cast<std::uint32_t>(nodes_.size());
      nodes_.push_back(Node{});
      nodes_.push_back(Node{});
      nodes_[j.node].first = left;
      nodes_[j.node].count = 0;
      jobs.push_back({left, j.begin, mid});
      jobs.push_back({left + 1, mid, j.end});
    }
  }

  bool empty() const noexcept { return nodes_.empty(); }
  std::size_t size() const noexcept { return order_.size(); }
  const std::vector<Node>& nodes() const noexcept { return nodes_; }
  //! Bytes held by the tree (for the memory figures).
  std::size_t memory_bytes() const noexcept {
    return nodes_.capacity() * sizeof(Node) + order_.capacity() * sizeof(std::uint32_t);
  }

  //! Depth-first visit of every item whose node boxes all pass `enter(const Aabb&)`; calls
  //! `leaf(item)` for each, which returns false to stop. Returns false when stopped early, by
  //! `leaf` or because `work` ran out (one unit per node).
  template <class Enter, class Leaf>
  bool visit(Enter&& enter, Leaf&& leaf, WorkMeter& work) const noexcept {
    if (nodes_.empty()) return true;
    std::uint32_t stack[kStack];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& nd = nodes_[stack[--top]];
      if (!work.spend(1)) return false;
      if (!enter(nd.box)) continue;
      if (nd.count > 0) {
        for (std::uint32_t k = 0; k < nd.count; ++k)
          if (!leaf(order_[nd.first + k])) return false;
      } else {
        if (top + 2 > kStack) return false;  // cannot happen for a tree built by build()
        stack[top++] = nd.first + 1;
        stack[top++] = nd.first;
      }
    }
    return true;
  }

  //! Branch and bound: visits nodes nearest first by `bound(const Aabb&)` (a lower bound of
  //! whatever `leaf` minimises), skipping those with bound >= best, and stops as soon as best
  //! drops below 0 (contact found). `leaf(item, best)` may lower `best`. Returns false when
  //! `work` ran out: best is then the minimum over the items visited only.
  template <class Bound, class Leaf>
  bool nearest(Bound&& bound, Leaf&& leaf, double& best, WorkMeter& work) const noexcept {
    if (nodes_.empty()) return true;
    struct Entry {
      std::uint32_t node;
      double lb;
    };
    Entry stack[kStack];
    int top = 0;
    stack[top++] = {0, bound(nodes_[0].box)};
    while (top > 0) {
      if (best < 0.0) return true;
      const Entry e = stack[--top];
      if (e.lb >= best) continue;
      const Node& nd = nodes_[e.node];
      if (!work.spend(1)) return false;
      if (nd.count > 0) {
        for (std::uint32_t k = 0; k < nd.count; ++k) leaf(order_[nd.first + k], best);
        continue;
      }
      if (top + 2 > kStack) return false;
      const double l0 = bound(nodes_[nd.first].box), l1 = bound(nodes_[nd.first + 1].box);
      if (l0 <= l1) {  // nearer child on top
        stack[top++] = {nd.first + 1, l1};
        stack[top++] = {nd.first, l0};
      } else {
        stack[top++] = {nd.first, l0};
        stack[top++] = {nd.first + 1, l1};
      }
    }
    return true;
  }

 private:
  static constexpr int kStack = 64;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace sbmpo::spacecraft::geometry
