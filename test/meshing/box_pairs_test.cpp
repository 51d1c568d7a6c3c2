// The broad phase of the PLC check (meshing/box_pairs.hpp) against every pair tested by brute
// force: each intersecting pair of closed boxes exactly once, whatever the thread count.

#include "meshing/box_pairs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace sbrm {
namespace {

std::vector<std::pair<Index, Index>> brute(const std::vector<Box3>& b) {
  std::vector<std::pair<Index, Index>> out;
  for (size_t i = 0; i < b.size(); ++i)
    for (size_t j = i + 1; j < b.size(); ++j) {
      bool meet = true;
      for (int k = 0; k < 3; ++k) meet = meet && b[i].lo[k] <= b[j].hi[k] && b[j].lo[k] <= b[i].hi[k];
      if (meet) out.emplace_back(static_cast<Index>(i), static_cast<Index>(j));
    }
  return out;
}

std::vector<std::pair<Index, Index>> grid(const std::vector<Box3>& b, unsigned threads, bool& used) {
  std::vector<std::vector<std::pair<Index, Index>>> per(threads);
  used = for_each_box_pair(b, threads, [&](Index i, Index j, unsigned w) { per[w].emplace_back(i, j); });
  std::vector<std::pair<Index, Index>> out;
  for (auto& p : per) out.insert(out.end(), p.begin(), p.end());
  std::sort(out.begin(), out.end());
  return out;
}

// Boxes on a coarse lattice (many touching, repeated and flat ones), of mixed sizes.
std::vector<Box3> random_boxes(size_t n, unsigned seed, double big_fraction) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> cell(0, 40), size(0, 3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Box3> b(n);
  for (auto& x : b)
    for (int k = 0; k < 3; ++k) {
      x.lo[k] = 0.5 * cell(gen);
      x.hi[k] = x.lo[k] + (u(gen) < big_fraction ? 15.0 : 0.5 * size(gen));
    }
  return b;
}

TEST(BoxPairs, EveryIntersectingPairOnceOnAnyThreadCount) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto boxes = random_boxes(1500, seed, seed % 2 ? 0.0 : 0.01);
    const auto expected = brute(boxes);
    for (unsigned threads : {1u, 2u, 3u}) {
      bool used = false;
      const auto got = grid(boxes, threads, used);
      ASSERT_TRUE(used) << seed;
      EXPECT_EQ(got, expected) << "seed " << seed << ", " << threads << " threads";
      EXPECT_EQ(std::set(got.begin(), got.end()).size(), got.size()) << "a pair visited twice";
    }
  }
}

TEST(BoxPairs, EqualPointsAndOneFlatPlane) {
  std::vector<Box3> same(50, Box3{{1, 2, 3}, {1, 2, 3}});
  bool used = false;
  EXPECT_EQ(grid(same, 2, used), brute(same));
  std::vector<Box3> flat = random_boxes(800, 9, 0);
  for (auto& b : flat) b.lo[2] = b.hi[2] = 7;  // every box in the plane z = 7
  EXPECT_EQ(grid(flat, 2, used), brute(flat));
}

TEST(BoxPairs, LeavesUnsuitableBoxesToTheFallback) {
  std::vector<Box3> b = random_boxes(100, 3, 0);
  b[5].hi[0] = INFINITY;
  bool used = true;
  EXPECT_TRUE(grid(b, 1, used).empty());
  EXPECT_FALSE(used);
  // Every box overlapping every other: far too many pairs per cell for a grid to help.
  std::vector<Box3> heap(3000, Box3{{0, 0, 0}, {1, 1, 1}});
  EXPECT_FALSE(for_each_box_pair(heap, 1, [](Index, Index, unsigned) {}));
}

}  // namespace
}  // namespace sbrm
