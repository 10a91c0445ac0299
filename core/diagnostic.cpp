#include "core/diagnostic.h"

namespace aotrack::core {

std::string located(const std::string& file, int line, const std::string& message) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
  }
  s += ": ";
  s += message;
  return s;
}

std::string Diagnostic::to_string() const {
  return located(file, line,
                 std::string(severity == Severity::kError ? "error: " : "warning: ") + message);
}

}  // namespace aotrack::core
