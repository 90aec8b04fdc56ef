#pragma once
// Diagnostics: every problem found in the input, each with the place it points at.
// Printed as `file:line:col: error: message` (1-based), the form compilers use.
#include <string>
#include <vector>

namespace guidesim {

// A place in an input file. line and col are 1-based; 0 means "unknown".
struct FileLoc {
  std::string file;
  int line = 0;
  int col = 0;
};

struct Diagnostic {
  FileLoc loc;
  std::string message;
};

// Formats `file:line:col: error: message` (omitting unknown parts).
std::string FormatDiagnostic(const Diagnostic& d);

// A list of errors, capped at kMaxErrors (further ones are counted, not stored).
class Diagnostics {
 public:
  static constexpr int kMaxErrors = 20;

  void Error(const FileLoc& loc, std::string message);
  bool HasErrors() const { return total_ > 0; }
  int Total() const { return total_; }
  const std::vector<Diagnostic>& Items() const { return items_; }
  // All stored errors, one per line, plus a line for the ones beyond the cap.
  std::string Format() const;

 private:
  std::vector<Diagnostic> items_;
  int total_ = 0;
};

}  // namespace guidesim
