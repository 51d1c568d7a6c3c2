// The batch manifest: reading with located messages (on core/io/yaml_reader), the stages and
// meshers, and the content hash of every run; the expansion of the entries into runs is
// apps/batch/sweep.cpp.

#include "apps/batch/manifest.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "apps/batch/sweep.hpp"
#include "core/error.hpp"
#include "core/io/yaml_reader.hpp"

namespace sbrm::app::batch {

namespace fs = std::filesystem;

namespace {

// A dotted key path ("mesh.tetgen.time_limit") with an empty part between two dots.
bool has_empty_segment(std::string_view k) {
  for (size_t i = 1; i < k.size(); ++i)
    if (k[i] == '.' && k[i - 1] == '.') return true;
  return false;
}

// ---------------------------------------------------------------------------------------------
// Stages and meshers. A stage's worker runs `sbrm ARGS` in the run folder, whose model is
// model.yaml. `compare` meshes with both meshers itself (sbrm compare), so it runs once.
const StageDef kStages[] = {
    {"check", false, nullptr,
     [](const std::string&) {
       return std::vector<std::string>{"check", "model.yaml", "-o", "check"};
     }},
    {"mesh", true, nullptr,
     [](const std::string& m) {
       return std::vector<std::string>{"mesh", "model.yaml", "-o", "mesh." + m, "--mesher", m};
     }},
    {"quality", true, "mesh",
     [](const std::string& m) {
       return std::vector<std::string>{"quality", "mesh." + m + "/mesh.vtu", "-o", "quality." + m};
     }},
    {"compare", false, nullptr,
     [](const std::string&) {
       return std::vector<std::string>{"compare", "model.yaml", "-o", "compare"};
     }},
    {"simulate", false, nullptr,
     [](const std::string&) {
       return std::vector<std::string>{"simulate", "model.yaml", "-o", "simulate", "--quiet"};
     }},
};
#ifdef SBRM_WITH_CGAL_MESH3
constexpr std::string_view kMeshers[] = {"tetgen", "cgal"};
const std::vector<std::string> kLaterMeshers = {};
#else
constexpr std::string_view kMeshers[] = {"tetgen"};
const std::vector<std::string> kLaterMeshers = {"cgal"};  // asked for here: "not built in this version"
#endif
const std::vector<std::string> kLaterStages = {};

// The manifest reader: every message names the dotted key path ("key 'sweep.perturb[0].curves'").
class ManifestParser : public YamlReader {
 public:
  explicit ManifestParser(std::string file) : YamlReader(std::move(file), Naming::KeyPaths) {}

  Manifest parse(const YAML::Node& root, const fs::path& base);

 private:
  void read_models(const YAML::Node& models, const Entry& defaults, const fs::path& base,
                   std::vector<Entry>& entries);
  Entry read_sweep(const YAML::Node& sweep, const Entry& defaults, const fs::path& base);
  void read_perturb(const YAML::Node& pert, std::vector<Perturb>& out);
  void read_seed(const YAML::Node& n, const std::string& path, std::uint64_t& seed);
  // Keys shared by a models[] entry, the sweep and the top level (defaults for the others).
  void common(const YAML::Node& n, const std::string& path, Entry& e);
  void model_keys(const YAML::Node& n, const std::string& path, const fs::path& base, Entry& e);
  std::vector<std::string> stages(const YAML::Node& n, const std::string& key);
  std::vector<std::string> meshers(const YAML::Node& n, const std::string& key);
  void limits(const YAML::Node& n, const std::string& key, Limits& l);

