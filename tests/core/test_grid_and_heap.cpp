// The implicit grid against a brute-force linear scan, and the binary heap against sorting.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sbmpo/implicit_grid.hpp"
#include "sbmpo/open_list.hpp"
#include "sbmpo/rng.hpp"

TEST(ImplicitGrid, MatchesLinearScan) {
  constexpr int D = 5;
  const int idx[D] = {0, 2, 3, 5, 6};
  const double res[D] = {0.5, 1.0, 0.1, 2.0, 0.3};
  sbmpo::ImplicitGrid g;
  ASSERT_TRUE(g.configure(D, idx, res));
  ASSERT_TRUE(g.reserve(5000));
  sbmpo::Rng rng(5);
  struct Entry {
    std::array<long, D> cell;
    std::uint32_t node;
  };
  std::vector<Entry> brute;
  std::vector<std::array<double, 7>> states;  // the "vertex pool": key_of recomputes from it
  const auto key_of = [&](std::uint32_t node) { return g.key(states[node]); };
  for (std::uint32_t n = 0; n < 4000; ++n) {
    std::array<double, 7> x{};
    for (auto& v : x) v = std::floor(-3 + 6 * rng.uniform01()) * 0.37 + 0.01 * rng.uniform01();
    states.push_back(x);
    const sbmpo::CellKey k = g.key(x);
    std::array<long, D> cell;
    for (int j = 0; j < D; ++j) cell[j] = static_cast<long>(std::floor(x[idx[j]] / res[j]));
    for (int j = 0; j < D; ++j) ASSERT_EQ(k.c[j], cell[j]);
    // lookup before insert agrees with the scan
    auto it = std::find_if(brute.begin(), brute.end(), [&](const Entry& e) { return e.cell == cell; });
    const std::uint32_t found = g.find(k, key_of);
    if (it == brute.end()) {
      ASSERT_EQ(found, sbmpo::ImplicitGrid::kNone);
      brute.push_back({cell, n});
    } else {
      ASSERT_EQ(found, it->node);
      if (rng() % 2) it->node = n;  // replace the occupant sometimes
      else continue;
    }
    ASSERT_TRUE(g.assign(k, n, key_of));
  }
  EXPECT_EQ(g.size(), brute.size());
  for (const auto& e : brute) {
    sbmpo::CellKey k = g.key(std::array<double, 7>{});
    // rebuild the key from the cell by using a point at the cell's centre
    std::array<double, 7> x{};
    for (int j = 0; j < D; ++j) x[idx[j]] = (static_cast<double>(e.cell[j]) + 0.5) * res[j];
    k = g.key(x);
    EXPECT_EQ(g.find(k, key_of), e.node);
  }
  g.clear();
  EXPECT_EQ(g.size(), 0u);
  EXPECT_EQ(g.find(g.key(std::array<double, 7>{}), key_of), sbmpo::ImplicitGrid::kNone);
}

TEST(ImplicitGrid, RejectsBadConfigurationAndRespectsCapacity) {
  sbmpo::ImplicitGrid g;
  const int idx[2] = {0, 1};
  const double bad[2] = {1.0, 0.0};
  EXPECT_FALSE(g.configure(2, idx, bad));
  EXPECT_FALSE(g.configure(0, idx, bad));
  const double res[2] = {1.0, 1.0};
  ASSERT_TRUE(g.configure(2, idx, res));
  ASSERT_TRUE(g.reserve(3));
  std::array<std::array<double, 2>, 10> st{};
  const auto key_of = [&](std::uint32_t node) { return g.key(st[node]); };
  for (int i = 0; i < 3; ++i) {
    st[i] = {double(i), 0};
    EXPECT_TRUE(g.assign(g.key(st[i]), i, key_of));
  }
  st[9] = {9.0, 0};
  EXPECT_FALSE(g.assign(g.key(st[9]), 9, key_of));
  st[7] = {1.5, 0.2};
  EXPECT_TRUE(g.assign(g.key(st[7]), 7, key_of));  // existing cell: replace
  EXPECT_EQ(g.find(g.key(std::array<double, 2>{1.0, 0.0}), key_of), 7u);
  // NaN and huge values map to a defined cell and do not crash
  EXPECT_EQ(g.find(g.key(std::array<double, 2>{NAN, 1e300}), key_of), sbmpo::ImplicitGrid::kNone);
  // negative non-integers floor downwards
  EXPECT_EQ(g.key(std::array<double, 2>{-0.5, -1.0}).c[0], -1);
  EXPECT_EQ(g.key(std::array<double, 2>{-0.5, -1.0}).c[1], -1);
  EXPECT_EQ(g.key(std::array<double, 2>{0.999, 2.0}).c[0], 0);
}

