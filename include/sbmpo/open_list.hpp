#pragma once
//! @file open_list.hpp
//! The open list of step 1: a binary min-heap keyed on f = g + w h, with a fixed capacity.
//! Memory is taken once by reserve(); push() never allocates. Entries that became stale (their
//! vertex was superseded in its grid cell) are skipped lazily by the planner when popped.

#include <cstdint>
#include <vector>

namespace sbmpo {

class OpenList {
 public:
  struct Entry {
    double f;            //!< priority: g + w h
    double h;            //!< tie-break: the smaller heuristic (closer to the goal) first
    std::uint32_t node;  //!< index into the planner's node pool
  };

  //! Allocate room for `capacity` entries. The only call that allocates.
  void reserve(std::size_t capacity) {
    heap_.reserve(capacity);
    capacity_ = capacity;
  }
  void clear() noexcept { heap_.clear(); }
  bool empty() const noexcept { return heap_.empty(); }
  std::size_t size() const noexcept { return heap_.size(); }
  std::size_t capacity() const noexcept { return capacity_; }
  const Entry& top() const noexcept { return heap_.front(); }

  //! Insert an entry; returns false (and inserts nothing) when full.
  bool push(const Entry& e) noexcept {
    if (heap_.size() >= capacity_) return false;
    heap_.push_back(e);  // within the reserved capacity: no allocation
    std::size_t i = heap_.size() - 1;
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!less(e, heap_[p])) break;
      heap_[i] = heap_[p];
      i = p;
    }
    heap_[i] = e;
    return true;
  }

  //! Remove and return the entry with the smallest f (ties: smallest h, then oldest node).
  Entry pop() noexcept {
    const Entry out = heap_.front();
    const Entry last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        std::size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && less(heap_[c + 1], heap_[c])) ++c;
        if (!less(heap_[c], last)) break;
        heap_[i] = heap_[c];
        i = c;
      }
      heap_[i] = last;
    }
    return out;
  }

  static bool less(const Entry& a, const Entry& b) noexcept {
    if (a.f != b.f) return a.f < b.f;
    if (a.h != b.h) return a.h < b.h;
    return a.node < b.node;
  }

 private:
  std::vector<Entry> heap_;
  std::size_t capacity_ = 0;
};

}  // namespace sbmpo