  std::optional<double> number_at_least(const YAML::Node& n, const std::string& key, double lo, bool strict);
  std::vector<std::string> text_list(const YAML::Node& n, const std::string& key);
  std::vector<double> number_list(const YAML::Node& n, const std::string& key, double lo, bool strict);
};

std::optional<double> ManifestParser::number_at_least(const YAML::Node& n, const std::string& key, double lo,
                                                      bool strict) {
  auto v = finite_number(n, key, "");
  if (v && (strict ? !(*v > lo) : !(*v >= lo))) {
    error(n, key,
          fmt::format("{:g} is out of range; expected a number {} {:g}", *v, strict ? ">" : ">=", lo));
    return std::nullopt;
  }
  return v;
}

std::vector<std::string> ManifestParser::text_list(const YAML::Node& n, const std::string& key) {
  std::vector<std::string> out;
  if (n.IsScalar())
    out.push_back(n.Scalar());
  else if (!n.IsSequence() || n.size() == 0)
    error(n, key, fmt::format("expected a non-empty list of names, found {}", yaml_kind(n)));
  else
    for (const auto& c : n)
      if (auto s = text(c, key, "")) out.push_back(*s);
  return out;
}

std::vector<double> ManifestParser::number_list(const YAML::Node& n, const std::string& key, double lo,
                                                bool strict) {
  std::vector<double> out;
  if (!n.IsSequence() || n.size() == 0) {
    error(n, key, fmt::format("expected a non-empty list of numbers, found {}", yaml_kind(n)));
    return out;
  }
  for (const auto& c : n)
    if (auto v = number_at_least(c, key, lo, strict)) out.push_back(*v);
  return out;
}

std::vector<std::string> ManifestParser::stages(const YAML::Node& n, const std::string& key) {
  std::vector<std::string> names;
  for (const auto& c : n.IsSequence() ? n : YAML::Node()) {
    auto s = text(c, key, "");
    if (!s) continue;
    std::vector<std::string> valid;
    bool found = false;
    for (const auto& st : kStages) {
      valid.push_back(st.name);
      found = found || *s == st.name;
    }
    if (found) {
      if (std::find(names.begin(), names.end(), *s) != names.end())
        error(c, key, fmt::format("stage '{}' is listed twice", *s));
      else
        names.push_back(*s);
    } else if (std::find(kLaterStages.begin(), kLaterStages.end(), *s) != kLaterStages.end()) {
      error(c, key,
            fmt::format("stage '{}' is not built in this version of sbrm (built: {})", *s, join(valid)));
    } else {
      const std::string near = nearest_name(*s, valid);
      error(c, key,
            fmt::format("unknown stage '{}'{}; expected some of {}", *s,
                        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), join(valid)));
    }
  }
  if (!n.IsSequence() || n.size() == 0) {
    error(n, key, fmt::format("expected a non-empty list of stages, found {}", yaml_kind(n)));
    return names;
  }
  // In table order; a stage's prerequisite must be there too.
  std::vector<std::string> ordered;
  for (const auto& st : kStages)
    if (std::find(names.begin(), names.end(), st.name) != names.end()) {
      if (st.needs && std::find(names.begin(), names.end(), st.needs) == names.end())
        error(n, key, fmt::format("stage '{}' needs stage '{}' as well", st.name, st.needs));
      ordered.push_back(st.name);
    }
  return ordered;
}

std::vector<std::string> ManifestParser::meshers(const YAML::Node& n, const std::string& key) {
  auto s = text(n, key, "");
  if (!s) return {};
  std::vector<std::string> built(std::begin(kMeshers), std::end(kMeshers));
  std::vector<std::string> all = built;
  all.insert(all.end(), kLaterMeshers.begin(), kLaterMeshers.end());
  if (*s == "both") {
    for (const auto& m : all)
      if (std::find(built.begin(), built.end(), m) == built.end()) {
        error(n, key,
              fmt::format("mesher 'both' needs '{}', which is not built in this version of sbrm (built: {})",
                          m, join(built)));
        return {};
      }
    return all;
  }
  if (std::find(built.begin(), built.end(), *s) != built.end()) return {*s};
  if (std::find(all.begin(), all.end(), *s) != all.end()) {
    error(n, key,
          fmt::format("mesher '{}' is not built in this version of sbrm (built: {})", *s, join(built)));
    return {};
  }
  const std::string near = nearest_name(*s, all);
  error(n, key,
        fmt::format("unknown mesher '{}'{}; expected {} or both", *s,
                    near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), join(all, ", ")));
  return {};
}

