#pragma once
/// \file manifest.hpp
/// The manifest of `sbrm batch` (format: data/README.md, "Batch manifests"): models, or one model
/// plus a sweep of seeded random perturbations of named curves, mesh-size series, the mesher and
/// the stages; read and validated with file:line:column messages, expanded into one RunSpec per
/// row of the summary. Each run is identified by a content hash of its model file (after the
/// perturbation) and its options, so identical runs share one result and a rerun skips them.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sbrm::app::batch {

/// The most runs one manifest may make (rows: models, and a sweep's variants x amplitudes x mesh sizes).
inline constexpr int kMaxBatchRuns = 100000;
/// The smallest memory limit (limits.memory, MiB) under which an sbrm worker can start at all.
inline constexpr double kMinWorkerMemoryMb = 64;
/// The most runs at a time (-j).
inline constexpr int kMaxBatchJobs = 256;

/// A stage of a run: one sbrm subcommand in its own worker process. Adding a subcommand to the
/// batch (`compare`, `mesh --mesher cgal`) is one entry of stage_table() or built_meshers().
struct StageDef {
  const char* name;   ///< name in the manifest's `stages` list
  bool per_mesher;    ///< runs once per mesher (folder NAME.MESHER), else once (folder NAME)
  const char* needs;  ///< a stage that must run before it (nullptr: none)
  /// The worker's arguments after the program name; paths are relative to the run folder.
  std::vector<std::string> (*args)(const std::string& mesher);
};

/// The stages in the order they run.
std::span<const StageDef> stage_table();
/// The meshers this build of sbrm has (`mesh --mesher NAME`).
std::span<const std::string_view> built_meshers();
/// The folder of a stage's output inside the run folder ("check", "mesh.tetgen").
std::string stage_folder(const StageDef& s, const std::string& mesher);

struct Limits {
  double time_s = 3600;     ///< wall time of one run, all its stages [s]
  double memory_mb = 8192;  ///< address space of each worker process (RLIMIT_AS) [MiB]; 0 = none
};

struct RunSpec {
  size_t index = 0;                 ///< row in the manifest's order
  std::string label;                ///< the entry's name, with amplitude/variant/size for sweeps
  std::string model;                ///< the model file as the manifest names it
  std::optional<double> amplitude;  ///< sweep: perturbation amplitude [m]
  std::optional<int> variant;       ///< sweep: variant (seed of the random offsets)
  std::optional<double> mesh_size;  ///< sweep: mesh.target_edge_length [m]
  std::vector<std::string> stages;  ///< in stage_table() order
  std::vector<std::string> meshers;
  Limits limits;
  bool keep_reports_only = false;  ///< `keep: reports`: the mesh files are deleted once the run ends
  std::string model_text;          ///< the bytes of RUN/model.yaml
  bool generated = false;          ///< model_text was re-emitted (perturbed or overridden)
  std::string id;                  ///< content hash: 16 hex digits
};

struct Manifest {
  std::string file;  ///< as given on the command line
  std::string name;
  bool has_sweep = false;
  std::vector<RunSpec> runs;  ///< one per summary row, in manifest order
  /// Indices into runs of the distinct runs (first row of each id), in manifest order: the
  /// units of work (`--task i` runs distinct[i]).
  std::vector<size_t> distinct;
};

/// Reads, validates and expands a manifest. Throws InvalidInput with every problem found, each
/// with the manifest's file:line:column and the key.
Manifest read_manifest(const std::string& path);

/// FNV-1a, 64 bits.
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 14695981039346656037ull);

/// The content identity of a run (16 hex digits): its model bytes, stages, meshers and limits.
std::string run_id(const RunSpec& r);

}  // namespace sbrm::app::batch
