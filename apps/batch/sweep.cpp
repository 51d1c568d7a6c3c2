// The expansion of a manifest entry into runs: seeded perturbations of control points (or fit
// points), mesh sizes and key overrides, each variant's model re-emitted and hashed.

#include "apps/batch/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <random>
#include <sstream>

namespace sbrm::app::batch {

namespace fs = std::filesystem;

namespace {

// splitmix64: the seed of a variant's generator from the manifest seed and the variant.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A uniform number in [-1, 1) from 53 random bits (the same on every platform, unlike
// std::uniform_real_distribution).
double symmetric_unit(std::mt19937_64& g) { return 2.0 * static_cast<double>(g() >> 11) * 0x1.0p-53 - 1.0; }

// Lists of numbers (and lists of such lists) in flow style: control_points: [[0, 0, 1], ...].
void flow_numeric_lists(YAML::Node n) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) flow_numeric_lists(it->second);
  } else if (n.IsSequence()) {
    bool flat = true;
    for (const auto& c : n)
      if (!c.IsScalar() && !(c.IsSequence() && std::all_of(c.begin(), c.end(),
                                                           [](const YAML::Node& e) { return e.IsScalar(); })))
        flat = false;
    if (flat) {
      n.SetStyle(YAML::EmitterStyle::Flow);
      for (auto c : n)
        if (c.IsSequence()) c.SetStyle(YAML::EmitterStyle::Flow);
    } else {
      for (auto c : n) flow_numeric_lists(c);
    }
  }
}

// Applies a dotted-key override; returns the problem, or "".
std::string apply_set(YAML::Node root, const std::string& key, const YAML::Node& value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node cur = root;
  std::string path;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (i ? "." : "") + parts[i];
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      return fmt::format("'{}' is not a mapping in the model (it is {})", path, yaml_kind(next));
    }
    cur.reset(next);
  }
  cur[parts.back()] = YAML::Clone(value);
  return {};
}

// The entry's model as YAML, into `model`; false (reported) when it is not a YAML mapping.
bool load_model(const Entry& e, bool is_sweep, const std::string& original, YamlReader& r,
                YAML::Node& model) {
  try {
    model = YAML::Load(original);
  } catch (const YAML::Exception& ex) {
    r.error(e.node["model"], is_sweep ? "sweep.model" : "model",
            fmt::format("the model file '{}' is not valid YAML ({}), so it cannot be perturbed or overridden",
                        e.model, ex.msg));
    return false;
  }
  if (!model.IsMap()) {
    r.error(e.node["model"], is_sweep ? "sweep.model" : "model",
            fmt::format("the model file '{}' is not a YAML mapping, so it cannot be perturbed or overridden",
                        e.model));
    return false;
  }
  return true;
}

// The curves to move must be in the model, with interior points (control points, or the points of
// a fit) of three numbers each; false when one is not (reported).
bool check_perturbed_curves(const Entry& e, YAML::Node model, YamlReader& r) {
  bool bad = false;
  for (const Perturb& p : e.perturb) {
    std::vector<std::string> names;
    const YAML::Node curves = model["curves"];
    if (curves.IsSequence())
      for (const auto& c : curves)
        if (c.IsMap() && c["name"].IsScalar()) names.push_back(c["name"].Scalar());
    for (size_t k = 0; k < p.curves.size(); ++k) {
      YAML::Node found;
      if (curves.IsSequence())
        for (auto c : curves)
          if (c.IsMap() && c["name"].IsScalar() && c["name"].Scalar() == p.curves[k]) found.reset(c);
      if (!found.IsDefined() || found.IsNull()) {
        const std::string near = nearest_name(p.curves[k], names);
        r.error(p.curve_nodes[k], "sweep.perturb.curves",
                fmt::format("curve '{}' is not in the model '{}'{}", p.curves[k], e.model,
                            near.empty() ? "" : fmt::format("; did you mean '{}'?", near)));
        bad = true;
        continue;
      }
      YAML::Node pts = found["control_points"];
      if (!pts.IsDefined() && found["fit"].IsMap()) pts.reset(found["fit"]["points"]);
      if (!pts.IsSequence() || pts.size() < 3) {
        r.error(p.curve_nodes[k], "sweep.perturb.curves",
                fmt::format(
                    "curve '{}' has no interior control points (or fit points) to move: only its two ends, "
                    "where it meets other curves, which stay fixed",
                    p.curves[k]));
        bad = true;
        continue;
      }
      for (size_t i = 1; i + 1 < pts.size(); ++i)
        for (int c : p.components)
          if (!pts[i].IsSequence() || pts[i].size() != 3 || !pts[i][c].IsScalar() ||
              !parse_fraction(pts[i][c].Scalar())) {
            r.error(p.curve_nodes[k], "sweep.perturb.curves",
                    fmt::format("curve '{}': point {} is not a list of three numbers, so it cannot be moved",
                                p.curves[k], i));
            bad = true;
            break;
          }
    }
  }
  return !bad;
}

