#pragma once
// The report's text (internal to lib/report): numbers (locale-independent, deterministic)
// and the rows of its tables, shared by the HTML and the Markdown.
#include <string>
#include <utility>
#include <vector>

#include "report/report.h"

namespace guidesim::report_text {

// `sig` significant digits, trailing zeros dropped: 5.38, 15.5, 1000, 0.055; outside
// [1e-3, 1e7) in exponent form (4e-05); never "-0".
std::string Num(double v, int sig = 3);
// A time (s) with at most 3 decimals, trailing zeros dropped: 19.98, 0.04, 2.5, 120.
std::string Time(double t);
// A share in [0, 1] as a percentage with one decimal: "96.2%".
std::string Percent(double share);
// Fixed decimals, for SVG coordinates: "12.35".
std::string Fixed(double v, int decimals);


// The rows (label, value) of one actuator's figures, plain text, for both documents.
std::vector<std::pair<std::string, std::string>> ActuatorRows(const BodyReport& body,
                                                               const ActuatorReport& a);

// The summary table: its header and one row per actuator, plain text; `bad` marks the cells
// of a red flag (saturated, arrival, worst error).
struct SummaryRow {
  int body = -1;
  std::vector<std::string> cells;
  std::vector<bool> bad;
};
std::vector<std::string> SummaryHeader();
std::vector<SummaryRow> SummaryRows(const ShotReport& report);

// The one line under the title: scene file, duration, timestep, frames, guided bodies.
std::string MetaLine(const ShotReport& report);
// "spawns at 1.2 s; 40 frames in contact (3 runs)".
std::string ContactLine(const BodyReport& body);
// "saturated", "never arrived", "off the path".
const char* FlagKindName(FlagKind kind);

}  // namespace guidesim::report_text
