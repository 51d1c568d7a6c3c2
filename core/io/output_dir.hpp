#pragma once
/// \file output_dir.hpp
/// An output folder that sbrm shares with its user, and the record of what sbrm wrote into it.
///
/// Every file is written into a staging folder inside OUT and renamed into OUT by commit(); without
/// commit() (an error, an exception, a caught signal) the staging folder is removed and OUT holds
/// nothing new. A staging folder left by a process that is gone (SIGKILL, a crash) is removed by
/// the next run into OUT.
///
/// sbrm never deletes, moves or overwrites a file it did not write. What it wrote is recorded in
/// OUT/.sbrm-files.json (the manifest: each file's name, size and modification time, and the
/// folders sbrm made); a file counts as sbrm's only while it is in the manifest with the same size
/// and time. commit() refuses, before it changes anything, to replace a file that is not sbrm's (a
/// user's own file of the same name, or sbrm's file changed since), and removes sbrm's own files
/// of the earlier run that the new run does not write (snapshots beyond the new count, the
/// .node/.ele/.face of an earlier `--formats tetgen`). A folder of an sbrm without the manifest:
/// the names its report.json lists under "files" count as sbrm's.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sbrm {

/// The manifest file's name inside an output folder.
inline constexpr const char* kManifestName = ".sbrm-files.json";

/// What sbrm wrote into a folder. Names are relative to the folder ("mesh.vtu", "previous/mesh.vtu").
class OutputManifest {
 public:
  struct Entry {
    std::string name;
    std::uintmax_t size = 0;
    std::int64_t mtime_ns = 0;
  };
  /// The folder's manifest (empty when there is none; an unreadable one counts as none: then
  /// nothing in the folder is sbrm's). Without a manifest, the files an sbrm report.json lists.
  static OutputManifest load(const std::filesystem::path& dir);
  /// Writes it atomically (a temporary file renamed over the manifest); throws Error on failure.
  void save(const std::filesystem::path& dir) const;

  /// The file dir/name is sbrm's: recorded, and its size and time are a recorded pair.
  bool owns(const std::filesystem::path& dir, const std::string& name) const;
  /// The folder dir/name was made by sbrm.
  bool owns_folder(const std::string& name) const;
  /// Records dir/name as it is on disk now (a second pair for a name already recorded when `keep`).
  void record(const std::filesystem::path& dir, const std::string& name, bool keep = false);
  void record_folder(const std::string& name);
  /// Forgets a name (and, for a folder, every name below it).
  void forget(const std::string& name);
  /// The recorded names (each once), in their order.
  std::vector<std::string> names() const;

 private:
  std::vector<Entry> entries_;
  std::vector<std::string> folders_;
};

class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path to write `name` to (in the staging folder); the name is remembered for commit().
  std::filesystem::path file(const std::string& name);
  /// Moves every staged file into the folder (report.json last, if staged), removes sbrm's own
  /// files of the earlier run that this run did not write, and removes the staging folder.
  /// Throws Error, before changing anything in the folder, when a staged name would replace a
  /// file that is not sbrm's. Returns the final paths.
  std::vector<std::filesystem::path> commit();
  const std::filesystem::path& dir() const { return dir_; }
  /// The names staged so far, in their order.
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

/// Removes the staging folders of the OutputDirs alive in this process (a stop signal's handler
/// calls it, from a thread of its own; a commit in progress finishes first).
void remove_live_staging() noexcept;

/// Writes text to a file, throwing sbrm::Error (with the path and the reason) on failure.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// A successful run's results in `dir` moved to a folder of sbrm's inside it (`previous/`; when the
/// user has a folder of that name, `previous-2/`, `previous-3/`, ...), replacing sbrm's own files
/// of an earlier such move. Only sbrm's own files move, report.json last; the manifest follows.
/// Nothing happens when dir/report.json is not sbrm's or not a successful report. Returns the
/// folder and the names moved (folder empty: nothing moved).
struct MovedAside {
  std::string folder;
  std::vector<std::string> files;
};
MovedAside move_results_aside(const std::filesystem::path& dir);
/// The folder move_results_aside would use now ("" when it would move nothing).
std::string results_aside_folder(const std::filesystem::path& dir);

/// Removes dir/report.json when it is sbrm's and says ok (a failure that could not write its own
/// report then leaves nothing that looks like success). Never throws.
void withdraw_success_report(const std::filesystem::path& dir) noexcept;

}  // namespace sbrm
