#include "core/box_sides.hpp"

namespace sbrm {

const char* side_name(int side) { return kSideNames[side]; }

std::optional<int> side_index(std::string_view name) {
  for (int s = 0; s < static_cast<int>(kSideNames.size()); ++s)
    if (name == kSideNames[s]) return s;
  return std::nullopt;
}

}  // namespace sbrm
