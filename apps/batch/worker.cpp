// Worker processes of sbrm batch and the classification of how they end.

#include "apps/batch/worker.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "core/stop_signals.hpp"
#include "meshing/tetgen_backend.hpp"

// AddressSanitizer reserves terabytes of address space for its shadow memory, so RLIMIT_AS would
// stop every worker of a sanitizer build: there the memory limit is not applied.
#if defined(__SANITIZE_ADDRESS__)
#define SBRM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SBRM_ASAN 1
#endif
#endif

namespace sbrm::app::batch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Ok:
      return "ok";
    case RunStatus::InvalidModel:
      return "invalid_model";
    case RunStatus::PlcCheckFailed:
      return "plc_check_failed";
    case RunStatus::MesherError:
      return "mesher_error";
    case RunStatus::Timeout:
      return "timeout";
    case RunStatus::OutOfMemory:
      return "out_of_memory";
    case RunStatus::Crashed:
      return "crashed";
    case RunStatus::NotConverged:
      return "not_converged";
    case RunStatus::Internal:
      return "internal_error";
    case RunStatus::Failed:
      return "failed";
    case RunStatus::Missing:
      break;
  }
  return "missing";
}

std::optional<RunStatus> parse_run_status(std::string_view s) {
  for (RunStatus r : kAllRunStatuses)
    if (s == to_string(r)) return r;
  return std::nullopt;
}

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : fmt::format("signal {}", sig);
}

