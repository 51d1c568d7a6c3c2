#pragma once
/// \file histogram.hpp
/// Histograms of mesh-quality values and their SVG plot (overlaid series).

#include <filesystem>
#include <string>
#include <vector>

namespace sbrm {

struct Histogram {
  std::vector<double> edges;   ///< bin edges, increasing; bin k is [edges[k], edges[k+1])
  std::vector<size_t> counts;  ///< size edges.size() - 1; values above the last edge go in the last bin
  size_t below = 0;            ///< values below the first edge
  size_t total = 0;
};

/// Histogram of values on the given edges (at least two). Non-finite values count as above.
Histogram make_histogram(const std::vector<double>& values, std::vector<double> edges);

/// Equally spaced edges from lo to hi in n bins.
std::vector<double> linear_edges(double lo, double hi, int n);

struct HistogramSeries {
  std::string name;
  Histogram h;
};

struct HistogramPanel {
  std::string title, xlabel;
  std::vector<HistogramSeries> series;
};

/// Overlaid histograms as fractions of each series' total, with axis labels; one panel.
void write_histogram_svg(const std::filesystem::path& path, const std::string& title,
                         const std::string& xlabel, const std::vector<HistogramSeries>& series);
/// Several panels stacked vertically in one SVG.
void write_histogram_svg(const std::filesystem::path& path, const std::vector<HistogramPanel>& panels);

}  // namespace sbrm
