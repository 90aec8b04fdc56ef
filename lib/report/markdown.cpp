// report.md: the same figures as report.html, as tables; the plots are in report.html (named
// by section). Every name from the scene goes through MarkdownEscape.
#include <string>

#include "report/report.h"
#include "report/text.h"

namespace guidesim {

std::string MarkdownEscape(const std::string& text) {
  // The HTML entities (Markdown passes HTML through), then Markdown's own marks.
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    switch (c) {
      case '|': case '\\': case '`': case '*': case '_': case '[': case ']': case '#':
        out += '\\';
        out += c;
        break;
      case '\n': case '\r': out += ' '; break;
      case '-': case '+':
        if (i == 0) out += '\\';
        out += c;
        break;
      default: out += HtmlEscape(std::string(1, c));
    }
  }
  return out;
}

namespace {

std::string Row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const std::string& c : cells) s += " " + c + " |";
  return s + "\n";
}

}  // namespace

std::string ReportMarkdown(const ShotReport& r) {
  using report_text::Num;
  std::string s = "# Shot report: " + MarkdownEscape(r.scene_name) + "\n\n" +
                  MarkdownEscape(report_text::MetaLine(r)) + "\n\n";
  if (!r.flags.empty()) {
    s += "## Red flags: " + std::to_string(r.flags.size()) + "\n\n";
    int i = 0;
    for (const RedFlag& f : r.flags) {
      s += std::to_string(++i) + ". **RED FLAG (" + report_text::FlagKindName(f.kind) + ")**: " +
           MarkdownEscape(f.message) + "\n";
    }
    s += "\n";
  } else {
    s += "**No red flags.**\n\n";
  }
  if (!r.notes.empty()) {
    s += "## Notes\n\n";
    for (const ReportNote& n : r.notes) {
      s += std::string("- ") + (n.level == NoteLevel::kAmber ? "**note**: " : "") +
           MarkdownEscape(n.message) + "\n";
    }
    s += "\n";
  }
  if (r.bodies.empty()) return s;
  s += "## Summary\n\n";
  const std::vector<std::string> header = report_text::SummaryHeader();
  std::vector<std::string> cells;
  for (const std::string& h : header) cells.push_back(MarkdownEscape(h));
  s += Row(cells);
  s += Row(std::vector<std::string>(header.size(), "---"));
  for (const report_text::SummaryRow& row : report_text::SummaryRows(r)) {
    cells.clear();
    for (size_t i = 0; i < row.cells.size(); ++i) {
      const std::string c = MarkdownEscape(row.cells[i]);
      cells.push_back(row.bad[i] ? "**" + c + "**" : c);
    }
    s += Row(cells);
  }
  s += "\n";
  for (const BodyReport& b : r.bodies) {
    s += "## Body " + MarkdownEscape(b.name) + "\n\n";
    s += MarkdownEscape(report_text::ContactLine(b)) + ". Plots: report.html, section \"Body " + MarkdownEscape(b.name) + "\" (" +
         (b.translation ? "path_dist, " : "") + (b.rotation ? "rot_err, " : "") + "effort" +
         (b.translation ? ", sensed external force, top view, side view" : "") + ").\n\n";
    for (const ActuatorReport* a : {b.translation ? &*b.translation : nullptr,
                                    b.rotation ? &*b.rotation : nullptr}) {
      if (!a) continue;
      s += std::string("### ") + (a->rotation ? "Rotation" : "Translation") + " actuator\n\n";
      s += "| figure | value |\n| --- | --- |\n";
      for (const auto& [label, value] : report_text::ActuatorRows(b, *a)) {
        s += Row({MarkdownEscape(label), MarkdownEscape(value)});
      }
      s += "\n";
    }
  }
  s += "Definitions of every figure, the red flags and their thresholds: docs/report.md.\n";
  return s;
}

}  // namespace guidesim
