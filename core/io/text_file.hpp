#pragma once
/// \file text_file.hpp
/// A text file written with fmt's format strings whose every failure (cannot open, a full disk,
/// a file-size limit) is an sbrm::Error naming the file and the reason. Unlike fmt::output_file,
/// whose destructor flushes and may throw (a full disk then ended the process in
/// std::terminate), nothing here throws from a destructor: a file not close()d is incomplete and
/// the error that skipped close() is the one reported.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iterator>
#include <string>

namespace sbrm {

class TextFile {
 public:
  explicit TextFile(const std::filesystem::path& path);
  ~TextFile();
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  template <typename... T>
  void print(fmt::format_string<T...> format, T&&... args) {
    fmt::format_to(std::back_inserter(buf_), format, std::forward<T>(args)...);
    if (buf_.size() >= kFlushBytes) flush();
  }
  void write(std::string_view text) {
    buf_.append(text.data(), text.data() + text.size());
    if (buf_.size() >= kFlushBytes) flush();
  }
  void bytes(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    buf_.append(c, c + n);
    if (buf_.size() >= kFlushBytes) flush();
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  /// Writes what is buffered and closes the file; throws Error on any failure.
  void close();

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  void flush();
  [[noreturn]] void fail(const char* what, int err);
  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
  fmt::memory_buffer buf_;
};

}  // namespace sbrm
