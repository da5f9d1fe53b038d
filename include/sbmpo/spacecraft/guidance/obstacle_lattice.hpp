#pragma once
//! @file obstacle_lattice.hpp
//! The cell lattice behind ObstacleBound (obstacle_bound.hpp): a box of nx x ny x nz cells with a
//! layer of "outside" cells around it (no bounds checks in the search), each cell free or
//! blocked, and the shortest lattice distance from every free cell to one cell: Dijkstra,
//! 26-connected, each move as long as the distance between the cell centres (1, √2 or √3
//! cells), a diagonal move only when every cell of its 2x2(x2) block is free (no corner
//! cutting). Every move is at least one cell long, so a queue of four buckets one cell wide is
//! exact (a cell's neighbours land 1 to 2 buckets later) and O(1) per operation.
//!
//! Memory is reserved once (reserve(), allocates); shape() and solve() allocate nothing. About
//! 14 bytes a cell.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace sbmpo::spacecraft {

namespace detail::obstacle_lattice {
//! The 26 moves of the lattice, and for each the cells that must be free besides its target.
struct Moves {
  int d[26][3];
  float len[26];  // in cells
  int n_side[26];
  int side[26][6][3];
  Moves() noexcept {
    int k = 0;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          if (x == 0 && y == 0 && z == 0) continue;
          const int m[3] = {x, y, z};
          d[k][0] = x, d[k][1] = y, d[k][2] = z;
          len[k] = static_cast<float>(std::sqrt(static_cast<double>(x * x + y * y + z * z)));
          // Every cell of the move's 2x2x2 (or 2x2, 2) block other than the two ends.
          int n = 0;
          for (int s = 1; s < 7; ++s) {
            int c[3];
            bool ok = true, full = true;
            for (int a = 0; a < 3; ++a) {
              const int bit = (s >> a) & 1;
              if (bit && m[a] == 0) ok = false;
              c[a] = bit ? m[a] : 0;
              if (m[a] != 0 && !bit) full = false;
            }
            if (!ok || full) continue;
            side[k][n][0] = c[0], side[k][n][1] = c[1], side[k][n][2] = c[2];
            ++n;
          }
          n_side[k] = n;
          ++k;
        }
  }
};
}  // namespace detail::obstacle_lattice

class ObstacleLattice {
 public:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  static constexpr std::uint8_t kNoParent = 0xFF;
  using Moves = detail::obstacle_lattice::Moves;
  static const Moves& moves() noexcept {
    static const Moves m;
    return m;
  }

  //! Room for `cells` cells, outside layer included (allocates).
  void reserve(std::size_t cells) {
    dist_.assign(cells, kInf);
    flags_.assign(cells, kOutside);
    parent_.assign(cells, kNoParent);
    next_.assign(cells, -1);
    prev_.assign(cells, -1);
  }
  std::size_t capacity() const noexcept { return dist_.size(); }
  std::size_t memory_bytes() const noexcept {
    return capacity() * (sizeof(float) + 2 * sizeof(std::uint8_t) + 2 * sizeof(std::int32_t));
  }
  //! Whether a box of n cells (outside layer included) fits.
  bool fits(int nx, int ny, int nz) const noexcept {
    return static_cast<double>(nx + 2) * (ny + 2) * (nz + 2) <= static_cast<double>(capacity());
  }

