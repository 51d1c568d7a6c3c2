#include "core/io/tet_mesh_readers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/io/yaml_reader.hpp"

namespace sbrm {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const fs::path& f, int line, const std::string& what) {
  throw InvalidInput({{{f.string(), line, 0}, "", what}});
}

// Lines of a text file without comments (#...) and blank lines, with their line numbers.
std::vector<std::pair<int, std::vector<std::string>>> data_lines(const fs::path& f) {
  std::ifstream in(f);
  if (!in) bad(f, 0, "cannot open the file");
  std::vector<std::pair<int, std::vector<std::string>>> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (!tok.empty()) out.emplace_back(no, std::move(tok));
  }
  return out;
}

double num(const fs::path& f, int line, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v))
    bad(f, line, fmt::format("'{}' is not a finite number", s));
  return v;
}
long long integer(const fs::path& f, int line, const std::string& s) {
  const double v = num(f, line, s);
  if (v != std::floor(v)) bad(f, line, fmt::format("'{}' is not a whole number", s));
  return static_cast<long long>(v);
}

void orient(TetMesh& m) {
  for (auto& t : m.tets)
    if (tet_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
}

void name_defaults(TetMesh& m) {
  int nr = 0, ns = 0;
  for (int r : m.tet_region) nr = std::max(nr, r + 1);
  for (int s : m.face_surface) ns = std::max(ns, s + 1);
  while (static_cast<int>(m.region_names.size()) < nr)
    m.region_names.push_back(fmt::format("region{}", m.region_names.size()));
  while (static_cast<int>(m.surface_names.size()) < ns)
    m.surface_names.push_back(fmt::format("surface{}", m.surface_names.size()));
  if (m.point_well.empty()) m.point_well.assign(m.points.size(), kNone);
}

}  // namespace

