#include "meshing/face_labels.hpp"

#include <algorithm>
#include <unordered_map>
#include <utility>

#include "core/error.hpp"

namespace sbrm {

namespace {

struct PairHash {
  std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& e) const {
    return std::hash<std::int64_t>()(e.first * 0x9E3779B97F4A7C15LL ^ e.second);
  }
};

}  // namespace

FaceLabelSpread spread_face_labels(const std::vector<std::array<std::int64_t, 3>>& faces,
                                   const std::vector<std::array<int, 2>>& sides, std::vector<int>& labels) {
  SBRM_REQUIRE(faces.size() == sides.size() && faces.size() == labels.size(),
               "spread_face_labels: faces, sides and labels differ in number");
  std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<std::size_t>, PairHash> edge_faces;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  FaceLabelSpread r;
  std::vector<std::size_t> todo;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (labels[f] != kUnlabelled) todo.push_back(f);
  while (!todo.empty()) {
    const std::size_t f = todo.back();
    todo.pop_back();
    for (int k = 0; k < 3; ++k) {
      const std::int64_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      for (std::size_t g : edge_faces[{std::min(a, b), std::max(a, b)}])
        if (labels[g] == kUnlabelled && sides[g] == sides[f]) {
          labels[g] = labels[f];
          ++r.labelled_by_neighbours;
          todo.push_back(g);
        }
    }
  }
  r.unlabelled = std::count(labels.begin(), labels.end(), kUnlabelled);
  return r;
}

}  // namespace sbrm
