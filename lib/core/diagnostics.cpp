#include "core/diagnostics.h"

namespace guidesim {

namespace {

std::string Format(const Diagnostic& d, const char* kind) {
  std::string out = d.loc.file.empty() ? std::string("<input>") : d.loc.file;
  if (d.loc.line > 0) {
    out += ":" + std::to_string(d.loc.line);
    if (d.loc.col > 0) out += ":" + std::to_string(d.loc.col);
  }
  out += ": ";
  out += kind;
  out += ": ";
  out += d.message;
  return out;
}

// The stored items, one per line, then a line for the `total` beyond them.
std::string FormatAll(const std::vector<Diagnostic>& items, int total, const char* kind) {
  std::string out;
  for (const auto& d : items) {
    out += Format(d, kind);
    out += '\n';
  }
  if (total > static_cast<int>(items.size())) {
    out += std::string(kind) + ": " + std::to_string(total - static_cast<int>(items.size())) +
           " more " + kind + "(s) not shown\n";
  }
  return out;
}

}  // namespace

std::string FormatDiagnostic(const Diagnostic& d) { return Format(d, "error"); }

std::string FormatWarning(const Diagnostic& d) { return Format(d, "warning"); }
std::string FormatNote(const Diagnostic& d) { return Format(d, "note"); }

void Diagnostics::Error(const FileLoc& loc, std::string message) {
  ++total_;
  if (static_cast<int>(items_.size()) < kMaxErrors) items_.push_back({loc, std::move(message)});
}

std::string Diagnostics::Format() const { return FormatAll(items_, total_, "error"); }

void Diagnostics::Warning(const FileLoc& loc, std::string message) {
  ++warning_total_;
  if (static_cast<int>(warnings_.size()) < kMaxWarnings) {
    warnings_.push_back({loc, std::move(message)});
  }
}

std::string Diagnostics::FormatWarnings() const {
  return FormatAll(warnings_, warning_total_, "warning");
}

}  // namespace guidesim
