#include "core/io/output_dir.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"

namespace sbrm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingPrefix = ".sbrm-staging-";
constexpr const char* kStagingMarker = ".sbrm-staging";  // inside a staging folder: made by sbrm

// The staging folders of the OutputDirs alive in this process; the mutex also holds off a stop
// signal's cleanup while a commit renames.
std::mutex g_live_mutex;
std::vector<fs::path> g_live;

bool stat_of(const fs::path& p, std::uintmax_t& size, std::int64_t& mtime_ns) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  size = static_cast<std::uintmax_t>(st.st_size);
  mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return true;
}

std::string read_small_file(const fs::path& p, std::size_t max_bytes) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::string s(max_bytes + 1, '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s.size() > max_bytes ? std::string() : s;
}

// A report.json of sbrm's: an object with "sbrm_version"; its "ok".
std::optional<nlohmann::json> sbrm_report(const fs::path& p) {
  const std::string text = read_small_file(p, 64u << 20);
  if (text.empty()) return std::nullopt;
  try {
    auto j = nlohmann::json::parse(text);
    if (j.is_object() && j.contains("sbrm_version")) return j;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

bool plain_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos;
}

// A relative path of plain components ("previous/mesh.vtu"), never leaving the folder.
bool inside_name(const std::string& n) {
  if (n.empty() || n.front() == '/') return false;
  std::stringstream ss(n);
  for (std::string part; std::getline(ss, part, '/');)
    if (!plain_name(part)) return false;
  return true;
}

// Staging folders of processes that are gone: made by sbrm (the marker), their pid not alive.
void remove_stale_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(kStagingPrefix, 0) != 0) continue;
    const std::string pid_s = n.substr(std::strlen(kStagingPrefix));
    if (pid_s.empty() || pid_s.find_first_not_of("0123456789") != std::string::npos || pid_s.size() > 9)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_s));
    if (pid == ::getpid()) continue;
    if (!fs::is_regular_file(e.path() / kStagingMarker, ec)) continue;
    if (::kill(pid, 0) == 0 || errno == EPERM) continue;  // its process still runs
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace

// ---- the manifest -------------------------------------------------------------------------------

OutputManifest OutputManifest::load(const fs::path& dir) {
  OutputManifest m;
  const fs::path file = dir / kManifestName;
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) {
    try {
      const auto j = nlohmann::json::parse(read_small_file(file, 64u << 20));
      for (const auto& e : j.at("files"))
        if (inside_name(e.at("name").get<std::string>()))
          m.entries_.push_back({e.at("name").get<std::string>(), e.at("size").get<std::uintmax_t>(),
                                e.at("mtime_ns").get<std::int64_t>()});
      for (const auto& f : j.value("folders", nlohmann::json::array()))
        if (inside_name(f.get<std::string>())) m.folders_.push_back(f.get<std::string>());
    } catch (const std::exception&) {
      return {};  // not a manifest of ours: nothing in the folder is sbrm's
    }
    return m;
  }
  // An sbrm before the manifest: the files its report.json lists, as they are now.
  if (auto r = sbrm_report(dir / "report.json")) {
    if (r->contains("files") && (*r)["files"].is_array())
      for (const auto& f : (*r)["files"])
        if (f.is_string() && plain_name(f.get<std::string>())) m.record(dir, f.get<std::string>());
    m.record(dir, "report.json");
  }
  return m;
}

void OutputManifest::save(const fs::path& dir) const {
  nlohmann::ordered_json j;
  j["about"] = "the files sbrm wrote into this folder (sbrm replaces or removes only these)";
  j["files"] = nlohmann::ordered_json::array();
  for (const auto& e : entries_)
    j["files"].push_back({{"name", e.name}, {"size", e.size}, {"mtime_ns", e.mtime_ns}});
  j["folders"] = folders_;
  const fs::path tmp = dir / (std::string(kManifestName) + ".tmp"), file = dir / kManifestName;
  write_text_file(tmp, j.dump(1) + "\n");
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw OutputError("cannot write '" + file.string() + "': " + ec.message());
}

bool OutputManifest::owns(const fs::path& dir, const std::string& name) const {
  std::uintmax_t size = 0;
  std::int64_t mtime = 0;
  if (!stat_of(dir / name, size, mtime)) return false;
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.name == name && e.size == size && e.mtime_ns == mtime; });
}

