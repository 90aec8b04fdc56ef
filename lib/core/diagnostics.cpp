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

}  // namespace

std::string FormatDiagnostic(const Diagnostic& d) { return Format(d, "error"); }

std::string FormatWarning(const Diagnostic& d) { return Format(d, "warning"); }

void Diagnostics::Error(const FileLoc& loc, std::string message) {
  ++total_;
  if (static_cast<int>(items_.size()) < kMaxErrors) items_.push_back({loc, std::move(message)});
}

std::string Diagnostics::Format() const {
  std::string out;
  for (const auto& d : items_) {
    out += FormatDiagnostic(d);
    out += '\n';
  }
  if (total_ > static_cast<int>(items_.size())) {
    out += "error: " + std::to_string(total_ - static_cast<int>(items_.size())) +
           " more error(s) not shown\n";
  }
  return out;
}

void Diagnostics::Warning(const FileLoc& loc, std::string message) {
  ++warning_total_;
  if (static_cast<int>(warnings_.size()) < kMaxWarnings) {
    warnings_.push_back({loc, std::move(message)});
  }
}

std::string Diagnostics::FormatWarnings() const {
  std::string out;
  for (const auto& d : warnings_) {
    out += FormatWarning(d);
    out += '\n';
  }
  if (warning_total_ > static_cast<int>(warnings_.size())) {
    out += "warning: " + std::to_string(warning_total_ - static_cast<int>(warnings_.size())) +
           " more warning(s) not shown\n";
  }
  return out;
}

}  // namespace guidesim