TetMesh read_tetgen_mesh(const fs::path& base_in) {
  fs::path base = base_in;
  if (base.extension() == ".node" || base.extension() == ".ele" || base.extension() == ".face")
    base.replace_extension();
  TetMesh m;
  const fs::path fn = base.string() + ".node", fe = base.string() + ".ele", ff = base.string() + ".face";
  const auto nodes = data_lines(fn);
  if (nodes.empty()) bad(fn, 0, "the file is empty; expected '<points> 3 <attributes> <markers>'");
  const auto& h = nodes[0].second;
  if (h.size() < 2 || integer(fn, nodes[0].first, h[1]) != 3)
    bad(fn, nodes[0].first, "expected a 3D node file ('<points> 3 ...')");
  const long long np = integer(fn, nodes[0].first, h[0]);
  const long long nattr = h.size() > 2 ? integer(fn, nodes[0].first, h[2]) : 0;
  const long long nmark = h.size() > 3 ? integer(fn, nodes[0].first, h[3]) : 0;
  if (static_cast<long long>(nodes.size()) - 1 < np)
    bad(fn, nodes.back().first, fmt::format("{} points announced, {} found", np, nodes.size() - 1));
  const long long first = np > 0 ? integer(fn, nodes[1].first, nodes[1].second[0]) : 0;
  m.points.resize(np);
  m.point_well.assign(np, kNone);
  for (long long i = 0; i < np; ++i) {
    const auto& [line, t] = nodes[i + 1];
    if (static_cast<long long>(t.size()) < 4 + nattr + nmark)
      bad(fn, line, fmt::format("expected {} values", 4 + nattr + nmark));
    if (integer(fn, line, t[0]) != first + i)
      bad(fn, line, fmt::format("expected point number {}", first + i));
    m.points[i] = {num(fn, line, t[1]), num(fn, line, t[2]), num(fn, line, t[3])};
    if (nmark > 0) {
      const long long w = integer(fn, line, t[4 + nattr]);
      m.point_well[i] = w > 0 ? static_cast<int>(w - 1) : kNone;
    }
  }
  auto index = [&](const fs::path& f, int line, const std::string& s) {
    const long long v = integer(f, line, s) - first;
    if (v < 0 || v >= np) bad(f, line, fmt::format("point {} is not in {}", s, fn.filename().string()));
    return static_cast<Index>(v);
  };
  const auto ele = data_lines(fe);
  if (ele.empty()) bad(fe, 0, "the file is empty; expected '<tets> 4 <attributes>'");
  const long long nt = integer(fe, ele[0].first, ele[0].second[0]);
  if (ele[0].second.size() > 1 && integer(fe, ele[0].first, ele[0].second[1]) != 4)
    bad(fe, ele[0].first, "expected 4-node tets");
  const long long tattr = ele[0].second.size() > 2 ? integer(fe, ele[0].first, ele[0].second[2]) : 0;
  if (static_cast<long long>(ele.size()) - 1 < nt)
    bad(fe, ele.back().first, fmt::format("{} tets announced, {} found", nt, ele.size() - 1));
  for (long long t = 0; t < nt; ++t) {
    const auto& [line, v] = ele[t + 1];
    if (static_cast<long long>(v.size()) < 5 + tattr)
      bad(fe, line, fmt::format("expected {} values", 5 + tattr));
    m.tets.push_back(
        {index(fe, line, v[1]), index(fe, line, v[2]), index(fe, line, v[3]), index(fe, line, v[4])});
    const long long a = tattr > 0 ? std::llround(num(fe, line, v[5])) : 1;
    m.tet_region.push_back(static_cast<int>(std::max<long long>(a, 1) - 1));
  }
  if (fs::exists(ff)) {
    const auto fa = data_lines(ff);
    if (!fa.empty()) {
      const long long nf = integer(ff, fa[0].first, fa[0].second[0]);
      const bool marked = fa[0].second.size() > 1 && integer(ff, fa[0].first, fa[0].second[1]) > 0;
      for (long long f = 0; f < nf && f + 1 < static_cast<long long>(fa.size()); ++f) {
        const auto& [line, v] = fa[f + 1];
        if (v.size() < 4) bad(ff, line, "expected 'i a b c [marker]'");
        const int mk = marked && v.size() > 4 ? static_cast<int>(integer(ff, line, v[4])) : 1;
        if (mk < 1) continue;
        m.faces.push_back({index(ff, line, v[1]), index(ff, line, v[2]), index(ff, line, v[3])});
        m.face_surface.push_back(mk - 1);
      }
    }
  }
  orient(m);
  name_defaults(m);
  return m;
}

