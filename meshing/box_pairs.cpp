// A uniform grid over the boxes (box_pairs.hpp): each box goes into every cell it overlaps, and a
// pair is visited in the one cell that holds the low corner of the pair's intersection.

#include "meshing/box_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <thread>

namespace sbrm {

Box3 triangle_box(const Vec3& a, const Vec3& b, const Vec3& c, double grow) {
  Box3 x;
  for (int k = 0; k < 3; ++k) {
    x.lo[k] = std::min({a[k], b[k], c[k]}) - grow;
    x.hi[k] = std::max({a[k], b[k], c[k]}) + grow;
  }
  return x;
}

unsigned worker_threads(size_t work) {
  if (work < 4096) return 1;
  return std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

bool for_each_box_pair(const std::vector<Box3>& boxes, unsigned threads,
                       const std::function<void(Index, Index, unsigned)>& visit) {
  const size_t n = boxes.size();
  if (n < 2) return true;
  std::array<double, 3> glo{INFINITY, INFINITY, INFINITY}, ghi{-INFINITY, -INFINITY, -INFINITY};
  double sum_extent = 0;
  for (const Box3& b : boxes) {
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(b.lo[k]) || !std::isfinite(b.hi[k]) || !(b.lo[k] <= b.hi[k])) return false;
      glo[k] = std::min(glo[k], b.lo[k]);
      ghi[k] = std::max(ghi[k], b.hi[k]);
      e = std::max(e, b.hi[k] - b.lo[k]);
    }
    sum_extent += e;
  }
  double span = 0;
  for (int k = 0; k < 3; ++k) span = std::max(span, ghi[k] - glo[k]);
  if (!std::isfinite(span)) return false;
  // Cells of about the mean box size, at most ~4 cells per box in all.
  double cell = std::max(sum_extent / static_cast<double>(n), span * 1e-6);
  if (!(cell > 0)) cell = 1;  // every box the same point
  std::array<std::int64_t, 3> dims{};
  std::int64_t ncells = 0;
  for (;;) {
    ncells = 1;
    for (int k = 0; k < 3; ++k) {
      dims[k] = static_cast<std::int64_t>(std::min((ghi[k] - glo[k]) / cell, 1e6)) + 1;
      ncells *= dims[k];
    }
    if (ncells <= 4 * static_cast<std::int64_t>(n) + 64) break;
    cell *= 1.25;
  }
  // The cell of a coordinate: monotone in it, so a box's cells are those of its two corners' range.
  auto cell_of = [&](double x, int k) {
    return static_cast<std::int32_t>(std::min((x - glo[k]) / cell, static_cast<double>(dims[k] - 1)));
  };
  std::vector<std::array<std::int32_t, 6>> range(n);  // per box: lo cell, hi cell per axis
  std::uint64_t entries = 0;
  for (size_t i = 0; i < n; ++i) {
    std::uint64_t e = 1;
    for (int k = 0; k < 3; ++k) {
      range[i][k] = cell_of(boxes[i].lo[k], k);
      range[i][3 + k] = cell_of(boxes[i].hi[k], k);
      e *= static_cast<std::uint64_t>(range[i][3 + k] - range[i][k] + 1);
    }
    entries += e;
    if (entries > 16 * n + (1u << 20)) return false;  // huge boxes among small ones
  }
  auto linear = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * dims[1] + j) * dims[2] + k;
  };
  std::vector<std::uint32_t> start(static_cast<size_t>(ncells) + 1, 0);
  auto each_cell = [&](size_t b, auto&& f) {
    const auto& r = range[b];
    for (std::int64_t i = r[0]; i <= r[3]; ++i)
      for (std::int64_t j = r[1]; j <= r[4]; ++j)
        for (std::int64_t k = r[2]; k <= r[5]; ++k) f(linear(i, j, k));
  };
  for (size_t b = 0; b < n; ++b) each_cell(b, [&](std::int64_t c) { ++start[c + 1]; });
  std::uint64_t work = 0;
  for (std::int64_t c = 0; c < ncells; ++c) {
    const std::uint64_t k = start[c + 1];
    work += k * (k - (k > 0)) / 2 + 1;
    start[c + 1] += start[c];
  }
  if (work > 64 * static_cast<std::uint64_t>(n) + (1u << 24)) return false;  // many boxes in one cell
  std::vector<Index> ids(entries);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t b = 0; b < n; ++b)
      each_cell(b, [&](std::int64_t c) { ids[fill[c]++] = static_cast<Index>(b); });
  }
  // The cells split between the workers by their pair work.
  threads = std::max(1u, threads);
  std::vector<std::int64_t> first(threads + 1, ncells);
  first[0] = 0;
  {
    std::uint64_t acc = 0;
    unsigned w = 1;
    for (std::int64_t c = 0; c < ncells && w < threads; ++c) {
      const std::uint64_t k = start[c + 1] - start[c];
      acc += k * (k - (k > 0)) / 2 + 1;
      while (w < threads && acc * threads >= work * w) first[w++] = c + 1;
    }
  }
  auto run = [&](unsigned w) {
    for (std::int64_t c = first[w]; c < first[w + 1]; ++c) {
      const std::uint32_t s = start[c], e = start[c + 1];
      if (e - s < 2) continue;
      const std::int32_t ck = static_cast<std::int32_t>(c % dims[2]);
      const std::int32_t cj = static_cast<std::int32_t>((c / dims[2]) % dims[1]);
      const std::int32_t ci = static_cast<std::int32_t>(c / (dims[2] * dims[1]));
      for (std::uint32_t x = s; x + 1 < e; ++x) {
        const Index a = ids[x];
        const Box3& ba = boxes[a];
        const auto& ra = range[a];
        for (std::uint32_t y = x + 1; y < e; ++y) {
          const Index b = ids[y];  // > a: boxes enter the cells in order
          const Box3& bb = boxes[b];
          if (ba.lo[0] > bb.hi[0] || bb.lo[0] > ba.hi[0] || ba.lo[1] > bb.hi[1] || bb.lo[1] > ba.hi[1] ||
              ba.lo[2] > bb.hi[2] || bb.lo[2] > ba.hi[2])
            continue;
          // Visited in the cell of the intersection's low corner only.
          const auto& rb = range[b];
          if (std::max(ra[0], rb[0]) != ci || std::max(ra[1], rb[1]) != cj || std::max(ra[2], rb[2]) != ck)
            continue;
          visit(a, b, w);
        }
      }
    }
  };
  if (threads == 1) {
    run(0);
    return true;
  }
  std::vector<std::exception_ptr> failed(threads);
  {
    // jthreads: if starting one fails (EAGAIN under a memory limit), the started ones are joined.
    std::vector<std::jthread> pool;
    auto guarded = [&](unsigned w) {
      try {
        run(w);
      } catch (...) {
        failed[w] = std::current_exception();
      }
    };
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back(guarded, w);
    guarded(0);
  }
  for (auto& f : failed)
    if (f) std::rethrow_exception(f);
  return true;
}

}  // namespace sbrm
