#pragma once
/// \file box_sides.hpp
/// The four vertical sides of the model's box: their numbers (0 x = min, 1 x = max, 2 y = min,
/// 3 y = max) and the names the model file (simulation boundaries), the surface mesh and the
/// reports give them.

#include <array>
#include <optional>
#include <string_view>

namespace sbrm {

/// The names of the sides 0..3.
inline constexpr std::array<const char*, 4> kSideNames = {"side_xmin", "side_xmax", "side_ymin", "side_ymax"};

/// "side_xmin", "side_xmax", "side_ymin", "side_ymax" for side 0..3.
const char* side_name(int side);

/// The number of the side called `name`; std::nullopt for any other name.
std::optional<int> side_index(std::string_view name);

}  // namespace sbrm
