#pragma once
//! @file open_list.hpp
//! The open list of step 1: a binary min-heap keyed on f = g + w h, with a fixed capacity.
//! Memory is reserved once by reserve() (untouched until used); push() never allocates. Entries
//! that became stale (their vertex was superseded in its grid cell) are skipped lazily by the
//! planner when popped.

#include <cstddef>
#include <cstdint>

#include "sbmpo/detail/buffer.hpp"

namespace sbmpo {

class OpenList {
 public:
  struct Entry {
    double f;            //!< priority: g + w h
    double h;            //!< tie-break: the smaller heuristic (closer to the goal) first
    std::uint32_t node;  //!< index into the planner's node pool
  };

  //! Reserve room for `capacity` entries. The only call that allocates; false when the memory
  //! cannot be had.
  [[nodiscard]] bool reserve(std::size_t capacity) noexcept {
    if (!heap_.reserve(capacity, false)) {
      capacity_ = size_ = 0;
      return false;
    }
    capacity_ = capacity;
    size_ = 0;
    return true;
  }
  [[nodiscard]] bool prefault(bool lock) noexcept { return heap_.prefault(lock); }
  void clear() noexcept { size_ = 0; }
  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }
  const Entry& top() const noexcept { return heap_[0]; }

  //! Insert an entry; returns false (and inserts nothing) when full.
  bool push(const Entry& e) noexcept {
    if (size_ >= capacity_) return false;
    sift_up(size_++, e);
    return true;
  }

  //! Remove and return the entry with the smallest f (ties: smallest h, then oldest node).
  Entry pop() noexcept {
    const Entry out = heap_[0];
    const Entry last = heap_[--size_];
    if (size_ > 0) sift_down(0, last);
    return out;
  }

  //! Give every entry the priority f = key(node) and restore the heap order, in O(n).
  template <class Key>
  void rekey(const Key& key) noexcept {
    for (std::size_t i = 0; i < size_; ++i) heap_[i].f = key(heap_[i].node);
    for (std::size_t i = size_ / 2; i-- > 0;) sift_down(i, heap_[i]);
  }

  static bool less(const Entry& a, const Entry& b) noexcept {
    if (a.f != b.f) return a.f < b.f;
    if (a.h != b.h) return a.h < b.h;
    return a.node < b.node;
  }

 private:
  void sift_up(std::size_t i, const Entry& e) noexcept {
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!less(e, heap_[p])) break;
      heap_[i] = heap_[p];
      i = p;
    }
    heap_[i] = e;
  }
  void sift_down(std::size_t i, const Entry e) noexcept {
    for (;;) {
      std::size_t c = 2 * i + 1;
      if (c >= size_) break;
      if (c + 1 < size_ && less(heap_[c + 1], heap_[c])) ++c;
      if (!less(heap_[c], e)) break;
      heap_[i] = heap_[c];
      i = c;
    }
    heap_[i] = e;
  }

  detail::Buffer<Entry> heap_;
  std::size_t capacity_ = 0, size_ = 0;
};

}  // namespace sbmpo
