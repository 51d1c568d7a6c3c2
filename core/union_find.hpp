#pragma once
/// \file union_find.hpp
/// Disjoint sets with path halving (used for sample-count classes and for PLC cells).

#include <numeric>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  Index find(Index i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(Index a, Index b) { parent[find(a)] = find(b); }
};

}  // namespace sbrm
