#pragma once
/// \file child_process.hpp
/// Runs a mesher call in a forked child process: an abort(), a crash or a hang inside TetGen or
/// CGAL then becomes an error of ours, and a run that exceeds its time limit is stopped. The
/// child sends its result back through a pipe as a byte string (Writer/Reader below); what it
/// prints goes to a temporary file whose last lines the parent keeps.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/tet_mesh.hpp"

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

// The one message a mesher child sends back: a mesh, or a failure. Every integer has a fixed width
// (int32 indices, int64 counts), so both meshers use the same frame:
//   int32 0, mesh: int64 np, 3np float64; int64 nt, 4nt int32, nt int32 regions; int64 nf, 3nf int32,
//                  nf int32 surfaces; np int32 point wells; int64 nc, nc int64 counts
//   int32 1, failure: int32 kind (FailureKind), int32 code, int64 length, the message's bytes

/// Sends the mesh (points, tets, tet_region, faces, face_surface, point_well; the names stay
/// with the parent) and the backend's own figures (`counts`).
void send_mesh(PipeWriter& w, const TetMesh& mesh, const std::vector<std::int64_t>& counts = {});
/// The failure frame as bytes: written as it is by send_failure, or kept ready for a signal
/// handler that may not allocate.
std::string encode_failure(FailureKind kind, int code, std::string_view message);
void send_failure(PipeWriter& w, FailureKind kind, int code, std::string_view message);

/// What the parent received.
struct MesherReply {
  bool ok = false;  ///< a mesh arrived
  TetMesh mesh;
  std::vector<std::int64_t> counts;
  FailureKind kind = FailureKind::Mesher;  ///< a failure: its kind, the mesher's code, the message
  int code = 0;
  std::string message;
};
/// Decodes a message; throws sbrm::Error when it is truncated or malformed (a child that died
/// while writing ends with a signal, which the caller reports first).
MesherReply decode_reply(const std::string& message);

/// In a mesher child: reports a failed allocation as the failure frame `oom_frame` (an encoded
/// FailureKind::OutOfMemory) on w's pipe and ends the process, instead of letting the mesher's own
/// error path crash. It covers a failing operator new (a new handler) and a crash (SIGSEGV,
/// SIGABRT, SIGBUS) that has evidence of memory exhaustion: errno = ENOMEM, or the process's peak
/// address space (VmPeak) within address_space_margin_bytes() of its RLIMIT_AS. Any other crash
/// keeps its signal. The handlers allocate nothing.
void install_out_of_memory_guard(const PipeWriter& w, std::string oom_frame);

/// The margin under RLIMIT_AS within which a crash counts as memory exhaustion: an allocation
/// that failed asked for more than what was left, and the meshers allocate in blocks of at most a
/// few MiB, so max(16 MiB, limit / 16).
std::size_t address_space_margin_bytes(std::size_t limit_bytes);

/// Async-signal-safe: this process's peak address space VmPeak is within the margin of its
/// RLIMIT_AS soft limit (false without a limit or when /proc cannot be read).
bool address_space_near_limit();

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
