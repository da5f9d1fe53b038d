#pragma once
//! @file implicit_grid.hpp
//! The implicit grid of step 3: a spatial hash from grid cells to vertices.
//!
//! A cell is the integer vector floor(x[index_j] / resolution_j) over the keyed dimensions j.
//! The table uses open addressing with linear probing at a load factor of at most 1/2. Each slot
//! is 16 bytes: the 64-bit hash, the vertex index and an epoch stamp, so clear() is O(1). The
//! table does not store the cell coordinates: on a hash match the caller's `key_of(node)`
//! recomputes the occupant's key from its state and the coordinates are compared, so hash
//! collisions never merge two cells. All memory is taken by reserve(); find() and assign()
//! never allocate.

#include <cmath>
#include <cstdint>
#include <vector>

#include "sbmpo/params.hpp"

namespace sbmpo {

//! Integer coordinates of one cell, with their hash.
struct CellKey {
  std::int32_t c[kMaxGridDims];
  int dims = 0;
  std::uint64_t hash = 0;
};

class ImplicitGrid {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  //! Configure the keyed dimensions and allocate room for `max_cells` occupied cells.
  //! Returns false if the configuration is invalid (nothing is allocated then).
  bool reserve(int dims, const int* index, const double* resolution, std::size_t max_cells) {
    if (dims < 1 || dims > kMaxGridDims) return false;
    for (int j = 0; j < dims; ++j) {
      if (!(resolution[j] > 0.0) || !std::isfinite(resolution[j]) || index[j] < 0) return false;
      index_[j] = index[j];
      inv_res_[j] = 1.0 / resolution[j];
    }
    dims_ = dims;
    std::size_t slots = 16;
    while (slots < 2 * max_cells) slots <<= 1;
    if (slots != slots_.size()) {
      slots_.assign(slots, Slot{0, kNone, 0});
      epoch_ = 1;
    } else {
      clear();
    }
    mask_ = slots - 1;
    max_cells_ = max_cells;
    return true;
  }

  //! Forget every cell, in O(1) (the epoch stamp changes).
  void clear() noexcept {
    ++epoch_;
    if (epoch_ == 0) {  // wrapped after 2^32 clears: reset stamps once
      for (auto& s : slots_) s.epoch = 0;
      epoch_ = 1;
    }
    size_ = 0;
  }

  int dims() const noexcept { return dims_; }
  int index(int j) const noexcept { return index_[j]; }
  std::size_t size() const noexcept { return size_; }
  std::size_t slot_count() const noexcept { return slots_.size(); }

  //! The cell containing state x (x[i] must be convertible to double).
  template <class State>
  CellKey key(const State& x) const noexcept {
    CellKey k;
    k.dims = dims_;
    std::uint64_t h = 0x84222325CBF29CE4ull;
    for (int j = 0; j < dims_; ++j) {
      double v = static_cast<double>(x[index_[j]]) * inv_res_[j];
      // Clamp to the int32 range (NaN maps to the lowest cell); keeps the key well defined.
      if (!(v > -2147483647.0)) v = -2147483647.0;
      if (v > 2147483646.0) v = 2147483646.0;
      // floor without a libm call: truncate, then step down for negative non-integers
      std::int32_t c = static_cast<std::int32_t>(v);
      if (static_cast<double>(c) > v) --c;
      k.c[j] = c;
      h ^= static_cast<std::uint32_t>(k.c[j]);
      h *= 0x100000001B3ull;
      h ^= h >> 29;
    }
    h ^= h >> 32;
    h *= 0xD6E8FEB86659FD93ull;
    h ^= h >> 32;
    k.hash = h;
    return k;
  }

  //! Hint the cache to load the slot where cell k's probe starts.
  void prefetch(const CellKey& k) const noexcept {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(&slots_[k.hash & mask_]);
#else
    (void)k;
#endif
  }
  //! The vertex in the first slot of k's probe when its hash matches (without comparing the
  //! coordinates), else kNone: the occupant probe() will most likely compare against.
  std::uint32_t first_candidate(const CellKey& k) const noexcept {
    const Slot& s = slots_[k.hash & mask_];
    return (s.epoch == epoch_ && s.hash == k.hash) ? s.node : kNone;
  }

  //! The vertex stored for cell k, or kNone. `key_of(node)` must return the CellKey of a
  //! stored vertex (it is called only on a hash match).
  template <class KeyOf>
  std::uint32_t find(const CellKey& k, const KeyOf& key_of) const noexcept {
    return occupant(probe(k, key_of));
  }

  //! One probe for both lookup and insertion: the slot holding cell k, or the empty slot where
  //! it would go. Read it with occupant(); fill or overwrite it with set().
  template <class KeyOf>
  std::size_t probe(const CellKey& k, const KeyOf& key_of) const noexcept {
    std::size_t i = k.hash & mask_;
    for (;;) {
      const Slot& s = slots_[i];
      if (s.epoch != epoch_) return i;
      if (s.hash == k.hash && same_coords(key_of(s.node), k)) return i;
      i = (i + 1) & mask_;
    }
  }
  //! The vertex in a probed slot, or kNone when the slot is empty.
  std::uint32_t occupant(std::size_t slot) const noexcept {
    return slots_[slot].epoch == epoch_ ? slots_[slot].node : kNone;
  }
  //! Put `node` into a slot returned by probe(k) (no other insertion may come in between).
  //! Returns false when the slot is empty and the table already holds max_cells cells.
  bool set(std::size_t slot, const CellKey& k, std::uint32_t node) noexcept {
    Slot& s = slots_[slot];
    if (s.epoch != epoch_) {
      if (size_ >= max_cells_) return false;
      s.epoch = epoch_;
      s.hash = k.hash;
      ++size_;
    }
    s.node = node;
    return true;
  }

  //! Store `node` as the occupant of cell k, replacing any previous occupant.
  //! Returns false when the table already holds max_cells cells and k is new.
  template <class KeyOf>
  bool assign(const CellKey& k, std::uint32_t node, const KeyOf& key_of) noexcept {
    return set(probe(k, key_of), k, node);
  }


 private:
  struct Slot {
    std::uint64_t hash;
    std::uint32_t node;
    std::uint32_t epoch;
  };
  bool same_coords(const CellKey& a, const CellKey& k) const noexcept {
    for (int j = 0; j < dims_; ++j)
      if (a.c[j] != k.c[j]) return false;
    return true;
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0, max_cells_ = 0;
  std::uint32_t epoch_ = 1;
  int dims_ = 0;
  int index_[kMaxGridDims] = {};
  double inv_res_[kMaxGridDims] = {};
};

}  // namespace sbmpo
