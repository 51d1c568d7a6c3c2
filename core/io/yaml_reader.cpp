#include "core/io/yaml_reader.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace sbrm {
namespace {

// Optimal string alignment distance (insertions, deletions, substitutions and adjacent
// transpositions: "contorl" -> "control" is one edit), or a value above `limit` when it exceeds
// it: only the band |i - j| <= limit is computed (Ukkonen), in three rows, so the work is
// O(min(n, m) * limit) and the memory O(m).
size_t edit_distance(std::string_view a, std::string_view b, size_t limit) {
  const size_t n = a.size(), m = b.size();
  if ((n > m ? n - m : m - n) > limit) return limit + 1;
  const size_t big = limit + 1;
  std::vector<size_t> prev2(m + 1, big), prev(m + 1, big), cur(m + 1, big);
  for (size_t j = 0; j <= std::min(m, limit); ++j) prev[j] = j;
  for (size_t i = 1; i <= n; ++i) {
    const size_t lo = i > limit ? i - limit : 1, hi = std::min(m, i + limit);
    std::fill(cur.begin(), cur.end(), big);
    if (i <= limit) cur[0] = i;
    size_t row_min = cur[0];
    for (size_t j = lo; j <= hi; ++j) {
      size_t v = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = std::min(v, prev2[j - 2] + 1);
      cur[j] = std::min(v, big);
      row_min = std::min(row_min, cur[j]);
    }
    if (row_min > limit) return big;
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

// All of t as a decimal (strtod); with `finite`, only a finite one.
bool parse_decimal(const std::string& t, bool finite, double& out) {
  if (t.empty()) return false;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && (!finite || std::isfinite(out));
}

// A decimal or a fraction a/b (b != 0) of decimals, each finite when `finite_terms`.
std::optional<double> parse_ratio(const std::string& s, bool finite_terms) {
  double v = 0, a = 0, b = 0;
  const size_t slash = s.find('/');
  if (slash == std::string::npos)
    return parse_decimal(s, finite_terms, v) ? std::optional<double>(v) : std::nullopt;
  if (!parse_decimal(s.substr(0, slash), finite_terms, a) ||
      !parse_decimal(s.substr(slash + 1), finite_terms, b) || b == 0)
    return std::nullopt;
  return a / b;
}

// Each item of the sequence n as read(item, index) reads it (every item is read, so that each
// problem is reported): all of them, or std::nullopt when one is not.
template <class F>
auto every_item(const YAML::Node& n, F read)
    -> std::optional<std::vector<typename decltype(read(n, 0))::value_type>> {
  std::vector<typename decltype(read(n, 0))::value_type> out;
  bool ok = true;
  for (size_t i = 0; i < n.size(); ++i) {
    auto v = read(n[i], i);
    if (v)
      out.push_back(*v);
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

// "what: " before a message, or nothing.
std::string lead(const std::string& what) { return what.empty() ? what : what + ": "; }

}  // namespace

std::string yaml_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return fmt::format("the value '{}'", n.Scalar());
    case YAML::NodeType::Sequence:
      return fmt::format("a list of {} items", n.size());
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  // A suggestion is a typo's repair: beyond kMaxSuggestedLength characters none is offered (a
  // 20k-character name would cost a 20k x 20k table), and each comparison is banded by the
  // distance that still counts as a typo, so the work is at most candidates x 64 x 43 cells.
  // An exact match never depends on this: callers look names up first.
  constexpr size_t kMaxSuggestedLength = 64;
  if (word.size() > kMaxSuggestedLength) return {};
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    if (c.size() > kMaxSuggestedLength) continue;
    const size_t limit = std::max<size_t>(2, std::max(word.size(), c.size()) / 3);
    const size_t d = edit_distance(word, c, std::min(limit, best_d == std::string::npos ? limit : best_d));
    if (d <= limit && d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::optional<double> parse_fraction(const std::string& text) { return parse_ratio(text, true); }

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void check_input_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InvalidInput({{{path, 0, 0},
                         "",
                         fmt::format("cannot open the {}: {} (does it exist and is it readable?)", what,
                                     std::strerror(errno))}});
  const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                     : S_ISFIFO(st.st_mode) ? "a FIFO (a named pipe)"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                     : S_ISREG(st.st_mode)  ? nullptr
                                            : "not a regular file";
  if (kind)
    throw InvalidInput(
        {{{path, 0, 0}, "", fmt::format("is {}, not a {}; expected a regular file", kind, what)}});
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InvalidInput({{{path, 0, 0},
                         "",
                         fmt::format("is {:.1f} MiB, more than the {:.0f} MiB sbrm reads as a {}; expected a "
                                     "smaller file",
                                     st.st_size / 1048576.0, max_bytes / 1048576.0, what)}});
}

std::string read_input_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  check_input_file(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InvalidInput(
        {{{path, 0, 0},
          "",
          fmt::format("cannot open the {}: {} (is it readable?)", what, std::strerror(errno))}});
  std::string s;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    s.append(buf, static_cast<std::size_t>(in.gcount()));
    if (s.size() > max_bytes)  // grew while it was read
      throw InvalidInput({{{path, 0, 0},
                           "",
                           fmt::format("grew beyond {:.0f} MiB while sbrm read it; expected a {} that stays "
                                       "as it is",
                                       max_bytes / 1048576.0, what)}});
  }
  return s;
}

SourceLocation yaml_location(const std::string& file, const YAML::Mark& mark) {
  return {file, mark.line + 1, mark.column + 1};
}

// ---- locations and problems ------------------------------------------------------------------

SourceLocation YamlReader::loc(const YAML::Node& n) const {
  if (!n.IsDefined() || n.Mark().is_null()) return {file_, 0, 0};
  return yaml_location(file_, n.Mark());
}

std::string YamlReader::subject(const std::string& name) const {
  if (naming_ == Naming::Objects || name.empty()) return name;
  return "key '" + name + "'";
}

void YamlReader::error(const SourceLocation& where, const std::string& name, const std::string& message) {
  diags_.push_back({where, subject(name), message});
}

void YamlReader::error(const YAML::Node& n, const std::string& name, const std::string& message) {
  error(loc(n), name, message);
}

std::string YamlReader::key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// ---- mappings --------------------------------------------------------------------------------

bool YamlReader::check_map(const YAML::Node& n, const std::string& name, const std::string& what,
                           const std::vector<std::string>& keys) {
  if (!n.IsMap()) {
    error(n, name,
          fmt::format("expected {} (a mapping with keys {}), found {}", what, join(keys), yaml_kind(n)));
    return false;
  }
  const bool paths = naming_ == Naming::KeyPaths;
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    const std::string about = paths ? key_path(name, k) : name;
    if (!seen.insert(k).second) {
      error(it->first, about,
            paths ? std::string("appears twice; each key may appear once")
                  : fmt::format("key '{}' appears twice; each key may appear once", k));
      continue;
    }
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
    const std::string near = nearest_name(k, keys);
    error(it->first, about,
          near.empty()
              ? fmt::format("unknown key '{}' (valid keys: {})", k, join(keys))
              : fmt::format("unknown key '{}'; did you mean '{}'? (valid keys: {})", k, near, join(keys)));
  }
  return true;
}

YAML::Node YamlReader::need(const YAML::Node& parent, const char* key, const std::string& name,
                            const std::string& expected) {
  const YAML::Node c = parent[key];
  if (!c.IsDefined() || c.IsNull())
    error(parent, naming_ == Naming::KeyPaths ? key_path(name, key) : name,
          fmt::format("missing required key '{}' ({})", key, expected));
  return c;
}

// ---- scalars ---------------------------------------------------------------------------------

bool YamlReader::number_node(const YAML::Node& n, const std::string& name, const std::string& what) {
  // A quoted scalar ("0", '1e3') is text in YAML: a model file's numbers are written plain, so
  // that a number is never guessed from a string (yaml-cpp tags quoted scalars "!"). A fraction
  // a/b may be quoted: JSON has no other way to write one.
  if (n.IsScalar() && n.Tag() == "!" && n.Scalar().find('/') == std::string::npos) {
    error(n, name,
          fmt::format("{}expected a number, found the quoted text \"{}\"; write numbers without quotes",
                      lead(what), n.Scalar()));
    return false;
  }
  if (n.IsScalar()) return true;
  error(n, name, fmt::format("{}expected a number, found {}", lead(what), yaml_kind(n)));
  return false;
}

std::optional<double> YamlReader::number(const YAML::Node& n, const std::string& name,
                                         const std::string& what) {
  if (!number_node(n, name, what)) return std::nullopt;
  const std::string& s = n.Scalar();
  std::string low;
  for (char c : s) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (low == ".nan" || low == "nan") {
    error(n, name, fmt::format("{} is NaN (not a number); expected a finite number", what));
    return std::nullopt;
  }
  if (low == ".inf" || low == "+.inf" || low == "-.inf" || low == "inf" || low == "-inf" ||
      low == "infinity" || low == "-infinity") {
    error(n, name, fmt::format("{} is infinite ({}); expected a finite number", what, s));
    return std::nullopt;
  }
  const std::optional<double> v = parse_ratio(s, false);
  if (!v) {
    if (s.find('/') != std::string::npos)
      error(n, name, fmt::format("{}'{}' is not a number or a fraction a/b", lead(what), s));
    else
      error(n, name, fmt::format("{}'{}' is not a number", lead(what), s));
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    error(n, name, fmt::format("{} ({}) is not finite; expected a finite number", what, s));
    return std::nullopt;
  }
  return v;
}

std::optional<double> YamlReader::finite_number(const YAML::Node& n, const std::string& name,
                                                const std::string& what) {
  if (!number_node(n, name, what)) return std::nullopt;
  auto v = parse_fraction(n.Scalar());
  if (!v) error(n, name, fmt::format("{}'{}' is not a finite number", lead(what), n.Scalar()));
  return v;
}

std::optional<int> YamlReader::integer(const YAML::Node& n, const std::string& name,
                                       const std::string& what) {
  auto v = number(n, name, what);
  if (!v) return std::nullopt;
  if (*v != std::floor(*v) || std::abs(*v) > 1e9) {
    error(n, name, fmt::format("{} must be a whole number, got {}", what, n.Scalar()));
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

std::optional<std::string> YamlReader::text(const YAML::Node& n, const std::string& name,
                                            const std::string& what) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    error(n, name, fmt::format("{}expected a non-empty text, found {}", lead(what), yaml_kind(n)));
    return std::nullopt;
  }
  return n.Scalar();
}

std::optional<std::string> YamlReader::choice(const YAML::Node& n, const std::string& name,
                                              const std::string& what,
                                              const std::vector<std::string>& options) {
  auto s = text(n, name, what);
  if (!s) return std::nullopt;
  if (std::find(options.begin(), options.end(), *s) != options.end()) return s;
  const std::string near = nearest_name(*s, options);
  error(n, name,
        fmt::format("{} '{}' is not one of {}{}", what, *s, join(options, " | "),
                    near.empty() ? "" : fmt::format("; did you mean '{}'?", near)));
  return std::nullopt;
}

// ---- lists -----------------------------------------------------------------------------------

std::optional<Vec3> YamlReader::point(const YAML::Node& n, const std::string& name, const std::string& what) {
  if (!n.IsSequence() || n.size() != 3) {
    error(n, name, fmt::format("{}expected a point [x, y, z], found {}", lead(what), yaml_kind(n)));
    return std::nullopt;
  }
  Vec3 p;
  bool ok = true;
  static const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    auto v = number(n[k], name, fmt::format("{} {} coordinate", what, axis[k]));
    if (v)
      p[k] = *v;
    else
      ok = false;
  }
  return ok ? std::optional<Vec3>(p) : std::nullopt;
}

std::optional<std::vector<Vec3>> YamlReader::points(const YAML::Node& n, const std::string& name,
                                                    const std::string& what, size_t min_count) {
  if (!n.IsSequence()) {
    error(n, name,
          fmt::format("{}expected a list of points [[x, y, z], ...], found {}", lead(what), yaml_kind(n)));
    return std::nullopt;
  }
  if (n.size() < min_count) {
    error(n, name, fmt::format("{}expected at least {} points, found {}", lead(what), min_count, n.size()));
    return std::nullopt;
  }
  const std::string one = what.substr(0, what.size() - (what.back() == 's'));  // "control point"
  return every_item(
      n, [&](const YAML::Node& c, size_t i) { return point(c, name, fmt::format("{} {}", one, i + 1)); });
}

std::optional<std::vector<double>> YamlReader::numbers(const YAML::Node& n, const std::string& name,
                                                       const std::string& what) {
  if (!n.IsSequence()) {
    error(n, name, fmt::format("{}expected a list of numbers, found {}", lead(what), yaml_kind(n)));
    return std::nullopt;
  }
  return every_item(n, [&](const YAML::Node& c, size_t i) {
    return number(c, name, fmt::format("{} value {}", what, i + 1));
  });
}

std::optional<std::array<double, 2>> YamlReader::range(const YAML::Node& n, const std::string& name,
                                                       const std::string& what) {
  auto v = numbers(n, name, what);
  if (!v) return std::nullopt;
  if (v->size() != 2 || !((*v)[0] < (*v)[1])) {
    error(n, name, fmt::format("{}expected [min, max] with min < max", lead(what)));
    return std::nullopt;
  }
  return std::array<double, 2>{(*v)[0], (*v)[1]};
}

// ---- optional keys ---------------------------------------------------------------------------

std::optional<double> YamlReader::optional_number(const YAML::Node& parent, const char* key,
                                                  const std::string& name, double& target) {
  const YAML::Node n = parent[key];
  if (!n.IsDefined()) return std::nullopt;
  auto v = number(n, name, key);
  if (v) target = *v;
  return v;
}

void YamlReader::positive_number(const YAML::Node& parent, const char* key, const std::string& name,
                                 double& target, const char* unit) {
  if (auto v = optional_number(parent, key, name, target); v && !(*v > 0))
    error(parent[key], name, fmt::format("{} {:g} {} must be positive", key, *v, unit));
}

void YamlReader::flag(const YAML::Node& parent, const char* key, const std::string& name, bool& target) {
  if (!parent[key].IsDefined()) return;
  if (auto s = choice(parent[key], name, key, {"true", "false"})) target = *s == "true";
}

}  // namespace sbrm
