#pragma once
/// \file worker.hpp
/// One worker process of `sbrm batch` and what its end means: fork + exec with its own process
/// group (killed as a whole at the wall-time limit), an address-space limit (RLIMIT_AS), stdout
/// and stderr into files; then the classification of the stage's end into a run status from the
/// exit code (sbrm: 0 ok, 1 invalid input, 2 other failure, 3 mesher failed, 4 not converged),
/// the signal, the stage's report.json and its stderr.

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sbrm::app::batch {

/// How a run (or one of its stages) ended. Spelled by to_string in result.json and the summaries.
enum class RunStatus {
  Ok,
  InvalidModel,
  PlcCheckFailed,
  MesherError,
  Timeout,
  OutOfMemory,
  Crashed,
  NotConverged,
  Internal,  ///< a bug of sbrm: an internal check failed (error.kind internal)
  Failed,    ///< any other failure (exit code 2, a bad mesh file, an unwritable folder, ...)
  Missing,   ///< no result yet (summaries only)
};
/// "ok", "invalid_model", "plc_check_failed", "mesher_error", "timeout", "out_of_memory",
/// "crashed", "not_converged", "internal_error", "failed", "missing".
const char* to_string(RunStatus s);
/// The inverse of to_string; std::nullopt for any other text (a result.json of another version).
std::optional<RunStatus> parse_run_status(std::string_view s);
/// Every status, in the order the summaries list them.
inline constexpr RunStatus kAllRunStatuses[] = {
    RunStatus::Ok,       RunStatus::InvalidModel, RunStatus::PlcCheckFailed, RunStatus::MesherError,
    RunStatus::Timeout,  RunStatus::OutOfMemory,  RunStatus::Crashed,        RunStatus::NotConverged,
    RunStatus::Internal, RunStatus::Failed,       RunStatus::Missing};

/// The exit code a sanitizer build's runtime ends a process with when it reports a bug
/// (apps/cli/sanitizer_options.cpp), so that the batch tells it from sbrm's own exit codes.
inline constexpr int kSanitizerExitCode = 86;

struct ProcessLimits {
  double time_s = 0;     ///< wall time [s]; 0 = none
  double memory_mb = 0;  ///< RLIMIT_AS [MiB]; 0 = none
};

struct ProcessResult {
  bool started = false;
  std::string start_error;  ///< why it could not start (fork or exec failed)
  bool exited = false;      ///< ended with exit(); else by a signal
  int exit_code = -1;
  int signal = 0;
  bool timed_out = false;  ///< killed (its whole process group) at the time limit
  bool cancelled = false;  ///< killed because `cancel` was set
  double seconds = 0;
  double max_rss_mb = 0;  ///< the worker's own peak resident memory [MiB]
};

/// Runs `exe args...` in `cwd` with stdin from /dev/null and stdout/stderr into the files, in a
/// new process group, dying with this thread (PR_SET_PDEATHSIG). Safe to call from several
/// threads at once.
ProcessResult run_process(const std::string& exe, const std::vector<std::string>& args,
                          const std::filesystem::path& cwd, const std::filesystem::path& out_file,
                          const std::filesystem::path& err_file, const ProcessLimits& limits,
                          const std::atomic<bool>* cancel = nullptr);

/// SIGSEGV for 11, and so on ("signal N" when unknown).
std::string signal_name(int sig);

struct Outcome {
  RunStatus status = RunStatus::Ok;
  std::string code;     ///< mesher_error: TetGen's code, SIGxxx or time_limit; plc_check_failed: the problem
                        ///< kinds; crashed: SIGxxx
  std::string meaning;  ///< the code in words
  std::string message;  ///< the first error of the stage, in the model's words
};

/// What a stage's end means: from the process (not started, timed out, a signal, a sanitizer's
/// exit code), else from the failure the stage wrote into its report.json (error.kind, code,
/// signal, message), else from the exit code alone. `stage` is its name in the stage table;
/// `report` its report.json (null when it wrote none); `stderr_text` what it printed there (only
/// quoted in messages, never searched).
Outcome classify_stage(const std::string& stage, const ProcessResult& p, const std::string& stderr_text,
                       const nlohmann::json& report, double time_limit_s, double memory_mb);

}  // namespace sbrm::app::batch
