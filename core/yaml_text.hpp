#pragma once
/// \file yaml_text.hpp
/// Wording shared by the readers of YAML files (the model, the batch manifest): what a node is,
/// in words, and lists joined for messages.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace sbrm {

/// "nothing (null)", "the value 'x'", "a list of 3 items", "a mapping".
std::string yaml_kind(const YAML::Node& n);

/// The items separated by `sep`.
std::string join(const std::vector<std::string>& items, const char* sep = ", ");

}  // namespace sbrm
