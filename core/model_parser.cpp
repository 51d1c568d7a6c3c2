// Model file reader: YAML (yaml-cpp) or JSON, validated with messages a geologist understands.
// Every problem is collected (not just the first) with file:line:column, the object and what was
// expected; unknown keys get the nearest valid key as a suggestion. This file: the top level, the
// box and the boundary surfaces; the sections are in model_parser_*.cpp (see model_parser.hpp).

#include "core/model_parser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string_view>

#include "core/box_sides.hpp"

namespace sbrm {
namespace detail {

std::string fmt_point(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p.x, p.y, p.z); }

std::string fmt_box(const BBox3& b) {
  return fmt::format("x [{:g}, {:g}], y [{:g}, {:g}], z [{:g}, {:g}]", b.min.x, b.max.x, b.min.y, b.max.y,
                     b.min.z, b.max.z);
}

Model ModelReader::parse(const YAML::Node& root) {
  Model m;
  m.file = file();
  if (!root.IsDefined() || root.IsNull()) {
    error(SourceLocation{file(), 1, 1}, "",
          "the file is empty; expected a model with at least the keys box, curves and patches "
          "(see data/README.md)");
    return m;
  }
  if (!check_map(root, "model", "a model",
                 {"name", "description", "box", "curves", "patches", "intersections", "regions", "wells",
                  "mesh", "simulation"}))
    return m;
  if (root["name"].IsDefined())
    if (auto s = text(root["name"], "model", "name")) m.name = *s;
  if (root["description"].IsDefined() && root["description"].IsScalar())
    m.description = root["description"].Scalar();

  const YAML::Node box =
      need(root, "box", "model", "the box {x: [min, max], y: [min, max], z: [min, max]} in metres");
  if (box.IsDefined() && !box.IsNull()) read_box(box, m);

  if (root["mesh"].IsDefined()) read_mesh(root["mesh"], m.mesh);
  if (root["simulation"].IsDefined()) read_simulation(root["simulation"], m.simulation);

  read_curves(need(root, "curves", "model", "a list of named NURBS curves"), m);
  read_patches(need(root, "patches", "model", "a list of Coons patches, each on four curves"), m);
  read_intersections(root["intersections"], m);
  read_regions(root["regions"], m);
  read_wells(root["wells"], m);
  check_boundary_surfaces(root, m);
  check_root_causes(root, m);
  if (diagnostics().empty()) check_work_bounds(root, m);
  warn_unused_curves(m);
  return m;
}

void ModelReader::read_box(const YAML::Node& n, Model& m) {
  const std::string obj = "box";
  if (!check_map(n, obj, "the box", {"x", "y", "z"})) return;
  static const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const YAML::Node c = need(n, axes[k], obj, fmt::format("the {} range [min, max] in metres", axes[k]));
    if (!c.IsDefined() || c.IsNull()) continue;
    if (auto r = range(c, obj, fmt::format("{} range", axes[k]))) {
      if (std::abs((*r)[0]) > kMaxCoordinate || std::abs((*r)[1]) > kMaxCoordinate) {
        error(c, obj,
              fmt::format("{} range [{:g}, {:g}] m reaches beyond +-{:g} m; coordinates are metres and a "
                          "reservoir model spans kilometres (at this size the tolerance and the exact "
                          "checks lose their meaning): shift the model to local coordinates",
                          axes[k], (*r)[0], (*r)[1], kMaxCoordinate));
        continue;
      }
      m.box.min[k] = (*r)[0];
      m.box.max[k] = (*r)[1];
      box_axes_ok_[k] = true;
    }
  }
}

// A curve that no patch uses is accepted, but named: it is often a patch left out by mistake.
void ModelReader::warn_unused_curves(Model& m) {
  std::vector<bool> used(m.curves.size(), false);
  for (const auto& p : m.patches)
    for (Index c : p.curves) used[c] = true;
  for (size_t c = 0; c < m.curves.size(); ++c)
    if (!used[c])
      m.warnings.push_back({m.curves[c].where, fmt::format("curve '{}'", m.curves[c].name),
                            "no patch uses this curve; it is not part of the model (remove it, or add "
                            "the patch that uses it)"});
}

// Boundary surfaces named by the simulation options must exist: a side of the box or a patch.
void ModelReader::check_boundary_surfaces(const YAML::Node& root, const Model& m) {
  const std::vector<std::string> sides(kSideNames.begin(), kSideNames.end());
  std::vector<std::string> surfaces = sides;
  for (const auto& p : m.patches) surfaces.push_back(p.name);
  for (const char* key : {"inflow", "outlet"}) {
    const YAML::Node b = root["simulation"].IsDefined() ? root["simulation"][key] : YAML::Node();
    const std::string& name =
        std::string(key) == "inflow" ? m.simulation.inflow_surface : m.simulation.outlet_surface;
    if (name.empty() || side_index(name) ||
        std::any_of(m.patches.begin(), m.patches.end(), [&](const PatchDef& p) { return p.name == name; }))
      continue;
    const std::string near = nearest_name(name, surfaces);
    error(b["surface"], "simulation options",
          fmt::format("{} surface '{}' does not exist{}; expected a patch name or one of {}", key, name,
                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), join(sides)));
  }
}

}  // namespace detail

