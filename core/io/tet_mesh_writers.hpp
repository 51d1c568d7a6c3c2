#pragma once
/// \file tet_mesh_writers.hpp
/// Writers of a TetMesh: VTU (ParaView, meshio; appended raw binary by default, ASCII on request),
/// Gmsh MSH 4.1 (binary by default, ASCII on request; physical groups named after the model's
/// regions and surfaces) and TetGen's .node/.ele/.face.

#include <filesystem>
#include <vector>

#include "core/io/vtu_writer.hpp"
#include "core/tet_mesh.hpp"

namespace sbrm {

/// Per-region rock properties written as cell fields.
struct RegionProperties {
  std::vector<double> kh_md, kv_md, porosity;  ///< per region
};

/// mesh.vtu: tets; cell fields region, kh [mD], kv [mD], porosity; point field well_id (well
/// index + 1, 0 where none).
void write_mesh_vtu(const std::filesystem::path& path, const TetMesh& m, const RegionProperties& props,
                    VtuEncoding encoding = VtuEncoding::Appended);

enum class MshEncoding {
  Binary,  ///< "4.1 1 8": sizes as 8-byte size_t, tags int, coordinates double, little endian
  Ascii,   ///< "4.1 0 8"
};

/// mesh.msh, Gmsh format 4.1: one volume entity and physical volume per region (tag = region + 1),
/// one surface entity and physical surface per model surface with faces (tag = surface + 1).
void write_msh41(const std::filesystem::path& path, const TetMesh& m,
                 MshEncoding encoding = MshEncoding::Binary);

/// base.node (marker = well index + 1), base.ele (attribute = region index + 1, TetGen's
/// orientation), base.face (marker = surface index + 1); 0-based.
void write_tetgen_files(const std::filesystem::path& base, const TetMesh& m);

}  // namespace sbrm
