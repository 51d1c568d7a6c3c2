#pragma once
/// \file sweep.hpp
/// Inside the manifest reader (apps/batch/manifest.cpp): what one entry of a manifest says, and
/// its expansion into runs. An entry of `models` is one run; the sweep is one run per (amplitude,
/// variant, mesh size), its model's curves moved by seeded random offsets, its mesh size and its
/// overridden keys set, and the model re-emitted.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "apps/batch/manifest.hpp"
#include "core/io/yaml_reader.hpp"

namespace sbrm::app::batch {

/// One item of the sweep's `perturb`: curves and the components of their points that move.
struct Perturb {
  std::vector<std::string> curves;
  std::vector<YAML::Node> curve_nodes;  ///< the manifest's entries, for messages
  std::vector<int> components;          ///< 0 x, 1 y, 2 z
};

/// What one manifest entry (models[i] or the sweep) says.
struct Entry {
  YAML::Node node;
  std::string model;                 ///< as written
  std::filesystem::path model_path;  ///< resolved against the manifest's folder
  std::string name;
  std::vector<std::string> stages, meshers;
  Limits limits;
  bool keep_reports_only = false;
  std::vector<std::pair<std::string, YAML::Node>> set;  ///< dotted key -> value
  // sweep only
  std::vector<Perturb> perturb;
  std::vector<double> amplitudes, mesh_sizes;
  int variants = 1;
  std::uint64_t seed = 1;
};

/// Appends the runs of an entry to man.runs (with their index and id). Problems of its model (not
/// a YAML mapping, a curve to move that is not there or has no interior points to move, a key
/// that cannot be set) are reported to `reader`, and the entry then gives no run.
void expand_entry(const Entry& e, bool is_sweep, YamlReader& reader, Manifest& man);

}  // namespace sbrm::app::batch
