#pragma once
/// \file error.hpp
/// Exception types and always-on checks. Every message says what is wrong and what was expected.

#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sbrm {

/// Base of every exception sbrm throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where in an input file something was found (1-based line and column; 0 = unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string str() const;  ///< "file:line:col" (parts that are unknown are left out)
};

/// One problem of an input: where, which object ("curve 'c3'"), what is wrong and what was expected.
struct Diagnostic {
  SourceLocation where;
  std::string object;       ///< e.g. "curve 'top_north'", "patch 'H1_west'"; may be empty
  std::string message;      ///< what is wrong and what was expected
  std::string str() const;  ///< "file:line:col: curve 'c3': message"
};

/// Bad input: a model file, a mesh file, an option. Carries one or more diagnostics.
class InvalidInput : public Error {
 public:
  explicit InvalidInput(const std::string& what);
  explicit InvalidInput(std::vector<Diagnostic> diags);
  const std::vector<Diagnostic>& diagnostics() const { return diags_; }

 private:
  std::vector<Diagnostic> diags_;
};

/// The kinds of failure a run reports: report.json's `error.kind` (spelled by to_string) and what
/// `sbrm batch` turns into a run status. Every failing stage writes one (see apps/cli/failure.hpp).
enum class FailureKind {
  InvalidInput,     ///< the model file (or another input) is invalid
  PlcCheck,         ///< a valid model whose PLC fails the exact check
  Mesher,           ///< the mesher failed: its error code, or the signal it crashed with
  MesherTimeLimit,  ///< the mesher's own time limit (mesh.tetgen.time_limit, mesh.cgal.time_limit)
  BadMesh,          ///< the mesher returned a mesh that breaks the model (no region, no tets)
  OutOfMemory,      ///< an allocation failed (in sbrm or in the mesher)
  NotConverged,     ///< an iterative method did not converge
  Output,           ///< the output folder cannot take the results: a full disk, a file-size limit,
                    ///< a file of the user's in the way (core/io/output_dir.hpp)
  Internal,         ///< anything else: a bug
};
/// "invalid_input", "plc_check", "mesher", "mesher_time_limit", "bad_mesh", "out_of_memory",
/// "not_converged", "output", "internal".
const char* to_string(FailureKind k);
/// The inverse of to_string; std::nullopt for any other text.
std::optional<FailureKind> parse_failure_kind(std::string_view s);

/// A mesher could not produce a mesh of a valid input. Carries the failure's kind, the mesher's own
/// error code (TetGen's terminatetetgen() code; 0 when it gave none) and the signal a crashed mesher
/// process ended with (0 when it did not crash), so that callers decide on values, not on text.
class MeshingFailed : public Error {
 public:
  explicit MeshingFailed(const std::string& what, FailureKind kind = FailureKind::Mesher, int code = 0,
                         int signal = 0)
      : Error(what), kind_(kind), code_(code), signal_(signal) {}
  FailureKind kind() const { return kind_; }
  int code() const { return code_; }
  int signal() const { return signal_; }

 private:
  FailureKind kind_;
  int code_, signal_;
};

/// An iterative method did not converge.
class NotConverged : public Error {
 public:
  using Error::Error;
};

/// A file or folder of the output cannot be written (the message names it and the reason).
class OutputError : public Error {
 public:
  using Error::Error;
};

}  // namespace sbrm

/// Always-on check: throws sbrm::Error with the streamed message and the failed condition.
#define SBRM_CHECK(cond, msg)                                                                          \
  do {                                                                                                 \
    if (!(cond)) {                                                                                     \
      std::ostringstream sbrm_check_os_;                                                               \
      sbrm_check_os_ << msg << " [check '" #cond "' failed at " << __FILE__ << ":" << __LINE__ << "]"; \
      throw ::sbrm::Error(sbrm_check_os_.str());                                                       \
    }                                                                                                  \
  } while (false)

/// An invariant checked in debug builds only (compiled out with NDEBUG): throws sbrm::Error, which a
/// command reports as error.kind "internal" (a bug of sbrm, never a bad model).
#ifndef NDEBUG
#define SBRM_DEBUG_CHECK(cond, msg) SBRM_CHECK(cond, "internal: " << msg)
#else
#define SBRM_DEBUG_CHECK(cond, msg) \
  do {                              \
  } while (false)
#endif

/// Check of a model value or a user's input (not of sbrm's own invariants: SBRM_CHECK and
/// SBRM_DEBUG_CHECK): throws sbrm::InvalidInput with the streamed message.
#define SBRM_REQUIRE(cond, msg)                       \
  do {                                                \
    if (!(cond)) {                                    \
      std::ostringstream sbrm_req_os_;                \
      sbrm_req_os_ << msg;                            \
      throw ::sbrm::InvalidInput(sbrm_req_os_.str()); \
    }                                                 \
  } while (false)
