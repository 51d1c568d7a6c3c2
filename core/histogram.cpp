#include "core/histogram.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/io/text_file.hpp"

namespace sbrm {

std::vector<double> linear_edges(double lo, double hi, int n) {
  SBRM_REQUIRE(n >= 1 && hi > lo, "histogram needs hi > lo and at least one bin");
  std::vector<double> e(n + 1);
  for (int k = 0; k <= n; ++k) e[k] = lo + (hi - lo) * k / n;
  return e;
}

Histogram make_histogram(const std::vector<double>& values, std::vector<double> edges) {
  SBRM_REQUIRE(edges.size() >= 2, "histogram needs at least two edges");
  Histogram h;
  h.edges = std::move(edges);
  h.counts.assign(h.edges.size() - 1, 0);
  const double width = (h.edges.back() - h.edges.front()) / h.counts.size();
  bool uniform = width > 0;
  for (size_t k = 0; k < h.edges.size() && uniform; ++k)
    uniform =
        std::abs(h.edges[k] - (h.edges.front() + width * k)) <= 1e-12 * std::abs(width) * h.counts.size();
  const double inv_width = uniform ? 1.0 / width : 0.0;
  for (double v : values) {
    ++h.total;
    if (std::isfinite(v) && v < h.edges.front()) {
      ++h.below;
      continue;
    }
    size_t k = h.counts.size() - 1;
    if (std::isfinite(v)) {
      if (uniform) {  // O(1) bin, checked against the edges (rounding at a bin boundary)
        double f = (v - h.edges.front()) * inv_width;
        k = f >= static_cast<double>(k) ? k : static_cast<size_t>(f);
        while (k > 0 && v < h.edges[k]) --k;
        while (k + 1 < h.counts.size() && v >= h.edges[k + 1]) ++k;
      } else {
        const auto it = std::upper_bound(h.edges.begin(), h.edges.end(), v);
        k = std::min<size_t>(static_cast<size_t>(it - h.edges.begin()) - 1, h.counts.size() - 1);
      }
    }
    ++h.counts[k];
  }
  return h;
}

void write_histogram_svg(const std::filesystem::path& path, const std::string& title,
                         const std::string& xlabel, const std::vector<HistogramSeries>& series) {
  write_histogram_svg(path, std::vector<HistogramPanel>{{title, xlabel, series}});
}

void write_histogram_svg(const std::filesystem::path& path, const std::vector<HistogramPanel>& panels) {
  SBRM_REQUIRE(!panels.empty(), "no histogram to plot");
  const double W = 640, H = 400, L = 70, R = 20, T = 40, B = 60;
  TextFile out(path);
  out.print(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n",
      W, H * panels.size());
  out.print("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
  for (size_t pi = 0; pi < panels.size(); ++pi) {
    const HistogramPanel& panel = panels[pi];
    SBRM_REQUIRE(!panel.series.empty(), "a histogram panel without series");
    out.print("<g transform=\"translate(0 {})\">\n", H * pi);
    const auto& e = panel.series[0].h.edges;
    double ymax = 0;
    for (const auto& s : panel.series)
      for (size_t k = 0; k < s.h.counts.size(); ++k)
        ymax = std::max(ymax, s.h.total ? static_cast<double>(s.h.counts[k]) / s.h.total : 0.0);
    ymax = ymax > 0 ? std::ceil(ymax * 10) / 10 : 1;
    auto X = [&](double x) { return L + (x - e.front()) / (e.back() - e.front()) * (W - L - R); };
    auto Y = [&](double y) { return H - B - y / ymax * (H - T - B); };
    out.print("<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n", W / 2,
              panel.title);
    out.print("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", L, H - B, W - R, H - B);
    out.print("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", L, T, L, H - B);
    for (int k = 0; k <= 5; ++k) {
      const double x = e.front() + (e.back() - e.front()) * k / 5, y = ymax * k / 5;
      out.print("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.3g}{}</text>\n", X(x), H - B + 16, x,
                k == 5 ? "+" : "");
      out.print("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.2g}</text>\n", L - 6, Y(y) + 4, y);
    }
    out.print("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (L + W - R) / 2, H - 18,
              panel.xlabel);
    out.print(
        "<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">fraction</text>\n",
        (T + H - B) / 2, (T + H - B) / 2);
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const auto& h = panel.series[s].h;
      const char* col = colours[s % 4];
      for (size_t k = 0; k < h.counts.size(); ++k) {
        const double f = h.total ? static_cast<double>(h.counts[k]) / h.total : 0.0;
        if (f == 0) continue;
        out.print(
            "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
            "fill-opacity=\"0.45\" stroke=\"{}\"/>\n",
            X(h.edges[k]), Y(f), X(h.edges[k + 1]) - X(h.edges[k]), Y(0) - Y(f), col, col);
      }
      out.print(
          "<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\" fill-opacity=\"0.45\" "
          "stroke=\"{}\"/>\n",
          W - R - 200, T + 18 * s, col, col);
      out.print("<text x=\"{}\" y=\"{}\">{} ({} values)</text>\n", W - R - 182, T + 18 * s + 11,
                panel.series[s].name, h.total);
    }
    out.print("</g>\n");
  }
  out.print("</svg>\n");
  out.close();
}

}  // namespace sbrm