namespace {

// 1-based line and column of byte `pos` of text.
SourceLocation location_of(const std::string& text, size_t pos, const std::string& file) {
  int line = 1, col = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {file, line, col};
}

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// A UTF-16 text (after its byte-order mark) as UTF-8; YAML 1.2 allows UTF-16 with a BOM. Throws
// InvalidInput at the line of a broken surrogate pair or an odd byte count.
std::string utf16_to_utf8(const std::string& t, bool big_endian, const std::string& file) {
  std::string out;
  out.reserve(t.size() / 2);
  int line = 1;
  auto unit = [&](size_t i) -> char32_t {
    const auto a = static_cast<unsigned char>(t[i]), b = static_cast<unsigned char>(t[i + 1]);
    return big_endian ? static_cast<char32_t>((a << 8) | b) : static_cast<char32_t>((b << 8) | a);
  };
  auto broken = [&](const char* what) {
    throw InvalidInput({{{file, line, 0},
                         "",
                         fmt::format("the file is UTF-16 ({} endian, with a byte-order mark) but {}; save it "
                                     "as UTF-8 (e.g. iconv -f UTF-16 -t UTF-8)",
                                     big_endian ? "big" : "little", what)}});
  };
  if (t.size() % 2 != 0) broken("has an odd number of bytes");
  for (size_t i = 2; i + 1 < t.size(); i += 2) {
    char32_t c = unit(i);
    if (c >= 0xD800 && c < 0xDC00) {
      if (i + 3 >= t.size()) broken("ends inside a surrogate pair");
      const char32_t d = unit(i + 2);
      if (d < 0xDC00 || d >= 0xE000) broken("has a broken surrogate pair");
      c = 0x10000 + ((c - 0xD800) << 10) + (d - 0xDC00);
      i += 2;
    } else if (c >= 0xDC00 && c < 0xE000) {
      broken("has a broken surrogate pair");
    }
    if (c == '\n') ++line;
    append_utf8(out, c);
  }
  return out;
}

bool starts_with_bytes(const std::string& t, std::initializer_list<unsigned char> b) {
  if (t.size() < b.size()) return false;
  size_t i = 0;
  for (unsigned char c : b)
    if (static_cast<unsigned char>(t[i++]) != c) return false;
  return true;
}

// Where the second document of a YAML stream begins: the first '---' after the first
// document's content (a '---' before any content opens the first document), or the first
// content after a '...' (the end of the first document).
std::optional<size_t> second_document(const std::string& t) {
  bool content = false, ended = false;
  for (size_t pos = 0; pos < t.size();) {
    size_t end = t.find('\n', pos);
    if (end == std::string::npos) end = t.size();
    const std::string_view line(t.data() + pos, end - pos);
    auto marker = [&](std::string_view m) {
      return line.substr(0, 3) == m &&
             (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    };
    const size_t first = line.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || line[first] == '#';
    if (marker("---")) {
      if (content || ended) return pos;
      content = line.find_first_not_of(" \t\r", 3) != std::string_view::npos &&
                line[line.find_first_not_of(" \t\r", 3)] != '#';
    } else if (marker("...")) {
      ended = true;
    } else if (!blank && line[0] != '%') {
      if (ended) return pos;
      content = true;
    }
    pos = end + 1;
  }
  return std::nullopt;
}

}  // namespace

Model parse_model(const std::string& raw, const std::string& file) {
  // UTF-16 with a byte-order mark is valid YAML 1.2: read as UTF-8. UTF-32 is not supported.
  std::string converted;
  if (starts_with_bytes(raw, {0x00, 0x00, 0xFE, 0xFF}) || starts_with_bytes(raw, {0xFF, 0xFE, 0x00, 0x00}))
    throw InvalidInput({{{file, 1, 1},
                         "",
                         "the file is UTF-32 (it starts with a UTF-32 byte-order mark); save it as UTF-8 "
                         "(e.g. iconv -f UTF-32 -t UTF-8)"}});
  if (starts_with_bytes(raw, {0xFF, 0xFE}) || starts_with_bytes(raw, {0xFE, 0xFF}))
    converted = utf16_to_utf8(raw, static_cast<unsigned char>(raw[0]) == 0xFE, file);
  const std::string& text = converted.empty() ? raw : converted;
  if (const size_t nul = text.find('\0'); nul != std::string::npos) {
    const bool utf16 = nul + 1 < text.size() && (text[nul + 1] != '\0') && text.size() > 1 &&
                       (nul == 0 || nul == 1 || (nul > 1 && text[nul - 2] == '\0'));
    throw InvalidInput(
        {{location_of(text, nul, file), "",
          utf16 ? "a NUL byte: the file looks like UTF-16 without a byte-order mark; save it "
                  "as UTF-8 (e.g. iconv -f UTF-16LE -t UTF-8)"
                : "a NUL byte: the file is binary, not a YAML or JSON model file (a model "
                  "file is text; was it saved by a word processor, or truncated by a copy?)"}});
  }
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InvalidInput({{yaml_location(file, e.mark), "",
                         fmt::format("the file is not valid YAML or JSON: {}; expected a YAML mapping with "
                                     "the keys box, curves, patches (see data/README.md)",
                                     e.msg)}});
  }
  if (docs.size() > 1) {
    const std::optional<size_t> at = second_document(text);
    const SourceLocation where = at ? location_of(text, *at, file) : yaml_location(file, docs[1].Mark());
    throw InvalidInput({{where, "",
                         fmt::format("a second YAML document begins here (the file holds {} documents, "
                                     "separated by '---' or ended by '...'); a model file is one document, "
                                     "and everything after this line would be ignored: remove the line",
                                     docs.size())}});
  }
  YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  docs.clear();
  detail::ModelReader reader(file);
  return reader.run([&] { return reader.parse(root); });
}

Model read_model(const std::string& path) {
  return parse_model(read_input_file(path, "model file (YAML or JSON)"), path);
}

}  // namespace sbrm
