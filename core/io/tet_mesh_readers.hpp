#pragma once
/// \file tet_mesh_readers.hpp
/// Readers of the tet-mesh files sbrm writes: TetGen .node/.ele(/.face), Gmsh MSH 4.1 (binary or
/// ASCII) and our VTU (appended raw, inline base64 or ASCII data arrays). Malformed input throws InvalidInput
/// naming the file and the line.

#include <filesystem>

#include "core/tet_mesh.hpp"

namespace sbrm {

/// By extension: .vtu, .msh, or .node/.ele (either name, or the base name without extension).
TetMesh read_tet_mesh(const std::filesystem::path& path);

TetMesh read_tetgen_mesh(const std::filesystem::path& base);  ///< base.node, base.ele, base.face if present
TetMesh read_msh41(const std::filesystem::path& path);
TetMesh read_mesh_vtu(const std::filesystem::path& path);

}  // namespace sbrm
