#include "core/io/output_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.hpp"

namespace sbrm {

namespace fs = std::filesystem;

OutputDir::OutputDir(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw Error("cannot create the output folder '" + dir_.string() + "': " + ec.message());
  staging_ = dir_ / (".sbrm-staging-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw Error("cannot create the staging folder '" + staging_.string() + "': " + ec.message());
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

fs::path OutputDir::file(const std::string& name) {
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  return staging_ / name;
}

std::vector<fs::path> OutputDir::commit() {
  // report.json goes last: its presence says the rest is complete.
  std::stable_partition(names_.begin(), names_.end(),
                        [](const std::string& n) { return n != "report.json"; });
  std::vector<fs::path> out;
  for (const auto& n : names_) {
    std::error_code ec;
    const fs::path from = staging_ / n, to = dir_ / n;
    if (!fs::exists(from)) continue;
    fs::rename(from, to, ec);
    if (ec) throw Error("cannot move '" + from.string() + "' to '" + to.string() + "': " + ec.message());
    out.push_back(to);
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
  committed_ = true;
  return out;
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error("cannot write '" + path.string() + "': " + std::strerror(errno));
  f << text;
  f.close();
  if (!f) throw Error("writing '" + path.string() + "' failed (disk full?)");
}

}  // namespace sbrm