namespace {

// The bytes of a .msh file: text lines (the headers, the ASCII sections) and, in a binary file,
// values read raw (MSH 4.1 binary: sizes as size_t of the header's data size, tags int).
class MshCursor {
 public:
  MshCursor(const fs::path& path, std::string bytes) : path_(path), s_(std::move(bytes)) {}
  bool eof() const { return pos_ >= s_.size(); }
  int line_no() const { return line_; }
  std::string line() {
    if (eof()) bad(path_, line_, "unexpected end of file");
    const size_t e = std::min(s_.find('\n', pos_), s_.size());
    std::string l = s_.substr(pos_, e - pos_);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    pos_ = e + 1;
    ++line_;
    return l;
  }
  template <class T>
  T raw() {
    if (s_.size() - std::min(pos_, s_.size()) < sizeof(T))
      bad(path_, line_, "unexpected end of the binary data");
    T v;
    std::memcpy(&v, s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  // A count in a binary file: at most the bytes left, so a corrupt one fails here, not in an allocation.
  size_t count(size_t bytes_each) {
    const auto n = raw<std::uint64_t>();
    if (n > (s_.size() - std::min(pos_, s_.size())) / std::max<size_t>(bytes_each, 1))
      bad(path_, line_, fmt::format("a count of {} beyond the end of the file", n));
    return static_cast<size_t>(n);
  }

 private:
  const fs::path& path_;
  std::string s_;
  size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace

TetMesh read_msh41(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, 0, "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  MshCursor c(path, buf.str());
  TetMesh m;
  std::map<int, std::string> names3, names2;
  std::map<int, int> vol_phys, surf_phys;  // entity tag -> physical tag
  std::map<long long, Index> node_index;
  bool binary = false;
  auto need = [&](std::istream& ss, const char* what) {
    if (!ss) bad(path, c.line_no(), fmt::format("expected {}", what));
  };
  while (!c.eof()) {
    const std::string line = c.line();
    if (line == "$MeshFormat") {
      std::istringstream ss(c.line());
      double ver = 0;
      int bin = 0, data_size = 0;
      ss >> ver >> bin >> data_size;
      if (ver < 4.1 || ver >= 5 || (bin != 0 && bin != 1))
        bad(path, c.line_no(), fmt::format("expected MSH 4.1, found version {} binary {}", ver, bin));
      binary = bin == 1;
      if (binary) {
        if (data_size != 8)
          bad(path, c.line_no(), fmt::format("binary MSH with data size {}: expected 8", data_size));
        if (c.raw<int>() != 1) bad(path, c.line_no(), "binary MSH in the other byte order");
        c.line();  // the newline after the binary 1
      }
    } else if (line == "$PhysicalNames") {
      const int n = std::stoi(c.line());
      for (int i = 0; i < n; ++i) {
        std::istringstream ss(c.line());
        int dim = 0, tag = 0;
        std::string name;
        ss >> dim >> tag;
        std::getline(ss, name);
        name.erase(0, name.find('"') + 1);
        name.erase(name.rfind('"'));
        (dim == 3 ? names3 : names2)[tag] = name;
      }
    } else if (line == "$Entities") {
      size_t num[4] = {0, 0, 0, 0};
      if (binary) {
        for (size_t& n : num) n = c.count(4);
      } else {
        std::istringstream hs(c.line());
        hs >> num[0] >> num[1] >> num[2] >> num[3];
        need(hs, "the entity counts");
      }
      for (int d = 0; d < 4; ++d)
        for (size_t i = 0; i < num[d]; ++i) {
          int tag = 0, phys = 0;
          if (binary) {
            tag = c.raw<int>();
            for (int k = 0; k < (d == 0 ? 3 : 6); ++k) c.raw<double>();
            const size_t nphys = c.count(4);
            for (size_t k = 0; k < nphys; ++k) {
              const int p = c.raw<int>();
              if (k == 0) phys = p;
            }
            if (d > 0)
              for (size_t k = 0, nb = c.count(4); k < nb; ++k) c.raw<int>();
          } else {
            std::istringstream ss(c.line());
            double bb[6];
            size_t nphys = 0;
            ss >> tag;
            for (int k = 0; k < (d == 0 ? 3 : 6); ++k) ss >> bb[k];
            ss >> nphys;
            if (nphys > 0) ss >> phys;
          }
          if (d == 2) surf_phys[tag] = phys;
          if (d == 3) vol_phys[tag] = phys;
        }
    } else if (line == "$Nodes") {
      size_t blocks = 0, total = 0;
      if (binary) {
        blocks = c.count(20);
        total = c.count(32);
        c.raw<std::uint64_t>();
        c.raw<std::uint64_t>();
      } else {
        std::istringstream hs(c.line());
        hs >> blocks >> total;
        need(hs, "the node counts");
      }
      m.points.reserve(total);
      for (size_t b = 0; b < blocks; ++b) {
        int dim = 0, tag = 0, param = 0;
        size_t n = 0;
        if (binary) {
          dim = c.raw<int>();
          tag = c.raw<int>();
          param = c.raw<int>();
          n = c.count(32);
        } else {
          std::istringstream bs(c.line());
          bs >> dim >> tag >> param >> n;
          need(bs, "a node block's header");
        }
        if (param != 0) bad(path, c.line_no(), "parametric nodes are not read");
        std::vector<long long> tags(n);
        for (auto& t : tags)
          t = binary ? static_cast<long long>(c.raw<std::uint64_t>()) : std::stoll(c.line());
        for (size_t i = 0; i < n; ++i) {
          Vec3 p;
          if (binary) {
            p.x = c.raw<double>();
            p.y = c.raw<double>();
            p.z = c.raw<double>();
          } else {
            std::istringstream ps(c.line());
            ps >> p.x >> p.y >> p.z;
            if (!ps) bad(path, c.line_no(), "expected a node's x y z");
          }
          node_index[tags[i]] = static_cast<Index>(m.points.size());
          m.points.push_back(p);
        }
      }
    } else if (line == "$Elements") {
      size_t blocks = 0;
      if (binary) {
        blocks = c.count(20);
        for (int k = 0; k < 3; ++k) c.raw<std::uint64_t>();
      } else {
        std::istringstream hs(c.line());
        hs >> blocks;
        need(hs, "the element counts");
      }
      for (size_t b = 0; b < blocks; ++b) {
        int dim = 0, tag = 0, type = 0;
        size_t n = 0;
        if (binary) {
          dim = c.raw<int>();
          tag = c.raw<int>();
          type = c.raw<int>();
          n = c.count(16);
        } else {
          std::istringstream bs(c.line());
          bs >> dim >> tag >> type >> n;
          need(bs, "an element block's header");
        }
        // Nodes per element of the types read (2: triangle, 4: tet); binary needs every type's count.
        static const std::map<int, int> nodes_of_type = {{1, 2}, {2, 3}, {3, 4}, {4, 4},
                                                         {5, 8}, {6, 6}, {7, 5}, {15, 1}};
        const int nn = type == 4 ? 4 : type == 2 ? 3 : -1;
        const auto known = nodes_of_type.find(type);
        if (binary && known == nodes_of_type.end())
          bad(path, c.line_no(), fmt::format("binary element type {} is not read", type));
        for (size_t i = 0; i < n; ++i) {
          long long id = 0, v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
          if (binary) {
            id = static_cast<long long>(c.raw<std::uint64_t>());
            for (int k = 0; k < known->second; ++k) v[k] = static_cast<long long>(c.raw<std::uint64_t>());
          } else {
            std::istringstream es(c.line());
            es >> id;
            for (int k = 0; k < std::max(nn, 0); ++k) es >> v[k];
          }
          if (nn < 0) continue;
          std::array<Index, 4> idx{};
          for (int k = 0; k < nn; ++k) {
            auto it = node_index.find(v[k]);
            if (it == node_index.end())
              bad(path, c.line_no(), fmt::format("element {} names node {}, which is not defined", id, v[k]));
            idx[k] = it->second;
          }
          if (nn == 4) {
            m.tets.push_back(idx);
            const int phys = vol_phys.count(tag) ? vol_phys[tag] : tag;
            m.tet_region.push_back(std::max(phys, 1) - 1);
          } else {
            m.faces.push_back({idx[0], idx[1], idx[2]});
            const int phys = surf_phys.count(tag) ? surf_phys[tag] : tag;
            m.face_surface.push_back(std::max(phys, 1) - 1);
          }
        }
      }
    }
  }
  if (m.tets.empty()) bad(path, c.line_no(), "no tetrahedra (element type 4) found");
  int nr = 0, ns = 0;
  for (int r : m.tet_region) nr = std::max(nr, r + 1);
  for (int s : m.face_surface) ns = std::max(ns, s + 1);
  for (int r = 0; r < nr; ++r)
    m.region_names.push_back(names3.count(r + 1) ? names3[r + 1] : fmt::format("region{}", r));
  for (int s = 0; s < ns; ++s)
    m.surface_names.push_back(names2.count(s + 1) ? names2[s + 1] : fmt::format("surface{}", s));
  orient(m);
  name_defaults(m);
  return m;
}

namespace {

std::string attr(const std::string& tag, const char* name) {
  const std::string key = std::string(" ") + name + "=\"";
  const auto a = tag.find(key);
  if (a == std::string::npos) return {};
  const auto b = tag.find('"', a + key.size());
  return tag.substr(a + key.size(), b - a - key.size());
}

std::vector<unsigned char> unbase64(const std::string& s) {
  static int dec[256];
  static bool init = false;
  if (!init) {
    std::fill(std::begin(dec), std::end(dec), -1);
    const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) dec[static_cast<unsigned char>(t[i])] = i;
    init = true;
  }
  std::vector<unsigned char> out;
  unsigned buf = 0;
  int bits = 0;
  for (unsigned char c : s) {
    if (dec[c] < 0) continue;
    buf = (buf << 6) | dec[c];
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buf >> bits) & 0xff));
    }
  }
  return out;
}

