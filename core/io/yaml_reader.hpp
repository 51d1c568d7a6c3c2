#pragma once
/// \file yaml_reader.hpp
/// What the readers of YAML files share (the model: core/model_parser*.cpp; the batch manifest:
/// apps/batch/manifest.cpp): file:line:column locations from yaml-cpp's marks, every problem
/// collected as a Diagnostic (not just the first), typed readers that say what they expected and
/// what they found, mappings checked for unknown and repeated keys with the nearest valid key as
/// a suggestion, and the wording of nodes and lists in messages.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace sbrm {

/// "nothing (null)", "the value 'x'", "a list of 3 items", "a mapping".
std::string yaml_kind(const YAML::Node& n);

/// The items separated by `sep`.
std::string join(const std::vector<std::string>& items, const char* sep = ", ");

/// The candidate nearest to `word` (optimal string alignment distance: insertions, deletions,
/// substitutions and adjacent transpositions, so "contorl" is one edit from "control") when it is
/// close enough to be a plausible typo, else "". Bounded work: words and candidates longer than
/// 64 characters get no suggestion, and each distance is computed only within the band of a
/// plausible typo (O(64 x 43) per candidate).
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

/// The text as a number: all of it a finite decimal, or a fraction a/b of two finite decimals with
/// b != 0 (as in the NURBS Toolbox scripts); std::nullopt for any other text. The manifest's
/// numbers and the coordinates a sweep moves.
std::optional<double> parse_fraction(const std::string& text);

/// The whole file, or std::nullopt when it cannot be opened.
std::optional<std::string> read_text_file(const std::string& path);

/// The largest input file sbrm reads whole (a model, a manifest, a mesh file) [bytes].
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 30;
/// An input file of the user's, in bounded time and memory: it must be a regular file (a FIFO,
/// a device such as /dev/zero, a directory or a socket is refused before it is opened, so nothing
/// waits on a pipe or reads without end) of at most `max_bytes`. Throws InvalidInput naming the
/// file, what it is and what was expected; `what` names the input ("model file", "manifest").
void check_input_file(const std::string& path, const char* what, std::uintmax_t max_bytes = kMaxInputBytes);
/// check_input_file, then the whole file (at most max_bytes are ever read).
std::string read_input_file(const std::string& path, const char* what,
                            std::uintmax_t max_bytes = kMaxInputBytes);

/// file:line:column (1-based) of a yaml-cpp mark.
SourceLocation yaml_location(const std::string& file, const YAML::Mark& mark);

/// A reader of one YAML document: the readers of the model and of the manifest derive from it.
/// Every typed reader reports its problem (and returns std::nullopt) instead of throwing; run()
/// throws InvalidInput with all of them at the end.
///
/// `name` says what a message is about, `what` names the value inside the message: a message
/// reads "name: what: expected a number, found a list of 2 items" (without "what: " when `what`
/// is empty).
class YamlReader {
 public:
  /// How a message names what it is about.
  enum class Naming {
    /// `name` is an object of the file ("curve 'c1'"); a message about one of its keys names the
    /// object and says the key in the message (the model).
    Objects,
    /// `name` is a dotted key path ("sweep.seed": the message is about "key 'sweep.seed'"); a
    /// message about one key of a mapping names that key's path (the manifest).
    KeyPaths,
  };

  explicit YamlReader(std::string file, Naming naming = Naming::Objects)
      : file_(std::move(file)), naming_(naming) {}

  const std::string& file() const { return file_; }
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }

  /// Where n is; line and column 0 when n is not defined or has no mark.
  SourceLocation loc(const YAML::Node& n) const;
  void error(const SourceLocation& where, const std::string& name, const std::string& message);
  void error(const YAML::Node& n, const std::string& name, const std::string& message);

  /// "a.b" (or "b" when parent is empty): the path of a key below a key path.
  static std::string key_path(const std::string& parent, const std::string& key);

  /// Checks that n is a mapping (else reports it, expected `what`, and returns false) with only
  /// the given keys, each at most once (reports the others and returns true).
  bool check_map(const YAML::Node& n, const std::string& name, const std::string& what,
                 const std::vector<std::string>& keys);
  /// A required child; reports its absence (or null) at the parent, with what it should be.
  YAML::Node need(const YAML::Node& parent, const char* key, const std::string& name,
                  const std::string& expected);

  /// A finite number or a fraction a/b; NaN, infinities and other texts are reported each in
  /// their own words.
  std::optional<double> number(const YAML::Node& n, const std::string& name, const std::string& what);
  /// A number as parse_fraction() reads it; one message for any text that is not.
  std::optional<double> finite_number(const YAML::Node& n, const std::string& name, const std::string& what);
  /// A whole number (of magnitude up to 1e9) written as a number().
  std::optional<int> integer(const YAML::Node& n, const std::string& name, const std::string& what);
  /// A non-empty scalar.
  std::optional<std::string> text(const YAML::Node& n, const std::string& name, const std::string& what);
  /// One of the options; a misspelt one gets the nearest option as a suggestion.
  std::optional<std::string> choice(const YAML::Node& n, const std::string& name, const std::string& what,
                                    const std::vector<std::string>& options);
  /// [x, y, z].
  std::optional<Vec3> point(const YAML::Node& n, const std::string& name, const std::string& what);
  /// [[x, y, z], ...] of at least min_count points; `what` is plural ("control points").
  std::optional<std::vector<Vec3>> points(const YAML::Node& n, const std::string& name,
                                          const std::string& what, size_t min_count);
  /// [a, b, ...] (possibly empty).
  std::optional<std::vector<double>> numbers(const YAML::Node& n, const std::string& name,
                                             const std::string& what);
  /// [min, max] with min < max.
  std::optional<std::array<double, 2>> range(const YAML::Node& n, const std::string& name,
                                             const std::string& what);

  /// An optional key's number(), stored in target when it is one; returns it.
  std::optional<double> optional_number(const YAML::Node& parent, const char* key, const std::string& name,
                                        double& target);
  /// An optional key whose number must be positive ("KEY V UNIT must be positive").
  void positive_number(const YAML::Node& parent, const char* key, const std::string& name, double& target,
                       const char* unit);
  /// An optional key that is true or false.
  void flag(const YAML::Node& parent, const char* key, const std::string& name, bool& target);

  /// Runs read() (the walk over the document) and returns its result. An exception yaml-cpp
  /// throws inside (a node it cannot read) becomes the problem "unreadable entry: ..."; when
  /// there are problems, throws InvalidInput carrying all of them.
  template <class F>
  auto run(F&& read) -> decltype(read()) {
    decltype(read()) result{};
    try {
      result = read();
    } catch (const YAML::Exception& e) {
      error(yaml_location(file_, e.mark), "", "unreadable entry: " + e.msg);
    }
    if (!diags_.empty()) throw InvalidInput(std::move(diags_));
    return result;
  }

 private:
  std::string subject(const std::string& name) const;
  // A number is a scalar: else reports what n is and returns false.
  bool number_node(const YAML::Node& n, const std::string& name, const std::string& what);

  std::string file_;
  Naming naming_;
  std::vector<Diagnostic> diags_;
};

}  // namespace sbrm