bool OutputManifest::owns_folder(const std::string& name) const {
  return std::find(folders_.begin(), folders_.end(), name) != folders_.end();
}

void OutputManifest::record(const fs::path& dir, const std::string& name, bool keep) {
  Entry e{name};
  if (!stat_of(dir / name, e.size, e.mtime_ns)) return;
  if (!keep)
    entries_.erase(
        std::remove_if(entries_.begin(), entries_.end(), [&](const Entry& x) { return x.name == name; }),
        entries_.end());
  entries_.push_back(e);
}

void OutputManifest::record_folder(const std::string& name) {
  if (!owns_folder(name)) folders_.push_back(name);
}

void OutputManifest::forget(const std::string& name) {
  const std::string below = name + "/";
  entries_.erase(
      std::remove_if(entries_.begin(), entries_.end(),
                     [&](const Entry& x) { return x.name == name || x.name.rfind(below, 0) == 0; }),
      entries_.end());
  folders_.erase(std::remove_if(folders_.begin(), folders_.end(),
                                [&](const std::string& f) { return f == name || f.rfind(below, 0) == 0; }),
                 folders_.end());
}

std::vector<std::string> OutputManifest::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_)
    if (std::find(out.begin(), out.end(), e.name) == out.end()) out.push_back(e.name);
  return out;
}

// ---- the staged output folder -------------------------------------------------------------------