void ManifestParser::limits(const YAML::Node& n, const std::string& key, Limits& l) {
  if (!check_map(n, key, "the limits of each run", {"time", "memory"})) return;
  if (n["time"]) {
    if (auto v = number_at_least(n["time"], key_path(key, "time"), 0, true)) l.time_s = *v;
  }
  if (n["memory"]) {
    if (auto v = number_at_least(n["memory"], key_path(key, "memory"), 0, false)) {
      if (*v > 0 && *v < kMinWorkerMemoryMb)
        error(n["memory"], key_path(key, "memory"),
              fmt::format("{:g} MiB is less than the {:g} MiB an sbrm worker needs to start; expected 0 (no "
                          "limit) or at least {:g} MiB",
                          *v, kMinWorkerMemoryMb, kMinWorkerMemoryMb));
      else
        l.memory_mb = *v;
    }
  }
}

void ManifestParser::common(const YAML::Node& n, const std::string& path, Entry& e) {
  if (n["stages"]) e.stages = stages(n["stages"], key_path(path, "stages"));
  if (n["mesher"]) e.meshers = meshers(n["mesher"], key_path(path, "mesher"));
  if (n["limits"]) limits(n["limits"], key_path(path, "limits"), e.limits);
  if (n["keep"]) {
    const std::string key = key_path(path, "keep");
    const auto k = text(n["keep"], key, "");
    if (k && *k != "all" && *k != "reports")
      error(n["keep"], key, fmt::format("'{}' is not all | reports", *k));
    else if (k)
      e.keep_reports_only = *k == "reports";
  }
}

void ManifestParser::model_keys(const YAML::Node& n, const std::string& path, const fs::path& base,
                                Entry& e) {
  e.node = n;
  const YAML::Node m = need(n, "model", path, "the model file, relative to the manifest's folder");
  if (m.IsDefined() && !m.IsNull())
    if (auto s = text(m, key_path(path, "model"), "")) {
      e.model = *s;
      e.model_path = fs::path(*s).is_absolute() ? fs::path(*s) : base / *s;
      if (!fs::is_regular_file(e.model_path))
        error(m, key_path(path, "model"),
              fmt::format("cannot open the model file '{}' (resolved to '{}')", *s, e.model_path.string()));
    }
  if (n["name"])
    if (auto s = text(n["name"], key_path(path, "name"), "")) e.name = *s;
  if (const YAML::Node s = n["set"]; s) {
    const std::string key = key_path(path, "set");
    if (!s.IsMap() || s.size() == 0)
      error(s, key,
            fmt::format("expected a mapping of model keys (dotted, e.g. mesh.tetgen.time_limit) to "
                        "values, found {}",
                        yaml_kind(s)));
    else
      for (auto it = s.begin(); it != s.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (k.empty() || k.front() == '.' || k.back() == '.' || has_empty_segment(k))
          error(it->first, key,
                fmt::format("'{}' is not a dotted model key such as mesh.target_edge_length", k));
        else
          e.set.emplace_back(k, it->second);
      }
  }
}

void ManifestParser::read_seed(const YAML::Node& n, const std::string& path, std::uint64_t& seed) {
  if (n["seed"])
    if (auto v = number_at_least(n["seed"], key_path(path, "seed"), 0, false))
      seed = static_cast<std::uint64_t>(*v);
}

void ManifestParser::read_models(const YAML::Node& models, const Entry& defaults, const fs::path& base,
                                 std::vector<Entry>& entries) {
  if (!models.IsSequence() || models.size() == 0) {
    error(models, "models",
          fmt::format("expected a non-empty list of model entries, found {}", yaml_kind(models)));
    return;
  }
  for (size_t i = 0; i < models.size(); ++i) {
    const YAML::Node n = models[i];
    const std::string path = fmt::format("models[{}]", i);
    Entry e = defaults;
    if (n.IsScalar()) {  // a bare file name
      YAML::Node m;
      m["model"] = n;
      model_keys(m, path, base, e);
      e.node = n;
    } else if (check_map(n, path, "a model entry",
                         {"model", "name", "set", "stages", "mesher", "limits", "keep"})) {
      model_keys(n, path, base, e);
      common(n, path, e);
    }
    entries.push_back(std::move(e));
  }
}

