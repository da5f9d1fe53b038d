#pragma once
//! @file implicit_grid.hpp
//! The implicit grid of step 3: a spatial hash from grid cells to vertices.
//!
//! A cell is the integer vector floor(x[index_j] / (resolution_j 2^level)) over the keyed
//! dimensions j, together with the level: a grid policy (planner.hpp, `UniformGrid` by default)
//! may make cells coarser far from the goal by giving such states a higher level, and cells of
//! different levels never merge.
//!
//! The table uses open addressing with linear probing at a load factor of at most 1/2. Each slot
//! is 16 bytes: the 64-bit hash, the vertex index and an epoch stamp, so clear() is O(1). The
//! table does not store the cell coordinates: on a hash match the caller's `key_of(node)`
//! recomputes the occupant's key from its state and the coordinates are compared, so hash
//! collisions never merge two cells.
//!
//! Memory: reserve() takes two zero-filled slot arrays big enough for the largest table
//! (2 max_cells rounded up to a power of two) and nothing else allocates. A plan starts on a
//! small table at the front of one array and doubles it, rehashing into the other array, as the
//! cells fill; so the memory a plan touches grows with the cells it stores, not with max_cells.

#include <cmath>
#include <cstdint>

#include "sbmpo/detail/buffer.hpp"
#include "sbmpo/params.hpp"

namespace sbmpo {

//! Integer coordinates of one cell, with its level and hash.
struct CellKey {
  std::int32_t c[kMaxGridDims];
  int dims = 0;
  int level = 0;
  std::uint64_t hash = 0;
};

class ImplicitGrid {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  static constexpr int kMaxLevel = 30;
  //! Slots of the table a plan starts with (it grows from there).
  static constexpr std::size_t kInitialSlots = 1024;

  //! Set the keyed dimensions and their cell sizes. False (nothing changed) if invalid.
  [[nodiscard]] bool configure(int dims, const int* index, const double* resolution) noexcept {
    if (dims < 1 || dims > kMaxGridDims) return false;
    for (int j = 0; j < dims; ++j)
      if (!(resolution[j] > 0.0) || !std::isfinite(resolution[j]) || index[j] < 0) return false;
    for (int j = 0; j < dims; ++j) {
      index_[j] = index[j];
      inv_res_[j] = 1.0 / resolution[j];
    }
    dims_ = dims;
    return true;
  }

  //! Reserve room for `max_cells` occupied cells. False when the memory cannot be had (the grid
  //! then holds nothing and must not be used).
  [[nodiscard]] bool reserve(std::size_t max_cells) noexcept {
    std::size_t slots = kInitialSlots;
    while (slots < 2 * max_cells) slots <<= 1;
    const bool fresh = slots_[0].capacity() < slots || slots_[1].capacity() < slots;
    if (!slots_[0].reserve(slots, true) || !slots_[1].reserve(slots, true)) {
      slots_[0].release();
      slots_[1].release();
      max_slots_ = 0;
      return false;
    }
    if (fresh) epoch_ = 0;  // zero-filled arrays: every stamp is 0, older than any epoch
    max_slots_ = slots;
    max_cells_ = max_cells;
    clear();
    return true;
  }

  //! Forget every cell, in O(1) (the epoch stamp changes), and start over on the small table.
  void clear() noexcept {
    if (epoch_ >= 0xFFFFFF00u) {  // a plan bumps the epoch ~32 times at most: reset the stamps
      for (int b = 0; b < 2; ++b)  // once every ~10^8 plans, never inside one
        for (std::size_t i = 0; i < slots_[b].capacity(); ++i) slots_[b][i].epoch = 0;
      epoch_ = 0;
    }
    ++epoch_;
    cur_ = 0;
    active_ = max_slots_ < kInitialSlots ? max_slots_ : kInitialSlots;
    mask_ = active_ - 1;
    size_ = 0;
  }

  int dims() const noexcept { return dims_; }
  int index(int j) const noexcept { return index_[j]; }
  std::size_t size() const noexcept { return size_; }
  std::size_t slot_count() const noexcept { return active_; }
  std::size_t max_slot_count() const noexcept { return max_slots_; }

