#pragma once
// A structured tet mesh of a box for the solver tests.

#include <array>

#include "core/tet_mesh.hpp"

namespace sbrm::test {

// nx x ny x nz cubes of edge h, each split into the six tets of its main diagonal (Kuhn); the
// tets of neighbouring cubes share their faces. Node (i, j, k) is i + (nx+1) (j + (ny+1) k).
inline TetMesh box_mesh(int nx, int ny, int nz, double h = 1.0) {
  TetMesh m;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.points.push_back({i * h, j * h, k * h});
  auto id = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
  const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& a : axes) {
          int c[3] = {i, j, k};
          std::array<Index, 4> t{};
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[a[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if (tet_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0)
            std::swap(t[2], t[3]);
          m.tets.push_back(t);
        }
  m.tet_region.assign(m.tets.size(), 0);
  m.region_names = {"box"};
  return m;
}

}  // namespace sbrm::test