Entry ManifestParser::read_sweep(const YAML::Node& sweep, const Entry& defaults, const fs::path& base) {
  Entry e = defaults;
  model_keys(sweep, "sweep", base, e);
  common(sweep, "sweep", e);
  read_seed(sweep, "sweep", e.seed);
  if (sweep["variants"]) {
    auto v = number_at_least(sweep["variants"], "sweep.variants", 1, false);
    if (v && *v != std::floor(*v))
      error(sweep["variants"], "sweep.variants", "expected a whole number >= 1");
    else if (v && *v > kMaxBatchRuns)
      error(
          sweep["variants"], "sweep.variants",
          fmt::format("{:g} variants are more than the {} runs a batch takes; expected at most {} (split the "
                      "sweep into several manifests, or run it as a Slurm array, --emit-slurm)",
                      *v, kMaxBatchRuns, kMaxBatchRuns));
    else if (v)
      e.variants = static_cast<int>(*v);
  }
  if (sweep["mesh_sizes"]) e.mesh_sizes = number_list(sweep["mesh_sizes"], "sweep.mesh_sizes", 0, true);
  if (const YAML::Node pert = sweep["perturb"]; pert) read_perturb(pert, e.perturb);
  if (!sweep["amplitudes"]) {
    if (!e.perturb.empty())
      error(sweep, "sweep.amplitudes", "missing required key 'amplitudes' (a list of amplitudes in metres)");
  } else {
    e.amplitudes = number_list(sweep["amplitudes"], "sweep.amplitudes", 0, false);
    if (e.perturb.empty())
      error(sweep["amplitudes"], "sweep.amplitudes", "amplitudes need 'perturb' (which curves move)");
  }
  return e;
}

void ManifestParser::read_perturb(const YAML::Node& pert, std::vector<Perturb>& out) {
  if (!pert.IsSequence() || pert.size() == 0) {
    error(pert, "sweep.perturb",
          fmt::format("expected a list of {{curves: [...], components: [x, y, z]}}, found {}",
                      yaml_kind(pert)));
    return;
  }
  for (size_t i = 0; i < pert.size(); ++i) {
    const std::string key = fmt::format("sweep.perturb[{}]", i);
    if (!check_map(pert[i], key, "a perturbation", {"curves", "components"})) continue;
    Perturb p;
    const YAML::Node cs = pert[i]["curves"];
    if (!cs)
      error(pert[i], key + ".curves", "missing required key 'curves' (the names of the curves to move)");
    else if (!cs.IsSequence() || cs.size() == 0)
      error(cs, key + ".curves",
            fmt::format("expected a non-empty list of curve names, found {}", yaml_kind(cs)));
    else
      for (const auto& c : cs)
        if (auto s = text(c, key + ".curves", "")) {
          p.curves.push_back(*s);
          p.curve_nodes.push_back(c);
        }
    if (const YAML::Node comp = pert[i]["components"]; comp) {
      for (const auto& s : text_list(comp, key + ".components")) {
        const int c = s == "x" ? 0 : s == "y" ? 1 : s == "z" ? 2 : -1;
        if (c < 0)
          error(comp, key + ".components",
                fmt::format("'{}' is not a component; expected some of x, y, z", s));
        else if (std::find(p.components.begin(), p.components.end(), c) == p.components.end())
          p.components.push_back(c);
      }
    } else {
      p.components = {0, 1, 2};
    }
    std::sort(p.components.begin(), p.components.end());
    out.push_back(std::move(p));
  }
}

