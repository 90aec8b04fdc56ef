#pragma once
// Diagnostics: every problem found in the input, each with the place it points at.
// Printed as `file:line:col: error: message` (1-based), the form compilers use. Warnings
// (`file:line:col: warning: message`) point at input that is valid but probably not what was
// meant; they never fail a load.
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
// Formats `file:line:col: warning: message` (omitting unknown parts).
std::string FormatWarning(const Diagnostic& d);
// Formats `file:line:col: note: message` (omitting unknown parts).
std::string FormatNote(const Diagnostic& d);

// A list of errors, capped at kMaxErrors (further ones are counted, not stored), and a
// separate list of warnings, capped at kMaxWarnings.
class Diagnostics {
 public:
  static constexpr int kMaxErrors = 20;
  static constexpr int kMaxWarnings = 20;

  void Error(const FileLoc& loc, std::string message);
  bool HasErrors() const { return total_ > 0; }
  int Total() const { return total_; }
  const std::vector<Diagnostic>& Items() const { return items_; }
  // All stored errors, one per line, plus a line for the ones beyond the cap.
  std::string Format() const;

  void Warning(const FileLoc& loc, std::string message);
  int WarningTotal() const { return warning_total_; }
  const std::vector<Diagnostic>& Warnings() const { return warnings_; }
  // All stored warnings, one per line, plus a line for the ones beyond the cap; "" if none.
  std::string FormatWarnings() const;

 private:
  std::vector<Diagnostic> items_;
  int total_ = 0;
  std::vector<Diagnostic> warnings_;
  int warning_total_ = 0;
};

}  // namespace guidesim