// The raw bytes of a binary array as values of type T, converted from the array's own type.
template <class T>
std::vector<T> convert(const fs::path& f, const std::string& type, const unsigned char* p, size_t bytes) {
  auto as = [&](auto zero) {
    using U = decltype(zero);
    std::vector<T> v(bytes / sizeof(U));
    for (size_t i = 0; i < v.size(); ++i) {
      U u;
      std::memcpy(&u, p + i * sizeof(U), sizeof(U));
      v[i] = static_cast<T>(u);
    }
    return v;
  };
  if (type == "Float64") return as(double{});
  if (type == "Float32") return as(float{});
  if (type == "Int64") return as(std::int64_t{});
  if (type == "UInt64") return as(std::uint64_t{});
  if (type == "Int32") return as(std::int32_t{});
  if (type == "UInt32") return as(std::uint32_t{});
  if (type == "Int8") return as(std::int8_t{});
  if (type == "UInt8") return as(std::uint8_t{});
  bad(f, 0,
      fmt::format("DataArray type '{}' is not read (expected Float64, Int64, Int32, UInt8, ...)", type));
}

// One DataArray: its start tag, and its inline text (ASCII or base64); appended arrays have none.
struct ArrayTag {
  std::string tag, body;
};

template <class T>
std::vector<T> decode(const fs::path& f, const ArrayTag& a, const std::string& xml, size_t appended) {
  const std::string format = attr(a.tag, "format"), type = attr(a.tag, "type");
  if (format == "ascii") {
    std::vector<T> v;
    std::istringstream ss(a.body);
    for (double x; ss >> x;) v.push_back(static_cast<T>(x));
    return v;
  }
  if (format == "appended") {
    if (appended == std::string::npos)
      bad(f, 0, "an appended DataArray without <AppendedData encoding=\"raw\">");
    const std::string off = attr(a.tag, "offset");
    char* end = nullptr;
    const unsigned long long o = std::strtoull(off.c_str(), &end, 10);
    if (off.empty() || *end != '\0') bad(f, 0, fmt::format("DataArray offset '{}' is not a number", off));
    const size_t at = appended + o;
    if (at + 8 < at || at + 8 > xml.size())
      bad(f, 0, "a DataArray offset beyond the end of the appended data");
    std::uint64_t n = 0;
    std::memcpy(&n, xml.data() + at, 8);
    if (n > xml.size() - at - 8) bad(f, 0, "an appended DataArray longer than the file");
    return convert<T>(f, type, reinterpret_cast<const unsigned char*>(xml.data()) + at + 8, n);
  }
  const auto bytes = unbase64(a.body);
  if (bytes.size() < 8) bad(f, 0, "a binary DataArray without its length header");
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  if (n + 8 > bytes.size()) bad(f, 0, "a binary DataArray shorter than its header says");
  return convert<T>(f, type, bytes.data() + 8, n);
}

}  // namespace