TEST(OpenList, PopsInSortedOrder) {
  sbmpo::OpenList h;
  ASSERT_TRUE(h.reserve(3000));
  sbmpo::Rng rng(9);
  std::vector<sbmpo::OpenList::Entry> all;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const sbmpo::OpenList::Entry e{std::floor(rng.uniform01() * 50), rng.uniform01(), i};
    all.push_back(e);
    ASSERT_TRUE(h.push(e));
  }
  EXPECT_FALSE(h.push({0, 0, 0})) << "push beyond capacity must fail";
  std::sort(all.begin(), all.end(), sbmpo::OpenList::less);
  for (const auto& e : all) {
    const auto p = h.pop();
    ASSERT_EQ(p.node, e.node);
  }
  EXPECT_TRUE(h.empty());
}

// The table starts small and doubles as cells fill (rehashing into its second array); every
// cell stays findable across the growth, after clear() the small table is used again, and the
// same grid reserved again for fewer cells keeps its memory.
TEST(ImplicitGrid, GrowsAndKeepsEveryCell) {
  sbmpo::ImplicitGrid g;
  const int idx[2] = {0, 1};
  const double res[2] = {1.0, 1.0};
  ASSERT_TRUE(g.configure(2, idx, res));
  ASSERT_TRUE(g.reserve(100000));
  EXPECT_EQ(g.slot_count(), sbmpo::ImplicitGrid::kInitialSlots);
  std::vector<std::array<double, 2>> st;
  const auto key_of = [&](std::uint32_t node) { return g.key(st[node]); };
  for (int round = 0; round < 2; ++round) {
    st.clear();
    g.clear();
    for (std::uint32_t i = 0; i < 50000; ++i) {
      st.push_back({double(i % 300), double(i / 300)});
      ASSERT_TRUE(g.assign(g.key(st.back()), i, key_of));
    }
    EXPECT_EQ(g.size(), 50000u);
    EXPECT_GE(g.slot_count(), 2u * 50000u);
    EXPECT_LE(g.slot_count(), g.max_slot_count());
    for (std::uint32_t i = 0; i < 50000; ++i) ASSERT_EQ(g.find(g.key(st[i]), key_of), i);
    EXPECT_EQ(g.find(g.key(std::array<double, 2>{-5.0, -5.0}), key_of), sbmpo::ImplicitGrid::kNone);
  }
  g.clear();
  EXPECT_EQ(g.slot_count(), sbmpo::ImplicitGrid::kInitialSlots);
  ASSERT_TRUE(g.reserve(10));  // a smaller reservation reuses the memory it has
  EXPECT_EQ(g.max_slot_count(), sbmpo::ImplicitGrid::kInitialSlots);
  st.assign(11, {0.0, 0.0});
  for (std::uint32_t i = 0; i < 10; ++i) {
    st[i] = {double(i), 0.0};
    ASSERT_TRUE(g.assign(g.key(st[i]), i, key_of));
  }
  st[10] = {10.0, 0.0};
  EXPECT_FALSE(g.assign(g.key(st[10]), 10, key_of)) << "the new capacity holds";
}

// Cells of different levels never merge, and a level-L cell is 2^L base cells wide.
TEST(ImplicitGrid, LevelsAreCoarserAndSeparate) {
  sbmpo::ImplicitGrid g;
  const int idx[1] = {0};
  const double res[1] = {0.5};
  ASSERT_TRUE(g.configure(1, idx, res));
  ASSERT_TRUE(g.reserve(16));
  const std::array<double, 1> x{3.2};
  EXPECT_EQ(g.key(x, 0).c[0], 6);
  EXPECT_EQ(g.key(x, 2).c[0], 1);  // cell of 2 m
  std::vector<std::array<double, 1>> st{x, x};
  std::vector<int> lv{0, 2};
  const auto key_of = [&](std::uint32_t node) { return g.key(st[node], lv[node]); };
  ASSERT_TRUE(g.assign(g.key(x, 0), 0, key_of));
  EXPECT_EQ(g.find(g.key(x, 2), key_of), sbmpo::ImplicitGrid::kNone);
  ASSERT_TRUE(g.assign(g.key(x, 2), 1, key_of));
  EXPECT_EQ(g.find(g.key(x, 0), key_of), 0u);
  EXPECT_EQ(g.find(g.key(std::array<double, 1>{3.9}, 2), key_of), 1u);
}

// Re-keying the heap (the anytime schedule) restores the order for the new priorities.
TEST(OpenList, RekeyRestoresOrder) {
  sbmpo::OpenList h;
  ASSERT_TRUE(h.reserve(2000));
  sbmpo::Rng rng(3);
  std::vector<double> g(2000), hv(2000);
  for (std::uint32_t i = 0; i < 2000; ++i) {
    g[i] = rng.uniform01() * 100;
    hv[i] = rng.uniform01() * 100;
    ASSERT_TRUE(h.push({g[i] + 3.0 * hv[i], hv[i], i}));
  }
  h.rekey([&](std::uint32_t id) { return g[id] + 1.0 * hv[id]; });
  double last = -1;
  while (!h.empty()) {
    const auto e = h.pop();
    ASSERT_DOUBLE_EQ(e.f, g[e.node] + hv[e.node]);
    ASSERT_GE(e.f, last);
    last = e.f;
  }
}