  //! The cell containing state x at `level` (x[i] must be convertible to double).
  template <class State>
  CellKey key(const State& x, int level = 0) const noexcept {
    CellKey k;
    k.dims = dims_;
    if (level < 0) level = 0;
    if (level > kMaxLevel) level = kMaxLevel;
    k.level = level;
    const double scale = 1.0 / static_cast<double>(std::uint64_t{1} << level);  // exact
    std::uint64_t h = 0x84222325CBF29CE4ull ^ static_cast<std::uint64_t>(level);
    for (int j = 0; j < dims_; ++j) {
      double v = static_cast<double>(x[index_[j]]) * inv_res_[j] * scale;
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
    __builtin_prefetch(&table()[k.hash & mask_]);
#else
    (void)k;
#endif
  }
  //! The vertex in the first slot of k's probe when its hash matches (without comparing the
  //! coordinates), else kNone: the occupant probe() will most likely compare against.
  std::uint32_t first_candidate(const CellKey& k) const noexcept {
    const Slot& s = table()[k.hash & mask_];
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
    const Slot* t = table();
    std::size_t i = k.hash & mask_;
    for (;;) {
      const Slot& s = t[i];
      if (s.epoch != epoch_) return i;
      if (s.hash == k.hash && same_coords(key_of(s.node), k)) return i;
      i = (i + 1) & mask_;
    }
  }
  //! The vertex in a probed slot, or kNone when the slot is empty.
  std::uint32_t occupant(std::size_t slot) const noexcept {
    const Slot& s = table()[slot];
    return s.epoch == epoch_ ? s.node : kNone;
  }
  //! Put `node` into a slot returned by probe(k) (no other insertion may come in between).
  //! A new cell may make the table grow, after which k is probed again with `key_of`.
  //! Returns false when the slot is empty and the table already holds max_cells cells.
  template <class KeyOf>
  [[nodiscard]] bool set(std::size_t slot, const CellKey& k, std::uint32_t node, const KeyOf& key_of) noexcept {
    Slot* t = table();
    if (t[slot].epoch != epoch_) {
      if (size_ >= max_cells_) return false;
      if (2 * (size_ + 1) > active_ && active_ < max_slots_) {
        grow();
        slot = probe(k, key_of);
        t = table();
      }
      t[slot].epoch = epoch_;
      t[slot].hash = k.hash;
      ++size_;
    }
    t[slot].node = node;
    return true;
  }

  //! Store `node` as the occupant of cell k, replacing any previous occupant.
  //! Returns false when the table already holds max_cells cells and k is new.
  template <class KeyOf>
  [[nodiscard]] bool assign(const CellKey& k, std::uint32_t node, const KeyOf& key_of) noexcept {
    return set(probe(k, key_of), k, node, key_of);
  }

  //! Write every page of the reserved slot arrays (see detail::Buffer::prefault).
  [[nodiscard]] bool prefault(bool lock) noexcept {
    const bool a = slots_[0].prefault(lock);  // both, whatever the first returns
    const bool b = slots_[1].prefault(lock);
    return a && b;
  }

 private:
  struct Slot {
    std::uint64_t hash;
    std::uint32_t node;
    std::uint32_t epoch;
  };
  Slot* table() noexcept { return slots_[cur_].data(); }
  const Slot* table() const noexcept { return slots_[cur_].data(); }

  //! Double the table into the other array. The stored hashes place the cells again; no key is
  //! recomputed and no cell is compared (the cells are distinct already).
  void grow() noexcept {
    const Slot* old = table();
    const std::size_t old_active = active_;
    const std::uint32_t old_epoch = epoch_++;  // clear() keeps room for every doubling
    cur_ ^= 1;
    active_ = 2 * old_active;
    mask_ = active_ - 1;
    Slot* t = table();
    for (std::size_t i = 0; i < old_active; ++i) {
      if (old[i].epoch != old_epoch) continue;
      std::size_t j = old[i].hash & mask_;
      while (t[j].epoch == epoch_) j = (j + 1) & mask_;
      t[j] = Slot{old[i].hash, old[i].node, epoch_};
    }
  }

  bool same_coords(const CellKey& a, const CellKey& k) const noexcept {
    if (a.level != k.level) return false;
    for (int j = 0; j < dims_; ++j)
      if (a.c[j] != k.c[j]) return false;
    return true;
  }

  detail::Buffer<Slot> slots_[2];
  int cur_ = 0;
  std::size_t active_ = 0, mask_ = 0, size_ = 0, max_cells_ = 0, max_slots_ = 0;
  std::uint32_t epoch_ = 0;
  int dims_ = 0;
  int index_[kMaxGridDims] = {};
  double inv_res_[kMaxGridDims] = {};
};

}  // namespace sbmpo
