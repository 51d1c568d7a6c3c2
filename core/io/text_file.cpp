#include "core/io/text_file.hpp"

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace sbrm {

TextFile::TextFile(const std::filesystem::path& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
  if (!f_) fail("cannot write", errno);
}

TextFile::~TextFile() {
  if (f_) std::fclose(f_);
}

void TextFile::fail(const char* what, int err) {
  throw OutputError(fmt::format("{} '{}': {}", what, path_.string(), std::strerror(err ? err : EIO)));
}

void TextFile::flush() {
  if (buf_.size() == 0 || !f_) return;
  errno = 0;
  const std::size_t want = buf_.size();
  const std::size_t n = std::fwrite(buf_.data(), 1, want, f_);
  const int err = errno;
  buf_.clear();
  if (n != want || std::ferror(f_)) fail("cannot write", err);
}

void TextFile::close() {
  flush();
  errno = 0;
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fflush(f) != 0 || std::ferror(f)) {
    const int err = errno;
    std::fclose(f);
    fail("cannot write", err);
  }
  if (std::fclose(f) != 0) fail("cannot write", errno);
}

}  // namespace sbrm
