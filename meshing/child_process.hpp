#pragma once
/// \file child_process.hpp
/// Runs a mesher call in a forked child process: an abort(), a crash or a hang inside TetGen or
/// CGAL then becomes an error of ours, and a run that exceeds its time limit is stopped. The
/// child sends its result back through a pipe as a byte string (Writer/Reader below); what it
/// prints goes to a temporary file whose last lines the parent keeps.

#include <cstddef>
#include <cstring>
#include <functional>
#include <string>

#include "core/error.hpp"

namespace sbrm {

/// Writes raw values to the pipe (in the child).
struct PipeWriter {
  int fd;
  bool ok = true;
  void bytes(const void* p, std::size_t n);
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

/// Reads the child's message back (in the parent).
struct PipeReader {
  const std::string& s;
  std::size_t pos = 0;
  void bytes(void* p, std::size_t n) {
    SBRM_CHECK(pos + n <= s.size(), "truncated message from the mesher process");
    std::memcpy(p, s.data() + pos, n);
    pos += n;
  }
  template <class T>
  T value() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
};

struct ChildRun {
  std::string message;     ///< everything the child wrote to the pipe
  bool timed_out = false;  ///< killed at the time limit
  int signal = 0;          ///< the signal that ended the child, 0 if it exited
  int exit_status = 0;
  double seconds = 0;      ///< wall time
  double peak_rss_mb = 0;  ///< peak resident memory of the child [MiB]
  std::string printed;     ///< the last ~600 bytes the child printed, on one line
};

/// Forks; the child runs body(writer) with stdout/stderr redirected and ends with _exit(0); the
/// parent collects the message, killing the child after time_limit_s seconds. Throws
/// MeshingFailed (naming `what`) only when the process cannot be started.
ChildRun run_in_child(const std::function<void(PipeWriter&)>& body, double time_limit_s, const char* what);

}  // namespace sbrm