TetMesh read_mesh_vtu(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, 0, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  // The XML ends where raw appended data begins (after its '_'): nothing in the data is markup.
  const size_t data_tag = xml.find("<AppendedData");
  size_t appended = std::string::npos;
  if (data_tag != std::string::npos) {
    const size_t close = xml.find('>', data_tag);
    if (close == std::string::npos || attr(xml.substr(data_tag, close - data_tag), "encoding") != "raw")
      bad(path, 0, "appended data is read in the raw encoding only (the one sbrm writes)");
    if (xml.find("compressor=") < data_tag) bad(path, 1, "compressed VTU files are not read");
    appended = xml.find('_', close);
    if (appended == std::string::npos) bad(path, 0, "<AppendedData> without its '_' marker");
    ++appended;
  }
  const size_t xml_end = data_tag == std::string::npos ? xml.size() : data_tag;
  if (xml.find("<VTKFile") >= xml_end || xml.find("UnstructuredGrid") >= xml_end)
    bad(path, 1, "not a VTK XML UnstructuredGrid file");
  const std::string_view head(xml.data(), xml_end);
  if (head.find("header_type=\"UInt64\"") == std::string::npos &&
      (head.find("format=\"binary\"") != std::string::npos || appended != std::string::npos))
    bad(path, 1, "binary VTU files are read with header_type UInt64 only (the format sbrm writes)");
  std::map<std::string, ArrayTag> arrays;  // by name
  for (size_t pos = 0; (pos = head.find("<DataArray", pos)) != std::string::npos;) {
    const size_t close = head.find('>', pos);
    if (close == std::string::npos) bad(path, 0, "unterminated DataArray");
    const std::string tag(head.substr(pos, close - pos));
    if (head[close - 1] == '/') {  // self-closing: appended
      arrays[attr(tag, "Name")] = {tag, {}};
      pos = close;
      continue;
    }
    const size_t end = head.find("</DataArray>", close);
    if (end == std::string::npos) bad(path, 0, "unterminated DataArray");
    arrays[attr(tag, "Name")] = {tag, std::string(head.substr(close + 1, end - close - 1))};
    pos = end;
  }
  auto get = [&](const char* name) -> const ArrayTag& {
    auto it = arrays.find(name);
    if (it == arrays.end()) bad(path, 0, fmt::format("no DataArray named '{}'", name));
    return it->second;
  };
  TetMesh m;
  const auto pts = decode<double>(path, get("Points"), xml, appended);
  for (size_t i = 0; i + 2 < pts.size(); i += 3) m.points.push_back({pts[i], pts[i + 1], pts[i + 2]});
  const auto conn = decode<std::int64_t>(path, get("connectivity"), xml, appended);
  const auto offs = decode<std::int64_t>(path, get("offsets"), xml, appended);
  const auto types = decode<std::uint8_t>(path, get("types"), xml, appended);
  std::vector<std::int32_t> region;
  if (arrays.count("region")) region = decode<std::int32_t>(path, arrays["region"], xml, appended);
  std::int64_t start = 0;
  for (size_t c = 0; c < offs.size() && c < types.size(); ++c) {
    if (types[c] == 10) {
      if (offs[c] - start != 4) bad(path, 0, fmt::format("tetra cell {} has {} nodes", c, offs[c] - start));
      if (start < 0 || offs[c] > static_cast<std::int64_t>(conn.size()))
        bad(path, 0, fmt::format("cell {} lies beyond the connectivity", c));
      std::array<Index, 4> t{};
      for (int k = 0; k < 4; ++k) {
        const auto v = conn[start + k];
        if (v < 0 || v >= static_cast<std::int64_t>(m.points.size()))
          bad(path, 0, fmt::format("cell {} names point {}", c, v));
        t[k] = static_cast<Index>(v);
      }
      m.tets.push_back(t);
      m.tet_region.push_back(c < region.size() ? region[c] : 0);
    }
    start = offs[c];
  }
  if (m.tets.empty()) bad(path, 0, "no tetra cells (VTK type 10)");
  if (arrays.count("well_id")) {
    const auto w = decode<std::int32_t>(path, arrays["well_id"], xml, appended);
    m.point_well.assign(m.points.size(), kNone);
    for (size_t i = 0; i < w.size() && i < m.points.size(); ++i)
      m.point_well[i] = w[i] > 0 ? w[i] - 1 : kNone;
  }
  orient(m);
  name_defaults(m);
  return m;
}

TetMesh read_tet_mesh(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".vtu" || ext == ".msh") check_input_file(path.string(), "mesh file", kMaxInputBytes * 8);
  if (ext == ".vtu") return read_mesh_vtu(path);
  if (ext == ".msh") return read_msh41(path);
  if (ext == ".node" || ext == ".ele" || ext == ".face" || fs::exists(path.string() + ".ele"))
    return read_tetgen_mesh(path);
  throw InvalidInput(
      {{{path.string(), 0, 0}, "", "unknown mesh format; expected .vtu, .msh (4.1) or TetGen .node/.ele"}});
}

}  // namespace sbrm
