#include "core/io/vtu_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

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

const char* to_string(VtuEncoding e) { return e == VtuEncoding::Ascii ? "ascii" : "appended raw"; }

namespace {

// One data array: its XML attributes and its values (raw bytes, written after the XML in the
// appended encoding, as text in the ASCII one).
struct Array {
  const char* type;
  std::string name;
  int components;
  const void* data;
  size_t count;  // values
  size_t size;   // bytes per value
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

class Writer {
 public:
  Writer(const std::filesystem::path& path, VtuEncoding enc) : path_(path), enc_(enc) {
    f_.reset(std::fopen(path.c_str(), "wb"));
    if (!f_) throw OutputError("cannot write '" + path.string() + "'");
    std::setvbuf(f_.get(), nullptr, _IOFBF, 1 << 20);
  }
  void text(std::string_view s) { bytes(s.data(), s.size()); }
  void bytes(const void* p, size_t n) {
    if (n && std::fwrite(p, 1, n, f_.get()) != n) fail();
  }
  // The DataArray element: self-closing with its offset (appended), or with the values (ASCII).
  void array(const Array& a) {
    text(fmt::format("        <DataArray type=\"{}\" Name=\"{}\"", a.type, a.name));
    if (a.components > 1) text(fmt::format(" NumberOfComponents=\"{}\"", a.components));
    if (enc_ == VtuEncoding::Appended) {
      text(fmt::format(" format=\"appended\" offset=\"{}\"/>\n", offset_));
      offset_ += sizeof(std::uint64_t) + a.count * a.size;
      appended_.push_back(a);
      return;
    }
    text(" format=\"ascii\">\n");
    fmt::memory_buffer buf;
    for (size_t i = 0; i < a.count; ++i) {
      const char* p = static_cast<const char*>(a.data) + i * a.size;
      if (a.type[0] == 'F')
        fmt::format_to(std::back_inserter(buf), "{}", *reinterpret_cast<const double*>(p));
      else if (a.size == 8)
        fmt::format_to(std::back_inserter(buf), "{}", *reinterpret_cast<const std::int64_t*>(p));
      else if (a.size == 4)
        fmt::format_to(std::back_inserter(buf), "{}", *reinterpret_cast<const std::int32_t*>(p));
      else
        fmt::format_to(std::back_inserter(buf), "{}",
                       static_cast<unsigned>(*reinterpret_cast<const std::uint8_t*>(p)));
      buf.push_back(i + 1 == a.count || (i + 1) % 12 == 0 ? '\n' : ' ');
      if (buf.size() > (1 << 20)) {
        bytes(buf.data(), buf.size());
        buf.clear();
      }
    }
    bytes(buf.data(), buf.size());
    text("        </DataArray>\n");
  }
  // After the XML: each array as an 8-byte length and its bytes, in the order of their offsets.
  void finish() {
    if (enc_ == VtuEncoding::Appended) {
      text("  <AppendedData encoding=\"raw\">\n   _");
      for (const Array& a : appended_) {
        const std::uint64_t n = a.count * a.size;
        bytes(&n, sizeof n);
        bytes(a.data, n);
      }
      text("\n  </AppendedData>\n");
    }
    text("</VTKFile>\n");
    std::FILE* f = f_.release();
    if (std::ferror(f) != 0) {
      std::fclose(f);
      fail();
    }
    if (std::fclose(f) != 0) fail();
  }

 private:
  [[noreturn]] void fail() const {
    const int err = errno ? errno : EIO;
    throw OutputError("cannot write '" + path_.string() + "': " + std::strerror(err));
  }
  std::filesystem::path path_;
  VtuEncoding enc_;
  std::unique_ptr<std::FILE, FileCloser> f_;
  std::uint64_t offset_ = 0;
  std::vector<Array> appended_;
};

Array field_array(const VtuField& f) {
  if (f.is_int) return {"Int32", f.name, f.components, f.i32.data(), f.i32.size(), 4};
  return {"Float64", f.name, f.components, f.f64.data(), f.f64.size(), 8};
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const VtuMesh& m, VtuEncoding encoding) {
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
  Writer w(path, encoding);
  w.text(
      fmt::format("<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                  "header_type=\"UInt64\">\n"
                  "  <UnstructuredGrid>\n"
                  "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
                  "      <PointData>\n",
                  m.points.size(), m.types.size()));
  for (const auto& f : m.point_fields) w.array(field_array(f));
  w.text("      </PointData>\n      <CellData>\n");
  for (const auto& f : m.cell_fields) w.array(field_array(f));
  w.text("      </CellData>\n      <Points>\n");
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  w.array({"Float64", "Points", 3, m.points.data(), 3 * m.points.size(), 8});
  w.text("      </Points>\n      <Cells>\n");
  w.array({"Int64", "connectivity", 1, m.connectivity.data(), m.connectivity.size(), 8});
  w.array({"Int64", "offsets", 1, m.offsets.data(), m.offsets.size(), 8});
  w.array({"UInt8", "types", 1, m.types.data(), m.types.size(), 1});
  w.text("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n");
  w.finish();
}

}  // namespace sbrm
