#pragma once
/// \file model_writer.hpp
/// A model file of the model sbrm works on: its crossings resolved (meshing/intersections.hpp),
/// the derived curves and the cut patches written out as the explicit curves and patches a user
/// would have drawn by hand (`sbrm build MODEL --write-model FILE`). Read back, it gives the same
/// curves and patches in the same order, hence the same PLC and mesh.

#include <string>

#include "core/model.hpp"

namespace sbrm {

/// The YAML text: `original_text` (the file the model was read from) with its `curves` and
/// `patches` replaced by the model's (each curve and patch sbrm did not change keeps its node as
/// written, fit points and descriptions included) and its `intersections` rules left out;
/// everything else as written. Numbers are written so that they read back to the same doubles.
std::string resolved_model_yaml(const Model& m, const std::string& original_text);

}  // namespace sbrm
