// The tet-mesh writers against sbrm's own readers, in every encoding `sbrm mesh --formats` offers:
// the same points bit for bit, tets, regions, faces, surface markers, well nodes and names.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/io/tet_mesh_readers.hpp"
#include "core/io/tet_mesh_writers.hpp"

namespace sbrm {
namespace {

namespace fs = std::filesystem;

// Two tets sharing a face, in two regions, with coordinates that only round-trip exactly if
// written in full (binary, or the shortest exact decimal).
TetMesh two_tets() {
  TetMesh m;
  m.points = {{0, 0, 0}, {1.0 / 3, 0, 0}, {0, 2.0 / 3, 0}, {0, 0, std::sqrt(2.0)}, {0.1, 0.2, -0.7}};
  m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  for (auto& t : m.tets)
    if (tet_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
  m.tet_region = {0, 1};
  m.region_names = {"upper", "lower"};
  m.faces = {{0, 1, 3}, {0, 2, 4}};
  m.face_surface = {0, 1};
  m.surface_names = {"s_a", "s_b"};
  m.point_well = {kNone, kNone, kNone, 0, kNone};
  return m;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("sbrm_mesh_io_{}", ::getpid());
  fs::create_directories(d);
  return d / name;
}

void expect_same_mesh(const TetMesh& a, const TetMesh& b, bool faces) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_TRUE(a.points[i] == b.points[i]) << i;
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tet_region, b.tet_region);
  if (faces) {
    EXPECT_EQ(a.faces, b.faces);
    EXPECT_EQ(a.face_surface, b.face_surface);
  }
}

TEST(MeshIo, VtuAppendedRawAndAsciiReadBack) {
  const TetMesh m = two_tets();
  for (VtuEncoding e : {VtuEncoding::Appended, VtuEncoding::Ascii}) {
    const fs::path p = scratch(fmt::format("m_{}.vtu", static_cast<int>(e)));
    write_mesh_vtu(p, m, {{1, 2}, {0.1, 0.2}, {0.25, 0.3}}, e);
    const TetMesh r = read_mesh_vtu(p);
    expect_same_mesh(m, r, false);
    EXPECT_EQ(r.point_well, m.point_well);
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(
        ss.str().find(e == VtuEncoding::Appended ? "<AppendedData encoding=\"raw\">" : "format=\"ascii\""),
        std::string::npos);
  }
}

TEST(MeshIo, MshBinaryAndAsciiReadBack) {
  const TetMesh m = two_tets();
  for (MshEncoding e : {MshEncoding::Binary, MshEncoding::Ascii}) {
    const fs::path p = scratch(fmt::format("m_{}.msh", static_cast<int>(e)));
    write_msh41(p, m, e);
    const TetMesh r = read_msh41(p);
    // The writer groups elements by region and surface: here already in that order.
    expect_same_mesh(m, r, true);
    EXPECT_EQ(r.region_names, m.region_names);
    EXPECT_EQ(r.surface_names, m.surface_names);
  }
}

TEST(MeshIo, TruncatedBinaryMshIsAnErrorNamingTheFile) {
  const fs::path p = scratch("cut.msh");
  write_msh41(p, two_tets(), MshEncoding::Binary);
  fs::resize_file(p, fs::file_size(p) / 2);
  try {
    read_msh41(p);
    FAIL() << "a truncated file was read";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cut.msh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sbrm
