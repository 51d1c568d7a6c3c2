#include "core/io/tet_mesh_readers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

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

TetMesh read_msh41(const fs::path& path) {
  std::ifstream in(path);
  if (!in) bad(path, 0, "cannot open the file");
  TetMesh m;
  std::map<int, std::string> names3, names2;
  std::map<int, int> vol_phys, surf_phys;  // entity tag -> physical tag
  std::map<long long, Index> node_index;
  std::string line;
  int no = 0;
  auto next = [&]() {
    if (!std::getline(in, line)) bad(path, no, "unexpected end of file");
    ++no;
    return line;
  };
  while (std::getline(in, line)) {
    ++no;
    if (line == "$MeshFormat") {
      std::istringstream ss(next());
      double ver = 0;
      int binary = 0;
      ss >> ver >> binary;
      if (ver < 4.1 || ver >= 5 || binary != 0)
        bad(path, no, fmt::format("expected ASCII MSH 4.1, found version {} binary {}", ver, binary));
    } else if (line == "$PhysicalNames") {
      const int n = std::stoi(next());
      for (int i = 0; i < n; ++i) {
        std::istringstream ss(next());
        int dim = 0, tag = 0;
        std::string name;
        ss >> dim >> tag;
        std::getline(ss, name);
        name.erase(0, name.find('"') + 1);
        name.erase(name.rfind('"'));
        (dim == 3 ? names3 : names2)[tag] = name;
      }
    } else if (line == "$Entities") {
      std::istringstream hs(next());
      size_t np = 0, nc = 0, ns = 0, nv = 0;
      hs >> np >> nc >> ns >> nv;
      for (size_t i = 0; i < np + nc; ++i) next();
      for (size_t i = 0; i < ns + nv; ++i) {
        std::istringstream ss(next());
        int tag = 0;
        double bb[6];
        size_t nphys = 0;
        ss >> tag;
        for (double& x : bb) ss >> x;
        ss >> nphys;
        int phys = 0;
        if (nphys > 0) ss >> phys;
        (i < ns ? surf_phys : vol_phys)[tag] = phys;
      }
    } else if (line == "$Nodes") {
      std::istringstream hs(next());
      size_t blocks = 0, total = 0;
      hs >> blocks >> total;
      m.points.reserve(total);
      for (size_t b = 0; b < blocks; ++b) {
        std::istringstream bs(next());
        int dim = 0, tag = 0, param = 0;
        size_t n = 0;
        bs >> dim >> tag >> param >> n;
        std::vector<long long> tags(n);
        for (auto& t : tags) t = std::stoll(next());
        for (size_t i = 0; i < n; ++i) {
          std::istringstream ps(next());
          Vec3 p;
          ps >> p.x >> p.y >> p.z;
          if (!ps) bad(path, no, "expected a node's x y z");
          node_index[tags[i]] = static_cast<Index>(m.points.size());
          m.points.push_back(p);
        }
      }
    } else if (line == "$Elements") {
      std::istringstream hs(next());
      size_t blocks = 0;
      hs >> blocks;
      for (size_t b = 0; b < blocks; ++b) {
        std::istringstream bs(next());
        int dim = 0, tag = 0, type = 0;
        size_t n = 0;
        bs >> dim >> tag >> type >> n;
        const int nn = type == 4 ? 4 : type == 2 ? 3 : -1;
        for (size_t i = 0; i < n; ++i) {
          std::istringstream es(next());
          long long id = 0, v[4] = {0, 0, 0, 0};
          es >> id;
          if (nn < 0) continue;
          std::array<Index, 4> idx{};
          for (int k = 0; k < nn; ++k) {
            es >> v[k];
            auto it = node_index.find(v[k]);
            if (it == node_index.end())
              bad(path, no, fmt::format("element {} names node {}, which is not defined", id, v[k]));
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
  if (m.tets.empty()) bad(path, no, "no tetrahedra (element type 4) found");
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

template <class T>
std::vector<T> decode(const fs::path& f, const std::string& tag, const std::string& body) {
  std::vector<T> v;
  if (attr(tag, "format") == "ascii") {
    std::istringstream ss(body);
    for (double x; ss >> x;) v.push_back(static_cast<T>(x));
    return v;
  }
  const auto bytes = unbase64(body);
  if (bytes.size() < 8) bad(f, 0, "a binary DataArray without its length header");
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  if (n + 8 > bytes.size()) bad(f, 0, "a binary DataArray shorter than its header says");
  v.resize(n / sizeof(T));
  std::memcpy(v.data(), bytes.data() + 8, v.size() * sizeof(T));
  return v;
}

}  // namespace

TetMesh read_mesh_vtu(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, 0, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  if (xml.find("<VTKFile") == std::string::npos || xml.find("UnstructuredGrid") == std::string::npos)
    bad(path, 1, "not a VTK XML UnstructuredGrid file");
  if (xml.find("header_type=\"UInt64\"") == std::string::npos &&
      xml.find("format=\"binary\"") != std::string::npos)
    bad(path, 1, "binary VTU files are read with header_type UInt64 only (the format sbrm writes)");
  std::map<std::string, std::pair<std::string, std::string>> arrays;  // name -> (tag, body)
  for (size_t pos = 0; (pos = xml.find("<DataArray", pos)) != std::string::npos;) {
    const size_t close = xml.find('>', pos);
    const std::string tag = xml.substr(pos, close - pos);
    const size_t end = xml.find("</DataArray>", close);
    if (end == std::string::npos) bad(path, 0, "unterminated DataArray");
    arrays[attr(tag, "Name")] = {tag, xml.substr(close + 1, end - close - 1)};
    pos = end;
  }
  auto get = [&](const char* name) -> const std::pair<std::string, std::string>& {
    auto it = arrays.find(name);
    if (it == arrays.end()) bad(path, 0, fmt::format("no DataArray named '{}'", name));
    return it->second;
  };
  TetMesh m;
  const auto& [pt, pb] = get("Points");
  const auto pts = decode<double>(path, pt, pb);
  for (size_t i = 0; i + 2 < pts.size(); i += 3) m.points.push_back({pts[i], pts[i + 1], pts[i + 2]});
  const auto& [ct, cb] = get("connectivity");
  const auto& [ot, ob] = get("offsets");
  const auto& [tt, tb] = get("types");
  const auto conn = decode<std::int64_t>(path, ct, cb);
  const auto offs = decode<std::int64_t>(path, ot, ob);
  const auto types = decode<std::uint8_t>(path, tt, tb);
  std::vector<std::int32_t> region;
  if (arrays.count("region"))
    region = decode<std::int32_t>(path, arrays["region"].first, arrays["region"].second);
  std::int64_t start = 0;
  for (size_t c = 0; c < offs.size() && c < types.size(); ++c) {
    if (types[c] == 10) {
      if (offs[c] - start != 4) bad(path, 0, fmt::format("tetra cell {} has {} nodes", c, offs[c] - start));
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
    const auto w = decode<std::int32_t>(path, arrays["well_id"].first, arrays["well_id"].second);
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
  if (ext == ".vtu") return read_mesh_vtu(path);
  if (ext == ".msh") return read_msh41(path);
  if (ext == ".node" || ext == ".ele" || ext == ".face" || fs::exists(path.string() + ".ele"))
    return read_tetgen_mesh(path);
  throw InvalidInput(
      {{{path.string(), 0, 0}, "", "unknown mesh format; expected .vtu, .msh (4.1) or TetGen .node/.ele"}});
}

}  // namespace sbrm
