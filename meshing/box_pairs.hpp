#pragma once
/// \file box_pairs.hpp
/// The broad phase of the PLC check and of the gap searches: every pair of intersecting
/// axis-aligned boxes, found by a uniform grid and visited on several threads. Closed boxes (boxes
/// that only touch intersect), each pair once, exactly the pairs CGAL's box_self_intersection_d
/// reports; boxes too unevenly spread for a grid (a few huge boxes among many, non-finite
/// coordinates) are left to the caller's fallback.

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

struct Box3 {
  std::array<double, 3> lo, hi;
};

/// The box of a triangle, grown by `grow` on every side.
Box3 triangle_box(const Vec3& a, const Vec3& b, const Vec3& c, double grow = 0);

/// Calls visit(i, j, worker) once for every pair i < j of intersecting boxes, from up to `threads`
/// threads (worker in [0, threads): the caller keeps one result list per worker). The grid's cells
/// are split between the workers; the pairs a worker visits, and their order, depend only on the
/// boxes and the thread count. Returns false, having visited nothing, when the grid would need too
/// much work or memory for these boxes (then use box_self_intersection_d).
bool for_each_box_pair(const std::vector<Box3>& boxes, unsigned threads,
                       const std::function<void(Index, Index, unsigned)>& visit);

/// The number of worker threads for `work` items: 1 below 4096 (threads cost more than they
/// save there), else the hardware's (at most 8).
unsigned worker_threads(size_t work);

}  // namespace sbrm
