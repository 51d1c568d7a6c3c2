#pragma once
/// \file failure.hpp
/// How a command ends when it fails: the failure as a value (kind, the mesher's code, the signal,
/// the message), written as report.json's "error" into the output folder, printed on stderr, and
/// the exit code. `sbrm batch` classifies a stage by that report.json, never by its stderr.
///
/// A failing command with an output folder replaces OUT/report.json by a failure report
/// ({"ok": false, "error": {...}}): the folder then never looks like a successful run of the
/// current model, whatever an earlier run left there. Nothing else is written.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"
#include "core/model.hpp"

namespace sbrm::app {

struct Failure {
  FailureKind kind = FailureKind::Internal;
  std::string code;     ///< the mesher's error code, the PLC problem kinds ("open_edge+two_seeds"), or ""
  int signal = 0;       ///< the signal a mesher process crashed with, 0 if none
  std::string message;  ///< the first error, in the model's words
  int exit_code = 2;    ///< 1 invalid input, 2 other, 3 mesher, 4 not converged
  nlohmann::ordered_json details = nlohmann::ordered_json::object();  ///< extra keys of the report
};

/// {"kind", "code", "signal", "message"}.
nlohmann::ordered_json failure_json(const Failure& f);

/// The failure of an exception that left a command: InvalidInput, MeshingFailed, NotConverged,
/// std::bad_alloc, a thread that cannot start, anything else. InvalidInput's diagnostics go into
/// details["model_problems"].
Failure failure_of(const std::exception_ptr& e);

/// A failed run leaves no results that look like the current model's: when OUT/report.json is
/// sbrm's and a successful report, sbrm's own files of that run move to OUT/previous/ (or, where
/// the user has a folder of that name, OUT/previous-2/, ...; core/io/output_dir.hpp). Returns
/// {"folder", "files"} (the names moved, report.json last), or null when nothing moved. Files sbrm
/// did not write are never moved, replaced or removed.
nlohmann::ordered_json move_earlier_results_aside(const std::string& out_dir);

/// Writes OUT/report.json = {sbrm_version, command, model: {file}, ok: false, error, details...}
/// (nothing when out_dir is empty; a folder that cannot be written is reported on stderr only).
void write_failure_report(const std::string& out_dir, const std::string& command, const std::string& input,
                          const Failure& f);

/// Writes the failure report and returns the failure's exit code (for a failure the command found
/// and printed itself, e.g. a PLC that fails its check).
int fail(const std::string& command, const std::string& input, const std::string& out_dir, const Failure& f);

/// Runs a command's body; on an exception, prints it ("error: INPUT: ..."), writes the failure
/// report into out_dir and returns its exit code.
int run_command(const std::string& command, const std::string& input, const std::string& out_dir,
                const std::function<int()>& body);

struct SurfaceStages;
/// The failure of a PLC that fails its check (kind plc_check, code: the problem kinds joined by '+').
Failure plc_check_failure(const Model& m, const SurfaceStages& st);
/// A valid model whose PLC fails its exact check: prints the problems (located at their patches),
/// writes the failure report (error.kind plc_check, error.code the problem kinds joined by '+',
/// and the report's "plc") and returns 1.
int fail_plc_check(const Model& m, const SurfaceStages& st, const std::string& command,
                   const std::string& out_dir);

/// The diagnostics as report.json's model_problems[].
nlohmann::ordered_json problems_json(const InvalidInput& e);
nlohmann::ordered_json problems_json(const std::vector<Diagnostic>& diags);

}  // namespace sbrm::app