  //! Start over with an nx x ny x nz box of free cells (false if it does not fit).
  bool shape(int nx, int ny, int nz) noexcept {
    if (nx < 1 || ny < 1 || nz < 1 || !fits(nx, ny, nz)) return false;
    n_[0] = nx, n_[1] = ny, n_[2] = nz;
    const std::size_t total =
        static_cast<std::size_t>(nx + 2) * static_cast<std::size_t>(ny + 2) * static_cast<std::size_t>(nz + 2);
    std::fill(dist_.begin(), dist_.begin() + static_cast<std::ptrdiff_t>(total), kInf);
    std::fill(parent_.begin(), parent_.begin() + static_cast<std::ptrdiff_t>(total), kNoParent);
    std::fill(flags_.begin(), flags_.begin() + static_cast<std::ptrdiff_t>(total), kOutside);
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        const std::size_t row = static_cast<std::size_t>(index(0, y, z));
        std::fill(flags_.begin() + static_cast<std::ptrdiff_t>(row), flags_.begin() + static_cast<std::ptrdiff_t>(row + static_cast<std::size_t>(nx)),
                  std::uint8_t{0});
      }
    reached_ = 0;
    return true;
  }
  int n(int axis) const noexcept { return n_[axis]; }
  bool in_box(int x, int y, int z) const noexcept {
    return x >= 0 && y >= 0 && z >= 0 && x < n_[0] && y < n_[1] && z < n_[2];
  }
  //! Mark a cell blocked; true if it was free.
  bool block(int x, int y, int z) noexcept {
    std::uint8_t& f = flags_[static_cast<std::size_t>(index(x, y, z))];
    if (f & kBlocked) return false;
    f |= kBlocked;
    return true;
  }
  bool blocked(int x, int y, int z) const noexcept {
    return (flags_[static_cast<std::size_t>(index(x, y, z))] & kBlocked) != 0;
  }
  //! Lattice distance to the target cell (cells x h, as given to solve()); +inf: not reached.
  float value(int x, int y, int z) const noexcept { return dist_[static_cast<std::size_t>(index(x, y, z))]; }
  //! The move (index in moves()) toward the target from a reached cell; kNoParent at the target.
  std::uint8_t parent(int x, int y, int z) const noexcept { return parent_[static_cast<std::size_t>(index(x, y, z))]; }
  std::int64_t reached() const noexcept { return reached_; }

  //! Dijkstra from cell (x, y, z) over the free cells; distances are scaled by `h` (m per cell).
  //! False if that cell is blocked.
  bool solve(int gx, int gy, int gz, double h) noexcept {
    if (!in_box(gx, gy, gz) || blocked(gx, gy, gz)) return false;
    const Moves& mv = moves();
    const std::int64_t sx = 1, sy = n_[0] + 2, sz = static_cast<std::int64_t>(n_[0] + 2) * (n_[1] + 2);
    std::int64_t off[26], side_off[26][6];
    for (int k = 0; k < 26; ++k) {
      off[k] = mv.d[k][0] * sx + mv.d[k][1] * sy + mv.d[k][2] * sz;
      for (int j = 0; j < mv.n_side[k]; ++j)
        side_off[k][j] = mv.side[k][j][0] * sx + mv.side[k][j][1] * sy + mv.side[k][j][2] * sz;
    }
    constexpr int kB = 4;
    std::int32_t head[kB] = {-1, -1, -1, -1};
    const auto slot = [](float d) noexcept { return static_cast<int>(static_cast<std::int64_t>(d) % kB); };
    const auto link = [&](std::int32_t i, float d) noexcept {
      const int b = slot(d);
      prev_[static_cast<std::size_t>(i)] = -1;
      next_[static_cast<std::size_t>(i)] = head[b];
      if (head[b] >= 0) prev_[static_cast<std::size_t>(head[b])] = i;
      head[b] = i;
    };
    const auto unlink = [&](std::int32_t i, float d) noexcept {
      const std::int32_t p = prev_[static_cast<std::size_t>(i)], q = next_[static_cast<std::size_t>(i)];
      if (p >= 0) next_[static_cast<std::size_t>(p)] = q;
      else head[slot(d)] = q;
      if (q >= 0) prev_[static_cast<std::size_t>(q)] = p;
    };
    const std::int64_t ig = index(gx, gy, gz);
    dist_[static_cast<std::size_t>(ig)] = 0.0f;  // in cells while searching
    flags_[static_cast<std::size_t>(ig)] |= kQueued;
    link(static_cast<std::int32_t>(ig), 0.0f);
    std::int64_t queued = 1, cur = 0;
    while (queued > 0) {
      const int b = static_cast<int>(cur % kB);
      while (head[b] >= 0) {
        const std::int32_t i = head[b];
        const float di = dist_[static_cast<std::size_t>(i)];
        unlink(i, di);
        --queued;
        std::uint8_t& fi = flags_[static_cast<std::size_t>(i)];
        fi = static_cast<std::uint8_t>((fi & ~kQueued) | kDone);
        ++reached_;
        for (int k = 0; k < 26; ++k) {
          const std::int64_t j = i + off[k];
          const std::uint8_t fj = flags_[static_cast<std::size_t>(j)];
          if (fj & (kBlocked | kOutside | kDone)) continue;
          const float nd = di + mv.len[k];
          float& dj = dist_[static_cast<std::size_t>(j)];
          if (!(nd < dj)) continue;
          bool clear = true;
          for (int s = 0; s < mv.n_side[k] && clear; ++s)
            clear = !(flags_[static_cast<std::size_t>(i + side_off[k][s])] & (kBlocked | kOutside));
          if (!clear) continue;
          if (fj & kQueued) {
            unlink(static_cast<std::int32_t>(j), dj);
          } else {
            flags_[static_cast<std::size_t>(j)] |= kQueued;
            ++queued;
          }
          dj = nd;
          parent_[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(25 - k);  // the opposite move
          link(static_cast<std::int32_t>(j), nd);
        }
      }
      ++cur;
    }
    const float hf = static_cast<float>(h);
    const std::size_t total = static_cast<std::size_t>(n_[0] + 2) * static_cast<std::size_t>(n_[1] + 2) *
                              static_cast<std::size_t>(n_[2] + 2);
    for (std::size_t i = 0; i < total; ++i)
      if (dist_[i] < kInf) dist_[i] *= hf;
    return true;
  }

 private:
  static constexpr std::uint8_t kBlocked = 1, kOutside = 2, kDone = 4, kQueued = 8;

  std::int64_t index(int x, int y, int z) const noexcept {
    return (static_cast<std::int64_t>(z + 1) * (n_[1] + 2) + (y + 1)) * (n_[0] + 2) + (x + 1);
  }

  std::vector<float> dist_;
  std::vector<std::uint8_t> flags_, parent_;
  std::vector<std::int32_t> next_, prev_;  // bucket lists
  int n_[3] = {0, 0, 0};
  std::int64_t reached_ = 0;
};

}  // namespace sbmpo::spacecraft
