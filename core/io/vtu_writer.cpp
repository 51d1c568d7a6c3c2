#include "core/io/vtu_writer.hpp"

#include <cstring>
#include <fstream>

#include "core/error.hpp"

namespace sbrm {

void VtuMesh::add_cell(VtkCellType type, std::initializer_list<std::int64_t> nodes) {
  connectivity.insert(connectivity.end(), nodes.begin(), nodes.end());
  offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  types.push_back(type);
}

VtuField int_field(std::string name, std::vector<std::int32_t> values) {
  VtuField f;
  f.name = std::move(name);
  f.i32 = std::move(values);
  f.is_int = true;
  return f;
}

VtuField real_field(std::string name, std::vector<double> values, int components) {
  VtuField f;
  f.name = std::move(name);
  f.f64 = std::move(values);
  f.components = components;
  return f;
}

namespace {

void base64(std::ostream& os, const unsigned char* data, size_t n) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out((n + 2) / 3 * 4, '=');
  char* o = out.data();
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    *o++ = tbl[(v >> 18) & 63];
    *o++ = tbl[(v >> 12) & 63];
    *o++ = tbl[(v >> 6) & 63];
    *o++ = tbl[v & 63];
  }
  if (i < n) {
    unsigned v = data[i] << 16;
    if (i + 1 < n) v |= data[i + 1] << 8;
    *o++ = tbl[(v >> 18) & 63];
    *o++ = tbl[(v >> 12) & 63];
    if (i + 1 < n) *o++ = tbl[(v >> 6) & 63];
  }
  os.write(out.data(), static_cast<std::streamsize>(out.size()));
}

// One binary DataArray: an 8-byte length header and the raw bytes, base64 encoded together.
template <class T>
void data_array(std::ostream& os, const char* type, const std::string& name, int comps, const T* v,
                size_t n) {
  os << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\"";
  if (comps > 1) os << " NumberOfComponents=\"" << comps << "\"";
  os << " format=\"binary\">\n          ";
  const std::uint64_t bytes = n * sizeof(T);
  std::vector<unsigned char> buf(sizeof(bytes) + bytes);
  std::memcpy(buf.data(), &bytes, sizeof(bytes));
  if (bytes) std::memcpy(buf.data() + sizeof(bytes), v, bytes);
  base64(os, buf.data(), buf.size());
  os << "\n        </DataArray>\n";
}

void fields(std::ostream& os, const std::vector<VtuField>& fs) {
  for (const auto& f : fs) {
    if (f.is_int)
      data_array(os, "Int32", f.name, f.components, f.i32.data(), f.i32.size());
    else
      data_array(os, "Float64", f.name, f.components, f.f64.data(), f.f64.size());
  }
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const VtuMesh& m) {
  SBRM_CHECK(m.offsets.size() == m.types.size(), "vtu: offsets and types differ in size");
  auto check_fields = [&](const std::vector<VtuField>& fs, size_t n, const char* where) {
    for (const auto& f : fs) {
      const size_t len = f.is_int ? f.i32.size() : f.f64.size();
      SBRM_CHECK(len == n * f.components, "vtu: " << where << " field '" << f.name << "' has " << len
                                                  << " values, expected " << n * f.components);
    }
  };
  check_fields(m.point_fields, m.points.size(), "point");
  check_fields(m.cell_fields, m.types.size(), "cell");
  std::ofstream os(path, std::ios::binary);
  if (!os) throw Error("cannot write '" + path.string() + "'");
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n"
     << "  <UnstructuredGrid>\n"
     << "    <Piece NumberOfPoints=\"" << m.points.size() << "\" NumberOfCells=\"" << m.types.size()
     << "\">\n";
  os << "      <PointData>\n";
  fields(os, m.point_fields);
  os << "      </PointData>\n      <CellData>\n";
  fields(os, m.cell_fields);
  os << "      </CellData>\n      <Points>\n";
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  data_array(os, "Float64", "Points", 3, reinterpret_cast<const double*>(m.points.data()),
             3 * m.points.size());
  os << "      </Points>\n      <Cells>\n";
  data_array(os, "Int64", "connectivity", 1, m.connectivity.data(), m.connectivity.size());
  data_array(os, "Int64", "offsets", 1, m.offsets.data(), m.offsets.size());
  data_array(os, "UInt8", "types", 1, m.types.data(), m.types.size());
  os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  os.close();
  if (!os) throw Error("writing '" + path.string() + "' failed (disk full?)");
}

}  // namespace sbrm
