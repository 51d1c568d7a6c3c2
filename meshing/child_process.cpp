#include "meshing/child_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <new>

#include "core/stop_signals.hpp"

namespace sbrm {

void PipeWriter::bytes(const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0 && ok) {
    const ssize_t w = ::write(fd, c, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      ok = false;
      return;
    }
    c += w;
    n -= static_cast<std::size_t>(w);
  }
}

namespace {

constexpr std::int32_t kMeshFrame = 0, kFailureFrame = 1;

template <class T, class U>
void send_array(PipeWriter& w, const std::vector<U>& v, int per_item) {
  SBRM_CHECK(sizeof(U) == per_item * sizeof(T), "send_array: item size");
  w.bytes(v.data(), sizeof(U) * v.size());
}

// n items of per_item values each, checked against what the message still holds before anything
// is allocated (no count can overflow or ask for more memory than the message has bytes).
template <class T>
std::vector<T> receive_array(PipeReader& r, std::int64_t n, const char* what, int per_item = 1) {
  SBRM_CHECK(n >= 0 && static_cast<std::size_t>(n) <= (r.s.size() - r.pos) / (sizeof(T) * per_item),
             "malformed message from the mesher process: " << n << " " << what);
  std::vector<T> v(static_cast<std::size_t>(n) * per_item);
  if (!v.empty()) r.bytes(v.data(), v.size() * sizeof(T));  // an empty vector's data() may be null: no memcpy
  return v;
}

}  // namespace

void send_mesh(PipeWriter& w, const TetMesh& m, const std::vector<std::int64_t>& counts) {
  static_assert(sizeof(Index) == sizeof(std::int32_t) && sizeof(Vec3) == 3 * sizeof(double));
  w.value<std::int32_t>(kMeshFrame);
  w.value<std::int64_t>(static_cast<std::int64_t>(m.points.size()));
  send_array<double>(w, m.points, 3);
  w.value<std::int64_t>(static_cast<std::int64_t>(m.tets.size()));
  send_array<std::int32_t>(w, m.tets, 4);
  send_array<std::int32_t>(w, m.tet_region, 1);
  w.value<std::int64_t>(static_cast<std::int64_t>(m.faces.size()));
  send_array<std::int32_t>(w, m.faces, 3);
  send_array<std::int32_t>(w, m.face_surface, 1);
  std::vector<std::int32_t> wells(m.points.size(), kNone);
  for (std::size_t i = 0; i < m.point_well.size() && i < wells.size(); ++i) wells[i] = m.point_well[i];
  send_array<std::int32_t>(w, wells, 1);
  w.value<std::int64_t>(static_cast<std::int64_t>(counts.size()));
  send_array<std::int64_t>(w, counts, 1);
}

