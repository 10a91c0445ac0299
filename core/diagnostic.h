#pragma once
// A problem found in an input file, located by file and line, kept as data. Readers return
// errors (the input cannot be used) as core::Error and warnings (the input was used, something
// was skipped or repaired) as Diagnostics beside their result.

#include <string>
#include <vector>

namespace aotrack::core {

enum class Severity { kWarning, kError };

struct Diagnostic {
  Severity severity = Severity::kWarning;
  std::string file;     // as given to the reader; empty when not from a file
  int line = 0;         // 1-based; 0 when the problem concerns the whole file
  std::string message;  // names the field/column where there is one

  // "file:line: warning: message" (the compiler style, so editors can jump to it).
  std::string to_string() const;
};

using Diagnostics = std::vector<Diagnostic>;

// "file:line: message" or "file: message" when line is 0: the prefix every reader error uses.
std::string located(const std::string& file, int line, const std::string& message);

}  // namespace aotrack::core
