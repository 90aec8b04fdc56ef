#pragma once
// The report's plots as SVG text (internal to lib/report): time plots with reference lines,
// contact bands and spawn lines, and the top view of a path. Self-contained SVG 1.1 (no
// script, no external reference), numbers with fixed decimals: deterministic bytes.
#include <string>
#include <vector>

#include "report/report.h"

namespace guidesim::report_svg {

struct Line {
  std::string label;             // legend
  std::string color;             // "#rrggbb"
  const PlotSeries* series = nullptr;
  double scale = 1;              // value shown = series value x scale (e.g. rad -> degrees)
  double width = 1.6;
};

struct RefLine {
  std::string label;             // legend
  std::string color;
  double value = 0;              // in the plot's unit
};

struct TimePlot {
  std::string title;             // plain text (escaped here)
  std::string y_label;           // with the unit, e.g. "path_dist (m)"
  double t0 = 0, t1 = 1;         // time axis (s)
  std::vector<Line> lines;
  std::vector<RefLine> refs;
  const std::vector<TimeInterval>* contacts = nullptr;  // shaded bands
  const std::vector<SpawnEvent>* spawns = nullptr;      // vertical lines
  double y_min_hint = 0;         // the y axis includes [y_min_hint, 0]..
  double y_max_hint = 0;         // ..and this value
};

std::string RenderTimePlot(const TimePlot& plot);

// The path, keys, targets and trajectory in one plane, one scale on both axes: kTop the X-Z
// plane seen from above (X to the right, Z downwards), kSide the X-Y plane seen from +Z (X to
// the right, Y up).
enum class PlaneView { kTop, kSide };
std::string RenderPlaneView(const BodyReport& body, const std::string& title, PlaneView view);

// "Nice" tick step (1, 2 or 5 x 10^k) for about `count` intervals over `range`.
double NiceStep(double range, int count);

}  // namespace guidesim::report_svg
