#include "core/diagnostics.h"

namespace guidesim {

std::string FormatDiagnostic(const Diagnostic& d) {
  std::string out = d.loc.file.empty() ? std::string("<input>") : d.loc.file;
  if (d.loc.line > 0) {
    out += ":" + std::to_string(d.loc.line);
    if (d.loc.col > 0) out += ":" + std::to_string(d.loc.col);
  }
  out += ": error: ";
  out += d.message;
  return out;
}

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

}  // namespace guidesim