Manifest ManifestParser::parse(const YAML::Node& root, const fs::path& base) {
  Manifest man;
  man.file = file();
  if (!check_map(root, "", "a batch manifest",
                 {"name", "description", "stages", "mesher", "limits", "keep", "seed", "models", "sweep"}))
    return man;
  if (root["name"])
    if (auto s = text(root["name"], "name", "")) man.name = *s;
  Entry defaults;
  defaults.stages = {"check", "mesh"};
  defaults.meshers = {"tetgen"};
  common(root, "", defaults);
  read_seed(root, "", defaults.seed);

  std::vector<Entry> entries;
  const YAML::Node models = root["models"], sweep = root["sweep"];
  if (!models && !sweep)
    error(root, "",
          "expected 'models' (a list of model entries), 'sweep' (one model and its "
          "perturbations) or both");
  if (models) read_models(models, defaults, base, entries);
  if (sweep && check_map(sweep, "sweep", "a sweep",
                         {"model", "name", "set", "stages", "mesher", "limits", "keep", "perturb",
                          "amplitudes", "variants", "mesh_sizes", "seed"})) {
    man.has_sweep = true;
    entries.push_back(read_sweep(sweep, defaults, base));
  }
  if (!diagnostics().empty()) return man;

  // The rows before they are made: a bound on the work, located at the sweep.
  double rows = 0;
  for (size_t ei = 0; ei < entries.size(); ++ei) {
    const Entry& e = entries[ei];
    const bool sweeping = man.has_sweep && ei + 1 == entries.size() && !e.amplitudes.empty();
    rows += sweeping ? double(e.variants) * double(e.amplitudes.size()) *
                           double(std::max<size_t>(1, e.mesh_sizes.size()))
                     : double(std::max<size_t>(1, e.mesh_sizes.size()));
  }
  if (rows > kMaxBatchRuns) {
    error(sweep ? sweep : root, sweep ? "sweep" : "models",
          fmt::format(
              "the manifest makes {:g} runs, more than the {} a batch takes; expected at most {} (fewer "
              "variants, amplitudes or mesh sizes, or several manifests)",
              rows, kMaxBatchRuns, kMaxBatchRuns));
    return man;
  }
  for (size_t ei = 0; ei < entries.size(); ++ei)
    expand_entry(entries[ei], man.has_sweep && ei + 1 == entries.size(), *this, man);
  std::set<std::string> seen;
  for (size_t i = 0; i < man.runs.size(); ++i)
    if (seen.insert(man.runs[i].id).second) man.distinct.push_back(i);
  return man;
}

}  // namespace

std::span<const StageDef> stage_table() { return kStages; }
std::span<const std::string_view> built_meshers() { return kMeshers; }

std::string stage_folder(const StageDef& s, const std::string& mesher) {
  return s.per_mesher ? fmt::format("{}.{}", s.name, mesher) : std::string(s.name);
}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string run_id(const RunSpec& r) {
  std::string options = "sbrm-batch-run 1\nstages";
  for (const auto& s : r.stages) options += " " + s;
  options += "\nmeshers";
  for (const auto& m : r.meshers) options += " " + m;
  options += fmt::format("\ntime_s {}\nmemory_mb {}\nmodel {}\n", r.limits.time_s, r.limits.memory_mb,
                         r.model_text.size());
  return fmt::format("{:016x}", fnv1a64(r.model_text, fnv1a64(options)));
}

Manifest read_manifest(const std::string& path) {
  const std::optional<std::string> text = read_input_file(path, "manifest (YAML)");
  if (text->find_first_not_of(" \t\r\n") == std::string::npos)
    throw InvalidInput({{{path, 0, 0},
                         "",
                         "the manifest is empty; expected a YAML mapping with 'models' or 'sweep' "
                         "(see data/README.md, Batch manifests)"}});
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    throw InvalidInput(
        {{yaml_location(path, e.mark), "", fmt::format("the manifest is not valid YAML: {}", e.msg)}});
  }
  ManifestParser reader(path);
  return reader.run([&] { return reader.parse(root, fs::path(path).parent_path()); });
}

}  // namespace sbrm::app::batch