std::string encode_failure(FailureKind kind, int code, std::string_view message) {
  std::string s;
  auto put = [&](const auto& v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(kFailureFrame);
  put(static_cast<std::int32_t>(kind));
  put(static_cast<std::int32_t>(code));
  put(static_cast<std::int64_t>(message.size()));
  s.append(message);
  return s;
}

void send_failure(PipeWriter& w, FailureKind kind, int code, std::string_view message) {
  const std::string f = encode_failure(kind, code, message);
  w.bytes(f.data(), f.size());
}

MesherReply decode_reply(const std::string& message) {
  PipeReader r{message};
  MesherReply out;
  const auto frame = r.value<std::int32_t>();
  if (frame == kFailureFrame) {
    const auto kind = r.value<std::int32_t>();
    SBRM_CHECK(kind >= 0 && kind <= static_cast<std::int32_t>(FailureKind::Internal),
               "malformed message from the mesher process: failure kind " << kind);
    out.kind = static_cast<FailureKind>(kind);
    out.code = r.value<std::int32_t>();
    const std::vector<char> text = receive_array<char>(r, r.value<std::int64_t>(), "message bytes");
    out.message.assign(text.begin(), text.end());
    return out;
  }
  SBRM_CHECK(frame == kMeshFrame, "malformed message from the mesher process: frame " << frame);
  TetMesh& m = out.mesh;
  const auto np = r.value<std::int64_t>();
  const std::vector<double> xyz = receive_array<double>(r, np, "points", 3);
  m.points.resize(static_cast<std::size_t>(np));
  for (std::size_t i = 0; i < m.points.size(); ++i)
    m.points[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  const auto nt = r.value<std::int64_t>();
  const std::vector<std::int32_t> tets = receive_array<std::int32_t>(r, nt, "tets", 4);
  m.tets.resize(static_cast<std::size_t>(nt));
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    m.tets[t] = {tets[4 * t], tets[4 * t + 1], tets[4 * t + 2], tets[4 * t + 3]};
  m.tet_region = receive_array<std::int32_t>(r, nt, "tet regions");
  const auto nf = r.value<std::int64_t>();
  const std::vector<std::int32_t> faces = receive_array<std::int32_t>(r, nf, "faces", 3);
  m.faces.resize(static_cast<std::size_t>(nf));
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    m.faces[f] = {faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
  m.face_surface = receive_array<std::int32_t>(r, nf, "face surfaces");
  m.point_well = receive_array<std::int32_t>(r, np, "point wells");
  out.counts = receive_array<std::int64_t>(r, r.value<std::int64_t>(), "counts");
  SBRM_CHECK(r.pos == message.size(), "malformed message from the mesher process: "
                                          << message.size() - r.pos << " bytes after the mesh");
  out.ok = true;
  return out;
}

std::size_t address_space_margin_bytes(std::size_t limit_bytes) {
  return std::max<std::size_t>(std::size_t{16} << 20, limit_bytes / 16);
}

bool address_space_near_limit() {
  rlimit lim{};
  if (::getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return false;
  // /proc/self/status, read without allocating: the line "VmPeak:   123456 kB".
  char buf[4096];
  const int fd = ::open("/proc/self/status", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  std::size_t len = 0;
  for (;;) {
    const ssize_t n = ::read(fd, buf + len, sizeof buf - 1 - len);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    len += static_cast<std::size_t>(n);
    if (len == sizeof buf - 1) break;
  }
  ::close(fd);
  buf[len] = '\0';
  const char* p = std::strstr(buf, "VmPeak:");
  if (!p) return false;
  p += 7;
  while (*p == ' ' || *p == '\t') ++p;
  std::size_t kb = 0;
  for (; *p >= '0' && *p <= '9'; ++p) kb = kb * 10 + static_cast<std::size_t>(*p - '0');
  const std::size_t peak = kb * 1024, limit = static_cast<std::size_t>(lim.rlim_cur);
  return peak + address_space_margin_bytes(limit) >= limit;
}

namespace {

// The out-of-memory guard's state: set before meshing, read by handlers that may not allocate.
std::string g_oom_frame;
int g_oom_fd = -1;

void write_oom_frame_and_exit() {
  [[maybe_unused]] const ssize_t n = ::write(g_oom_fd, g_oom_frame.data(), g_oom_frame.size());
  ::_exit(0);
}

void out_of_memory() { write_oom_frame_and_exit(); }

extern "C" void oom_crash_handler(int sig) {
  const int saved = errno;
  if (g_oom_fd >= 0 && (saved == ENOMEM || address_space_near_limit())) write_oom_frame_and_exit();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void install_out_of_memory_guard(const PipeWriter& w, std::string oom_frame) {
  g_oom_frame = std::move(oom_frame);
  g_oom_fd = w.fd;
  std::set_new_handler(out_of_memory);
  for (int sig : {SIGSEGV, SIGABRT, SIGBUS}) ::signal(sig, oom_crash_handler);
}

namespace {

std::string last_lines(FILE* log, std::size_t max_bytes) {
  if (!log) return {};
  std::fflush(log);
  std::fseek(log, 0, SEEK_END);
  const long size = std::ftell(log);
  const long from = size > static_cast<long>(max_bytes) ? size - static_cast<long>(max_bytes) : 0;
  std::fseek(log, from, SEEK_SET);
  std::string s(static_cast<std::size_t>(size - from), '\0');
  const std::size_t got = std::fread(s.data(), 1, s.size(), log);
  s.resize(got);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

}  // namespace

ChildRun run_in_child(const std::function<void(PipeWriter&)>& body, double time_limit_s, const char* what) {
  using Clock = std::chrono::steady_clock;
  int fds[2];
  if (::pipe(fds) != 0)
    throw MeshingFailed(fmt::format("cannot create a pipe for {}: {}", what, std::strerror(errno)));
  FILE* log = std::tmpfile();
  std::fflush(stdout);
  std::fflush(stderr);
  const auto t0 = Clock::now();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    if (log) std::fclose(log);
    throw MeshingFailed(fmt::format("cannot start the {} process: {}", what, std::strerror(errno)));
  }
  if (pid == 0) {
    // The child dies with its parent (SIGKILL, SIGTERM or a crash of sbrm): no TetGen or CGAL run
    // outlives the process that waits for it.
    if (!reset_stop_signals_in_child(parent)) ::_exit(1);
    ::close(fds[0]);
    if (log) {
      ::dup2(fileno(log), STDOUT_FILENO);
      ::dup2(fileno(log), STDERR_FILENO);
    }
    PipeWriter w{fds[1]};
    try {
      body(w);
    } catch (...) {
      // body reports its own errors through the pipe; anything else ends the message early
    }
    ::close(fds[1]);
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildRun run;
  char buf[1 << 16];
  for (;;) {
    const double left = time_limit_s - std::chrono::duration<double>(Clock::now() - t0).count();
    if (left <= 0) {
      run.timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int pr = ::poll(&p, 1, static_cast<int>(std::min(left * 1000.0, 1000.0)) + 1);
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    run.message.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (run.timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  run.peak_rss_mb = ru.ru_maxrss / 1024.0;
  run.printed = last_lines(log, 600);
  if (log) std::fclose(log);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  return run;
}

}  // namespace sbrm
