#pragma once
/// \file run_page.hpp
/// OUT/index.html: one self-contained page per run (no script, no network, the pictures inline) with
/// the one-screen summary, the pictures and histograms, the tables of the report and a link to every
/// file; and the pages of sbrm compare and sbrm batch.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sbrm::app {

/// A picture on a page: its SVG text (inlined) and the file it is also written to.
struct PagePicture {
  std::string caption, file, svg;
};

/// The page of sbrm build, mesh, simulate and run: `report` is report.json as written, `summary` the
/// text the command prints, `files` every file of the folder (linked).
std::string run_page(const nlohmann::ordered_json& report, const std::string& summary,
                     const std::vector<PagePicture>& pictures, const std::vector<std::string>& files);
/// The page of sbrm compare: compare.json's meshers side by side, the pictures (the sections of each
/// mesher's mesh, the histograms).
std::string compare_page(const nlohmann::ordered_json& compare, const std::string& summary,
                         const std::vector<PagePicture>& pictures, const std::vector<std::string>& files);
/// The page of sbrm batch: the status counts, the failures per amplitude, the quality distributions
/// (summary.json) and a row per run linking its page (`out`: the batch folder, to find the pages).
std::string batch_page(const nlohmann::ordered_json& summary, const std::filesystem::path& out);

/// The text an SVG file holds, for a page ("" when it cannot be read).
std::string read_svg(const std::filesystem::path& p);

}  // namespace sbrm::app
