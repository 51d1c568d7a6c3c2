#include "core/error.hpp"

namespace sbrm {

std::string SourceLocation::str() const {
  std::string s = file;
  if (line > 0) {
    s += (s.empty() ? "line " : ":") + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

std::string Diagnostic::str() const {
  std::string s = where.str();
  if (!s.empty()) s += ": ";
  if (!object.empty()) s += object + ": ";
  return s + message;
}

static std::string join(const std::vector<Diagnostic>& d) {
  std::string s;
  for (size_t i = 0; i < d.size(); ++i) {
    if (i) s += "\n";
    s += d[i].str();
  }
  return s;
}

namespace {
constexpr FailureKind kAllKinds[] = {
    FailureKind::InvalidInput,    FailureKind::PlcCheck, FailureKind::Mesher,
    FailureKind::MesherTimeLimit, FailureKind::BadMesh,  FailureKind::OutOfMemory,
    FailureKind::NotConverged,    FailureKind::Output,   FailureKind::Internal};
}  // namespace

const char* to_string(FailureKind k) {
  switch (k) {
    case FailureKind::InvalidInput:
      return "invalid_input";
    case FailureKind::PlcCheck:
      return "plc_check";
    case FailureKind::Mesher:
      return "mesher";
    case FailureKind::MesherTimeLimit:
      return "mesher_time_limit";
    case FailureKind::BadMesh:
      return "bad_mesh";
    case FailureKind::OutOfMemory:
      return "out_of_memory";
    case FailureKind::NotConverged:
      return "not_converged";
    case FailureKind::Output:
      return "output";
    case FailureKind::Internal:
      break;
  }
  return "internal";
}

std::optional<FailureKind> parse_failure_kind(std::string_view s) {
  for (FailureKind k : kAllKinds)
    if (s == to_string(k)) return k;
  return std::nullopt;
}

InvalidInput::InvalidInput(const std::string& what) : Error(what), diags_{{{}, {}, what}} {}
InvalidInput::InvalidInput(std::vector<Diagnostic> diags) : Error(join(diags)), diags_(std::move(diags)) {}

}  // namespace sbrm
