#pragma once
/// \file summary.hpp
/// OUT/summary.csv and OUT/summary.json of a batch: one row per manifest row with its run's
/// status, message and key figures, and a roll-up (counts per status, quality distributions of
/// the meshed runs, and for a sweep the failures per amplitude with their reasons). Built from
/// the runs' result.json files only, so `--gather` after a Slurm array gives the same summary.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/batch/manifest.hpp"

namespace sbrm::app::batch {

/// Columns whose values are wall times (they differ between two runs of the same batch).
inline constexpr const char* kTimingColumns[] = {"check_s", "mesh_s", "tetgen_s", "total_s"};

/// Reads every run's result.json, writes OUT/summary.csv and OUT/summary.json (each to a
/// temporary name, then renamed) and returns the summary.
nlohmann::ordered_json write_summaries(const Manifest& m, const std::filesystem::path& out);

/// The human roll-up for stdout.
std::string summary_text(const nlohmann::ordered_json& summary, const std::filesystem::path& out);

}  // namespace sbrm::app::batch