OutputDir::OutputDir(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw OutputError("cannot create the output folder '" + dir_.string() +
                      "': " + (ec ? ec.message() : std::string("a file of that name is in the way")));
  remove_stale_staging(dir_);
  staging_ = dir_ / (kStagingPrefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw OutputError("cannot create the staging folder '" + staging_.string() + "': " + ec.message());
  {
    std::lock_guard<std::mutex> lock(g_live_mutex);
    g_live.push_back(staging_);
  }
  try {
    write_text_file(staging_ / kStagingMarker, "a staging folder of sbrm; removed when its run ends\n");
  } catch (...) {
    fs::remove_all(staging_, ec);
    std::lock_guard<std::mutex> lock(g_live_mutex);
    g_live.pop_back();
    throw;
  }
}

OutputDir::~OutputDir() {
  std::lock_guard<std::mutex> lock(g_live_mutex);
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  g_live.erase(std::remove(g_live.begin(), g_live.end(), staging_), g_live.end());
}

fs::path OutputDir::file(const std::string& name) {
  if (!plain_name(name) || name == kManifestName || name.rfind(kStagingPrefix, 0) == 0)
    throw Error("internal: '" + name + "' is not a name sbrm may write into an output folder");
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  return staging_ / name;
}

std::vector<fs::path> OutputDir::commit() {
  // report.json goes last: its presence says the rest is complete.
  std::stable_partition(names_.begin(), names_.end(),
                        [](const std::string& n) { return n != "report.json"; });
  std::vector<std::string> staged;
  std::error_code ec;
  for (const auto& n : names_)
    if (fs::exists(staging_ / n, ec)) staged.push_back(n);
  OutputManifest manifest = OutputManifest::load(dir_);
  // Nothing changes in the folder until every name is known to be free or sbrm's own.
  for (const auto& n : staged) {
    const fs::path to = dir_ / n;
    if (!fs::exists(fs::symlink_status(to, ec))) continue;
    if (manifest.owns(dir_, n)) continue;
    const std::vector<std::string> known = manifest.names();
    const bool recorded = std::find(known.begin(), known.end(), n) != known.end();
    throw OutputError(fmt::format(
        "'{}' is in the way: {}; sbrm never replaces a file it did not write. Move it, or choose another "
        "output folder (-o); nothing was changed in '{}'",
        to.string(),
        recorded ? "it was changed after sbrm wrote it (its size or time differ from " +
                       std::string(kManifestName) + ")"
                 : "it is not a file sbrm wrote there (not in " + std::string(kManifestName) + ")",
        dir_.string()));
  }
  // sbrm's own files of the earlier run that this run does not write (in the folder itself).
  std::vector<std::string> stale;
  for (const auto& n : manifest.names())
    if (n.find('/') == std::string::npos && std::find(staged.begin(), staged.end(), n) == staged.end() &&
        manifest.owns(dir_, n))
      stale.push_back(n);
  std::lock_guard<std::mutex> lock(g_live_mutex);
  // The manifest first, with both the old and the new version of every name, so that an
  // interruption anywhere below leaves every file of ours recognisable.
  for (const auto& n : staged) manifest.record(staging_, n, /*keep=*/true);
  // (recorded with the staging folder's stat: a rename keeps size and time; the names are the final ones)
  manifest.save(dir_);
  for (const auto& n : stale) {
    fs::remove(dir_ / n, ec);
    manifest.forget(n);
  }
  std::vector<fs::path> out;
  for (const auto& n : staged) {
    const fs::path from = staging_ / n, to = dir_ / n;
    fs::rename(from, to, ec);
    if (ec)
      throw OutputError("cannot move '" + from.string() + "' to '" + to.string() + "': " + ec.message());
    out.push_back(to);
  }
  for (const auto& n : staged) manifest.record(dir_, n);
  try {
    manifest.save(dir_);
  } catch (const std::exception&) {
    // the manifest of the step before stays: it records these files too
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
  return out;
}

void remove_live_staging() noexcept {
  std::lock_guard<std::mutex> lock(g_live_mutex);
  for (const auto& p : g_live) {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw OutputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  f << text;
  f.close();
  if (!f) throw OutputError("cannot write '" + path.string() + "': " + std::strerror(errno ? errno : EIO));
}

// ---- a failed run's earlier results -------------------------------------------------------------

std::string results_aside_folder(const fs::path& dir) {
  const OutputManifest manifest = OutputManifest::load(dir);
  if (!manifest.owns(dir, "report.json")) return {};
  const auto report = sbrm_report(dir / "report.json");
  if (!report || report->value("ok", false) != true) return {};
  // previous/, or the first previous-N/ that is free or sbrm's.
  std::error_code ec;
  std::string folder = "previous";
  for (int k = 2; fs::exists(fs::symlink_status(dir / folder, ec)) && !manifest.owns_folder(folder); ++k) {
    if (k > 99) return {};
    folder = "previous-" + std::to_string(k);
  }
  return folder;
}

MovedAside move_results_aside(const fs::path& dir) {
  MovedAside moved;
  const std::string folder = results_aside_folder(dir);
  if (folder.empty()) return moved;
  OutputManifest manifest = OutputManifest::load(dir);
  std::error_code ec;
  // sbrm's own files of an earlier move go; anything else in the folder stays.
  const std::string below = folder + "/";
  for (const auto& n : manifest.names())
    if (n.rfind(below, 0) == 0 && manifest.owns(dir, n)) fs::remove(dir / n, ec);
  manifest.forget(folder);
  fs::create_directories(dir / folder, ec);
  if (ec)
    throw OutputError("cannot create '" + (dir / folder).string() +
                      "' for the earlier results: " + ec.message());
  manifest.record_folder(folder);
  std::vector<std::string> names;
  for (const auto& n : manifest.names())
    if (n.find('/') == std::string::npos && n != "report.json" && manifest.owns(dir, n)) names.push_back(n);
  names.push_back("report.json");
  for (const auto& n : names) {
    const fs::path to = dir / folder / n;
    if (fs::exists(fs::symlink_status(to, ec))) continue;  // a user's file in the folder: left alone
    fs::rename(dir / n, to, ec);
    if (ec) throw OutputError("cannot move '" + (dir / n).string() + "' aside: " + ec.message());
    manifest.forget(n);
    manifest.record(dir, below + n);
    moved.files.push_back(n);
  }
  manifest.save(dir);
  moved.folder = folder;
  return moved;
}

void withdraw_success_report(const fs::path& dir) noexcept {
  try {
    const OutputManifest manifest = OutputManifest::load(dir);
    if (!manifest.owns(dir, "report.json")) return;
    const auto report = sbrm_report(dir / "report.json");
    if (!report || report->value("ok", false) != true) return;
    std::error_code ec;
    fs::remove(dir / "report.json", ec);
  } catch (...) {
  }
}

}  // namespace sbrm
