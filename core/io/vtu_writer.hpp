#pragma once
/// \file vtu_writer.hpp
/// VTK XML unstructured grid (.vtu) writer, read by ParaView, VTK and meshio: by default the data
/// arrays appended raw after the XML (`<AppendedData encoding="raw">`, UInt64 length headers, little
/// endian), or as ASCII text on request.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

/// VTK cell type numbers used here.
enum VtkCellType : std::uint8_t { kVtkLine = 3, kVtkTriangle = 5, kVtkQuad = 9, kVtkTetra = 10 };

struct VtuField {
  std::string name;
  int components = 1;
  std::vector<double> f64;        ///< used when !is_int
  std::vector<std::int32_t> i32;  ///< used when is_int
  bool is_int = false;
};

struct VtuMesh {
  std::vector<Vec3> points;
  std::vector<std::int64_t> connectivity;  ///< all cells' point indices, one after another
  std::vector<std::int64_t> offsets;       ///< end of each cell in connectivity
  std::vector<std::uint8_t> types;         ///< VTK cell type of each cell
  std::vector<VtuField> point_fields, cell_fields;

  void add_cell(VtkCellType type, std::initializer_list<std::int64_t> nodes);
  size_t num_cells() const { return types.size(); }
};

VtuField int_field(std::string name, std::vector<std::int32_t> values);
VtuField real_field(std::string name, std::vector<double> values, int components = 1);

enum class VtuEncoding {
  Appended,  ///< raw binary appended data (the default: no encoding cost, the smallest uncompressed file)
  Ascii,     ///< every value as text (format="ascii")
};
const char* to_string(VtuEncoding e);

void write_vtu(const std::filesystem::path& path, const VtuMesh& mesh,
               VtuEncoding encoding = VtuEncoding::Appended);

}  // namespace sbrm
