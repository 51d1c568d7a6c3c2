#pragma once
/// \file error.hpp
/// Exception types and always-on checks. Every message says what is wrong and what was expected.

#include <sstream>
#include <stdexcept>
#include <string>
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

/// A mesher could not produce a mesh of a valid input.
class MeshingFailed : public Error {
 public:
  using Error::Error;
};

/// An iterative method did not converge.
class NotConverged : public Error {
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

/// Check of a caller's argument: throws sbrm::InvalidInput with the streamed message.
#define SBRM_REQUIRE(cond, msg)                       \
  do {                                                \
    if (!(cond)) {                                    \
      std::ostringstream sbrm_req_os_;                \
      sbrm_req_os_ << msg;                            \
      throw ::sbrm::InvalidInput(sbrm_req_os_.str()); \
    }                                                 \
  } while (false)
