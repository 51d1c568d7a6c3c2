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

InvalidInput::InvalidInput(const std::string& what) : Error(what), diags_{{{}, {}, what}} {}
InvalidInput::InvalidInput(std::vector<Diagnostic> diags) : Error(join(diags)), diags_(std::move(diags)) {}

}  // namespace sbrm