namespace {

// Waits for the worker `pid`, killing its whole process group at the time limit or when `cancel` is
// set; then removes whatever the group still holds (a mesher child of a worker that crashed or was
// killed). Fills r's timing, limits and memory; returns the wait status.
int wait_for_group(pid_t pid, const ProcessLimits& limits, const std::atomic<bool>* cancel,
                   Clock::time_point t0, ProcessResult& r) {
  int st = 0;
  rusage ru{};
  auto sleep_ms = std::chrono::milliseconds(2);
  for (;;) {
    const pid_t w = ::wait4(pid, &st, WNOHANG, &ru);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const bool over = limits.time_s > 0 && elapsed >= limits.time_s;
    const bool stop = cancel && cancel->load();
    if (over || stop) {
      r.timed_out = over;
      r.cancelled = stop && !over;
      ::killpg(pid, SIGKILL);  // the worker and every process it started (TetGen's child)
      while (::wait4(pid, &st, 0, &ru) < 0 && errno == EINTR) {
      }
      break;
    }
    std::this_thread::sleep_for(sleep_ms);
    sleep_ms = std::min(sleep_ms * 2, std::chrono::milliseconds(50));
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  // Whatever the worker left in its process group (a mesher child of a worker that crashed or was
  // killed) goes too, and the run ends only when the group is gone (at most 5 s: a zombie whose
  // new parent does not reap it would otherwise hold the batch).
  ::killpg(pid, SIGKILL);
  for (int k = 0; k < 1000 && ::killpg(pid, 0) == 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  r.max_rss_mb = ru.ru_maxrss / 1024.0;
  return st;
}

}  // namespace

ProcessResult run_process(const std::string& exe, const std::vector<std::string>& args, const fs::path& cwd,
                          const fs::path& out_file, const fs::path& err_file, const ProcessLimits& limits,
                          const std::atomic<bool>* cancel) {
  ProcessResult r;
  // Everything the child needs is prepared before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> argv_s;
  argv_s.push_back(exe);
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd_s = cwd.string();
  const int out_fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int exec_pipe[2] = {-1, -1};
  auto close_all = [&] {
    for (int fd : {out_fd, err_fd, null_fd, exec_pipe[0], exec_pipe[1]})
      if (fd >= 0) ::close(fd);
  };
  if (out_fd < 0 || err_fd < 0 || null_fd < 0 || ::pipe2(exec_pipe, O_CLOEXEC) != 0) {
    r.start_error =
        fmt::format("cannot open the worker's log files in '{}': {}", cwd_s, std::strerror(errno));
    close_all();
    return r;
  }
  rlimit as{};
#ifdef SBRM_ASAN
  const bool limit_memory = false;
#else
  const bool limit_memory = limits.memory_mb > 0;
#endif
  if (limit_memory) as.rlim_cur = as.rlim_max = static_cast<rlim_t>(limits.memory_mb * 1024.0 * 1024.0);
  const pid_t parent = ::getpid();
  const auto t0 = Clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.start_error = fmt::format("cannot start a worker process: {}", std::strerror(errno));
    close_all();
    return r;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    if (!reset_stop_signals_in_child(parent)) ::_exit(127);
    int err = 0;
    if (limit_memory && ::setrlimit(RLIMIT_AS, &as) != 0) err = errno;
    if (!err && ::chdir(cwd_s.c_str()) != 0) err = errno;
    if (!err && (::dup2(null_fd, 0) < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0)) err = errno;
    if (!err) {
      ::execv(argv[0], argv.data());
      err = errno;
    }
    (void)!::write(exec_pipe[1], &err, sizeof err);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that a kill right after fork() reaches the group
  ::close(exec_pipe[1]);
  exec_pipe[1] = -1;
  int child_errno = 0;
  ssize_t got;
  while ((got = ::read(exec_pipe[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  if (got == static_cast<ssize_t>(sizeof child_errno))
    r.start_error = fmt::format("cannot run '{}': {}", exe, std::strerror(child_errno));
  else
    r.started = true;

  const int st = wait_for_group(pid, limits, cancel, t0, r);
  if (WIFEXITED(st)) {
    r.exited = true;
    r.exit_code = WEXITSTATUS(st);
  } else if (WIFSIGNALED(st)) {
    r.signal = WTERMSIG(st);
  }
  close_all();
  return r;
}

namespace {

// The first "error: ..." line of a worker's stderr, without the prefix (else its first line): the
// message of a stage that ended without a report.
std::string first_error(const std::string& err) {
  size_t pos = 0;
  std::string first_line;
  while (pos < err.size()) {
    size_t end = err.find('\n', pos);
    if (end == std::string::npos) end = err.size();
    const std::string line = err.substr(pos, end - pos);
    if (line.starts_with("error: ")) return line.substr(7);
    if (first_line.empty() && !line.empty()) first_line = line;
    pos = end + 1;
  }
  return first_line;
}

// The model problems of a report as one message: the first, located, and how many more.
std::string model_problems_message(const nlohmann::json& report, const std::string& fallback) {
  if (!report.contains("model_problems") || report["model_problems"].empty()) return fallback;
  const auto& ps = report["model_problems"];
  const auto& d = ps[0];
  std::string m =
      fmt::format("{}:{}:{}: {}{}{}", d.value("file", ""), d.value("line", 0), d.value("column", 0),
                  d.value("object", ""), d.value("object", "").empty() ? "" : ": ", d.value("message", ""));
  if (ps.size() > 1) m += fmt::format(" (and {} more problem{})", ps.size() - 1, ps.size() == 2 ? "" : "s");
  return m;
}

// A stage that wrote its failure into report.json ("error": {kind, code, signal, message}).
Outcome from_report(const std::string& stage, const ProcessResult& p, const nlohmann::json& report,
                    double memory_mb) {
  const nlohmann::json& e = report["error"];
  Outcome o;
  o.message = e.value("message", "");
  o.code = e.value("code", "");
  const int sig = e.value("signal", 0);
  const std::optional<FailureKind> kind = parse_failure_kind(e.value("kind", ""));
  if (stage == "quality") {  // the stage reads a mesh file: any failure is an unreadable file
    o.status = RunStatus::Failed;
    o.meaning = "the mesh file is not readable";
    return o;
  }
  // A report without a kind of this version's falls through to an unexpected failure, below.
  switch (kind.value_or(static_cast<FailureKind>(-1))) {
    case FailureKind::InvalidInput:
      o.status = RunStatus::InvalidModel;
      o.meaning = "the model file is invalid";
      o.message = model_problems_message(report, o.message);
      return o;
    case FailureKind::PlcCheck:
      o.status = RunStatus::PlcCheckFailed;
      o.meaning = "the PLC fails its exact check (caught before meshing)";
      return o;
    case FailureKind::Mesher:
      o.status = RunStatus::MesherError;
      if (sig > 0) {
        o.code = signal_name(sig);
        o.meaning = "the mesher crashed (" + std::string(::strsignal(sig)) + "), caught by its guard";
      } else {
        const long code = o.code.empty() ? 0 : std::strtol(o.code.c_str(), nullptr, 10);
        o.meaning = code > 0 ? tetgen_error_meaning(static_cast<int>(code)) : "the mesher failed";
      }
      return o;
    case FailureKind::MesherTimeLimit:
      o.status = RunStatus::MesherError;
      o.code = "time_limit";
      o.meaning = "the mesher's own time limit (mesh.tetgen.time_limit, mesh.cgal.time_limit)";
      return o;
    case FailureKind::BadMesh:
      o.status = RunStatus::MesherError;
      o.code = "bad_mesh";
      o.meaning = "the mesher returned a mesh that does not fit the model";
      return o;
    case FailureKind::OutOfMemory:
      o.status = RunStatus::OutOfMemory;
      o.code = p.exit_code == 3 ? "mesher" : "";
      o.meaning =
          memory_mb > 0
              ? fmt::format("an allocation failed under the limit of {:g} MiB (limits.memory)", memory_mb)
              : "an allocation failed";
      return o;
    case FailureKind::NotConverged:
      o.status = RunStatus::NotConverged;
      o.meaning = "the simulation did not converge";
      return o;
    case FailureKind::Output:
      o.status = RunStatus::Failed;
      o.code = "output";
      o.meaning =
          "the run's folder cannot take its results (a full disk, a file-size limit, a file in the way)";
      return o;
    case FailureKind::Internal:
      o.status = RunStatus::Internal;
      o.code = "internal";
      o.meaning = "a bug of sbrm: an internal check failed (please report it with the stage's report.json)";
      return o;
    default:
      break;
  }
  o.status = RunStatus::Failed;
  o.code = fmt::format("exit {}", p.exit_code);
  o.meaning = "an unexpected failure of the stage";
  return o;
}

}  // namespace

Outcome classify_stage(const std::string& stage, const ProcessResult& p, const std::string& err,
                       const nlohmann::json& report, double time_limit_s, double memory_mb) {
  Outcome o;
  if (!p.started) {
    o.status = RunStatus::Failed;
    o.meaning = "the worker could not start";
    o.message = p.start_error;
    return o;
  }
  if (p.timed_out) {
    o.status = RunStatus::Timeout;
    o.code = "time_limit";
    o.meaning = "killed at the run's wall-time limit";
    o.message = fmt::format(
        "stage {} was still running at the run's time limit of {:g} s (limits.time); its "
        "process group was killed",
        stage, time_limit_s);
    return o;
  }
  if (!p.exited) {
    o.status = RunStatus::Crashed;
    o.code = signal_name(p.signal);
    o.meaning = ::strsignal(p.signal);
    o.message =
        fmt::format("stage {} ended with {} ({}){}", stage, o.code, o.meaning,
                    p.signal == SIGKILL ? "; killed from outside (the system's out-of-memory killer?)" : "");
    return o;
  }
  // A sanitizer build's report (AddressSanitizer, LeakSanitizer, UBSan) ends the process with its
  // own exit code (set in apps/cli/sanitizer_options.cpp): a bug, whatever the stage wrote.
  if (p.exit_code == kSanitizerExitCode) {
    o.status = RunStatus::Crashed;
    o.code = "sanitizer";
    o.meaning = "a sanitizer found a bug in the stage";
    o.message = fmt::format("stage {}: {} (see the stage's log)", stage, first_error(err));
    return o;
  }
  if (p.exit_code == 0) return o;
  if (report.is_object() && report.contains("error") && report["error"].is_object())
    return from_report(stage, p, report, memory_mb);
  // No failure report (a stage that could not write one): the exit code alone.
  o.message = first_error(err);
  switch (p.exit_code) {
    case 1:
      o.status = stage == "quality" ? RunStatus::Failed : RunStatus::InvalidModel;
      o.meaning = stage == "quality" ? "the mesh file is not readable" : "the input is invalid";
      return o;
    case 3:
      o.status = RunStatus::MesherError;
      o.meaning = "the mesher failed";
      return o;
    case 4:
      o.status = RunStatus::NotConverged;
      o.meaning = "the simulation did not converge";
      return o;
    default:
      o.status = RunStatus::Failed;
      o.code = fmt::format("exit {}", p.exit_code);
      o.meaning = p.exit_code == 2 ? "an unexpected failure of the stage" : "the stage failed";
      return o;
  }
}

}  // namespace sbrm::app::batch
