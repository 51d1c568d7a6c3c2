#include "meshing/child_process.hpp"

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
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    if (log) std::fclose(log);
    throw MeshingFailed(fmt::format("cannot start the {} process: {}", what, std::strerror(errno)));
  }
  if (pid == 0) {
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
