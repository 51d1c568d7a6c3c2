#pragma once
/// \file output_dir.hpp
/// An output folder whose files appear only when the run succeeds: every file is written into a
/// staging folder inside OUT and renamed into OUT by commit(); without commit() (an error, an
/// exception) the staging folder is removed and OUT holds nothing new.

#include <filesystem>
#include <string>
#include <vector>

namespace sbrm {

class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path to write `name` to (in the staging folder); the name is remembered for commit().
  std::filesystem::path file(const std::string& name);
  /// Moves every staged file into the folder (report.json last, if staged) and removes the
  /// staging folder. Returns the final paths.
  std::vector<std::filesystem::path> commit();
  const std::filesystem::path& dir() const { return dir_; }
  /// The names staged so far, in their order.
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

/// Writes text to a file, throwing sbrm::Error (with the path and the reason) on failure.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace sbrm