// The entry's `set` overrides applied to the model; false when one cannot be (reported).
bool apply_sets(const Entry& e, YAML::Node model, YamlReader& r) {
  bool bad = false;
  for (const auto& [key, value] : e.set)
    if (const std::string why = apply_set(model, key, value); !why.empty()) {
      r.error(value, "set", fmt::format("cannot set '{}' in the model '{}': {}", key, e.model, why));
      bad = true;
    }
  return !bad;
}

// Moves the interior points of the perturbed curves of m by amplitude * the variant's offsets.
// The same random offsets for a variant at every amplitude, scaled: a variant's rows show the
// amplitude at which it starts to fail.
void move_points(YAML::Node m, const Entry& e, double amplitude, int variant) {
  std::mt19937_64 g(splitmix64(e.seed * 0x100000001B3ull + static_cast<std::uint64_t>(variant)));
  // Apply the moves to the clone through the same paths as in the original.
  YAML::Node curves = m["curves"];
  for (size_t pi = 0; pi < e.perturb.size(); ++pi)
    for (const std::string& cname : e.perturb[pi].curves) {
      YAML::Node found;
      for (auto c : curves)
        if (c.IsMap() && c["name"].IsScalar() && c["name"].Scalar() == cname) found.reset(c);
      YAML::Node pts = found["control_points"];
      if (!pts.IsDefined()) pts.reset(found["fit"]["points"]);
      for (size_t i = 1; i + 1 < pts.size(); ++i)
        for (int c : e.perturb[pi].components) {
          YAML::Node x = pts[i][c];
          const double moved = *parse_fraction(x.Scalar()) + amplitude * symmetric_unit(g);
          x = fmt::format("{}", moved);
        }
    }
}

// The text of one run's model: the model cloned, moved (amplitude > 0), its mesh size set.
std::string variant_text(const YAML::Node& model, const Entry& e, std::optional<double> amplitude,
                         int variant, std::optional<double> mesh_size) {
  YAML::Node m = YAML::Clone(model);
  if (amplitude && *amplitude > 0) move_points(m, e, *amplitude, variant);
  if (mesh_size) {
    YAML::Node value(fmt::format("{}", *mesh_size));
    apply_set(m, "mesh.target_edge_length", value);
  }
  flow_numeric_lists(m);
  YAML::Emitter out;
  out << m;
  return "# Written by sbrm batch: a perturbed or overridden model (see ../../summary.json).\n"
         "# Reproduce a failure with `sbrm check model.yaml` in this folder.\n" +
         std::string(out.c_str()) + "\n";
}

}  // namespace

void expand_entry(const Entry& e, bool is_sweep, YamlReader& reader, Manifest& man) {
  const std::string original = read_text_file(e.model_path.string()).value_or("");
  const std::string stem = e.name.empty() ? fs::path(e.model).stem().string() : e.name;
  const bool needs_yaml = !e.set.empty() || !e.perturb.empty() || !e.mesh_sizes.empty();
  YAML::Node model;
  if (needs_yaml && !load_model(e, is_sweep, original, reader, model)) return;
  const bool curves_ok = check_perturbed_curves(e, model, reader);
  if (!apply_sets(e, model, reader) || !curves_ok) return;

  // One run per (amplitude, variant, mesh size); an entry of `models` is one run.
  const std::vector<double> amps = is_sweep && !e.amplitudes.empty() ? e.amplitudes : std::vector<double>{};
  const std::vector<double> sizes = e.mesh_sizes;
  const int nvar = amps.empty() ? 1 : e.variants;
  const size_t na = std::max<size_t>(amps.size(), 1), ns = std::max<size_t>(sizes.size(), 1);
  for (size_t a = 0; a < na; ++a)
    for (int v = 0; v < nvar; ++v)
      for (size_t s = 0; s < ns; ++s) {
        RunSpec r;
        r.model = e.model;
        r.stages = e.stages;
        r.meshers = e.meshers;
        r.limits = e.limits;
        r.keep_reports_only = e.keep_reports_only;
        r.label = stem;
        if (!amps.empty()) {
          r.amplitude = amps[a];
          r.variant = v;
          r.label += fmt::format(" a={:g} v={}", amps[a], v);
        }
        if (!sizes.empty()) {
          r.mesh_size = sizes[s];
          r.label += fmt::format(" h={:g}", sizes[s]);
        }
        r.model_text = needs_yaml ? variant_text(model, e, r.amplitude, v, r.mesh_size) : original;
        r.generated = needs_yaml;
        r.index = man.runs.size();
        r.id = run_id(r);
        man.runs.push_back(std::move(r));
      }
}

}  // namespace sbrm::app::batch
