#include "report/svg.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "report/text.h"

namespace guidesim::report_svg {
namespace {

using report_text::Fixed;
using report_text::Num;

constexpr double kWidth = 960;
constexpr double kLeft = 70, kRight = 18, kTop = 50, kBottom = 46;
constexpr double kPlotHeight = 190;  // the time plots' data area (px)
constexpr double kCharWidth = 6.6;   // estimated width of a 12 px character (legend layout)

std::string P(double v) { return Fixed(v, 2); }

// A tick label for value v on a grid of `step`: as many decimals as the step needs.
std::string TickLabel(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9);
  return Fixed(v, decimals);
}

struct LegendItem {
  enum class Kind { kLine, kDashed, kBand, kDot, kRing, kSquare } kind;
  std::string color;
  std::string label;
};

// The legend in one row from x, y (baseline); returns the markup.
std::string Legend(const std::vector<LegendItem>& items, double x, double y) {
  std::string s = "<g class=\"legend\" font-size=\"12\">";
  for (const LegendItem& it : items) {
    const std::string& c = it.color;
    switch (it.kind) {
      case LegendItem::Kind::kLine:
        s += "<line x1=\"" + P(x) + "\" y1=\"" + P(y - 4) + "\" x2=\"" + P(x + 18) + "\" y2=\"" +
             P(y - 4) + "\" stroke=\"" + c + "\" stroke-width=\"2.5\"/>";
        break;
      case LegendItem::Kind::kDashed:
        s += "<line x1=\"" + P(x) + "\" y1=\"" + P(y - 4) + "\" x2=\"" + P(x + 18) + "\" y2=\"" +
             P(y - 4) + "\" stroke=\"" + c + "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>";
        break;
      case LegendItem::Kind::kBand:
        s += "<rect x=\"" + P(x) + "\" y=\"" + P(y - 11) + "\" width=\"18\" height=\"13\" fill=\"" +
             c + "\" fill-opacity=\"0.14\"/><rect x=\"" + P(x) + "\" y=\"" + P(y - 4) +
             "\" width=\"18\" height=\"6\" fill=\"" + c + "\"/>";
        break;
      case LegendItem::Kind::kDot:
        s += "<circle cx=\"" + P(x + 9) + "\" cy=\"" + P(y - 4) + "\" r=\"3\" fill=\"" + c + "\"/>";
        break;
      case LegendItem::Kind::kRing:
        s += "<circle cx=\"" + P(x + 9) + "\" cy=\"" + P(y - 4) + "\" r=\"4\" fill=\"none\" stroke=\"" + c +
             "\" stroke-width=\"2\"/>";
        break;
      case LegendItem::Kind::kSquare:
        s += "<rect x=\"" + P(x + 5) + "\" y=\"" + P(y - 8) + "\" width=\"8\" height=\"8\" fill=\"" +
             c + "\"/>";
        break;
    }
    s += "<text x=\"" + P(x + 23) + "\" y=\"" + P(y) + "\">" + HtmlEscape(it.label) + "</text>";
    x += 23 + kCharWidth * static_cast<double>(it.label.size()) + 16;
  }
  return s + "</g>";
}

std::string Open(double width, double height, const std::string& title) {
  const std::string t = HtmlEscape(title);
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + P(width) + " " + P(height) +
         "\" width=\"" + P(width) + "\" height=\"" + P(height) + "\" role=\"img\" aria-label=\"" + t +
         "\" font-family=\"sans-serif\"><title>" + t + "</title><rect width=\"" + P(width) +
         "\" height=\"" + P(height) + "\" fill=\"#ffffff\"/><text x=\"" + P(kLeft) +
         "\" y=\"20\" font-size=\"14\" font-weight=\"bold\" fill=\"#222\">" + t + "</text>";
}

void Polyline(const std::vector<std::pair<double, double>>& pts, const std::string& color,
              double width, std::string* s) {
  if (pts.empty()) return;
  if (pts.size() == 1) {
    *s += "<circle cx=\"" + P(pts[0].first) + "\" cy=\"" + P(pts[0].second) + "\" r=\"2\" fill=\"" +
          color + "\"/>";
    return;
  }
  *s += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"" + Fixed(width, 1) +
        "\" stroke-linejoin=\"round\" points=\"";
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i) *s += ' ';
    *s += P(pts[i].first) + "," + P(pts[i].second);
  }
  *s += "\"/>";
}

// Nice bounds for [lo, hi] with ticks about `count` apart.
void NiceRange(double* lo, double* hi, double* step, int count) {
  if (!(*hi > *lo)) *hi = *lo + 1;
  *step = NiceStep(*hi - *lo, count);
  *lo = std::floor(*lo / *step + 1e-9) * *step;
  *hi = std::ceil(*hi / *step - 1e-9) * *step;
  if (!(*hi > *lo)) *hi = *lo + *step;
}

}  // namespace

double NiceStep(double range, int count) {
  if (!(range > 0) || !std::isfinite(range)) return 1;
  const double raw = range / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  const double f = n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10;
  return f * mag;
}

std::string RenderTimePlot(const TimePlot& plot) {
  const double height = kTop + kPlotHeight + kBottom;
  const double pw = kWidth - kLeft - kRight, ph = kPlotHeight;
  const double t0 = plot.t0, t1 = plot.t1 > plot.t0 ? plot.t1 : plot.t0 + 1;
  // The y range: the data, the reference lines, the hints; 0 always in it.
  double lo = std::min(0.0, plot.y_min_hint), hi = std::max(0.0, plot.y_max_hint);
  for (const Line& l : plot.lines) {
    for (const double v : l.series->v) {
      lo = std::min(lo, v * l.scale);
      hi = std::max(hi, v * l.scale);
    }
  }
  for (const RefLine& r : plot.refs) hi = std::max(hi, r.value);
  hi += 0.06 * (hi - lo);
  double ystep = 1;
  NiceRange(&lo, &hi, &ystep, 5);
  double tstep = 1;
  double ta = t0, tb = t1;
  tstep = NiceStep(tb - ta, 10);
  auto X = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * pw; };
  auto Y = [&](double v) { return kTop + (hi - v) / (hi - lo) * ph; };

  std::string s = Open(kWidth, height, plot.title);
  // Contact bands under everything.
  bool any_contact = false;
  if (plot.contacts) {
    for (const TimeInterval& c : *plot.contacts) {
      const double xa = X(std::clamp(c.start, t0, t1));
      const double xb = std::max(X(std::clamp(c.end, t0, t1)), xa + 2);
      // A light band over the plot, and a solid lane along its bottom edge.
      s += "<rect x=\"" + P(xa) + "\" y=\"" + P(kTop) + "\" width=\"" + P(xb - xa) + "\" height=\"" +
           P(ph) + "\" fill=\"#f0a030\" fill-opacity=\"0.14\"/>";
      s += "<rect x=\"" + P(xa) + "\" y=\"" + P(kTop + ph - 7) + "\" width=\"" + P(xb - xa) +
           "\" height=\"7\" fill=\"#f0a030\"/>";
      any_contact = true;
    }
  }
  // Grid and ticks.
  s += "<g font-size=\"11\" fill=\"#444\">";
  for (int i = 0;; ++i) {
    const double v = lo + ystep * i;
    if (v > hi + 1e-9 * ystep) break;
    const double y = Y(v);
    s += "<line x1=\"" + P(kLeft) + "\" y1=\"" + P(y) + "\" x2=\"" + P(kLeft + pw) + "\" y2=\"" +
         P(y) + "\" stroke=\"#e4e4e4\"/>";
    s += "<text x=\"" + P(kLeft - 6) + "\" y=\"" + P(y + 4) + "\" text-anchor=\"end\">" +
         TickLabel(v, ystep) + "</text>";
  }
  for (int i = 0;; ++i) {
    const double t = std::ceil(ta / tstep - 1e-9) * tstep + tstep * i;
    if (t > tb + 1e-9 * tstep) break;
    const double x = X(t);
    s += "<line x1=\"" + P(x) + "\" y1=\"" + P(kTop + ph) + "\" x2=\"" + P(x) + "\" y2=\"" +
         P(kTop + ph + 5) + "\" stroke=\"#666\"/>";
    s += "<text x=\"" + P(x) + "\" y=\"" + P(kTop + ph + 18) + "\" text-anchor=\"middle\">" +
         TickLabel(t, tstep) + "</text>";
  }
  s += "</g>";
  s += "<text x=\"" + P(kLeft + pw / 2) + "\" y=\"" + P(height - 8) +
       "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#222\">time (s)</text>";
  s += "<text transform=\"translate(16 " + P(kTop + ph / 2) +
       ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\" fill=\"#222\">" +
       HtmlEscape(plot.y_label) + "</text>";
  // Spawn events.
  bool any_spawn = false;
  if (plot.spawns) {
    for (const SpawnEvent& e : *plot.spawns) {
      if (e.time < t0 || e.time > t1) continue;
      const double x = X(e.time);
      s += "<line x1=\"" + P(x) + "\" y1=\"" + P(kTop) + "\" x2=\"" + P(x) + "\" y2=\"" + P(kTop + ph) +
           "\" stroke=\"#555\" stroke-width=\"1.2\" stroke-dasharray=\"2 3\"/>";
      s += "<text x=\"" + P(x + 3) + "\" y=\"" + P(kTop + 11) + "\" font-size=\"10\" fill=\"#555\">" +
           HtmlEscape(e.name) + "</text>";
      any_spawn = true;
    }
  }
  // Reference lines, then the series.
  for (const RefLine& r : plot.refs) {
    const double y = Y(r.value);
    s += "<line x1=\"" + P(kLeft) + "\" y1=\"" + P(y) + "\" x2=\"" + P(kLeft + pw) + "\" y2=\"" + P(y) +
         "\" stroke=\"" + r.color + "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>";
  }
  for (const Line& l : plot.lines) {
    std::vector<std::pair<double, double>> pts;
    pts.reserve(l.series->t.size());
    for (size_t i = 0; i < l.series->t.size(); ++i) {
      pts.emplace_back(X(l.series->t[i]), Y(l.series->v[i] * l.scale));
    }
    Polyline(pts, l.color, l.width, &s);
  }
  s += "<rect x=\"" + P(kLeft) + "\" y=\"" + P(kTop) + "\" width=\"" + P(pw) + "\" height=\"" + P(ph) +
       "\" fill=\"none\" stroke=\"#888\"/>";
  std::vector<LegendItem> legend;
  for (const Line& l : plot.lines) legend.push_back({LegendItem::Kind::kLine, l.color, l.label});
  for (const RefLine& r : plot.refs) legend.push_back({LegendItem::Kind::kDashed, r.color, r.label});
  if (any_contact) legend.push_back({LegendItem::Kind::kBand, "#f0a030", "contact"});
  if (any_spawn) legend.push_back({LegendItem::Kind::kDashed, "#555", "spawn"});
  s += Legend(legend, kLeft, 40);
  return s + "</svg>";
}

std::string RenderPlaneView(const BodyReport& body, const std::string& title, PlaneView view) {
  // The two world axes drawn: X across; Z (downwards: seen from above) or Y (upwards).
  const bool top = view == PlaneView::kTop;
  const int v_axis = top ? 2 : 1;
  const double v_sign = top ? 1.0 : -1.0;  // screen y grows with Z, against Y
  // Bounds of everything drawn, in (X, Z) or (X, Y).
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, z0 = x0, z1 = -x0;
  auto grow = [&](const std::vector<Vec3>& pts) {
    for (const Vec3& p : pts) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      z0 = std::min(z0, p[v_axis]);
      z1 = std::max(z1, p[v_axis]);
    }
  };
  grow(body.path);
  grow(body.keys);
  grow(body.trajectory);
  grow(body.targets);
  if (!(x1 >= x0)) x0 = z0 = -1, x1 = z1 = 1;
  double dx = x1 - x0, dz = z1 - z0;
  const double extent = std::max({dx, dz, 1e-3});
  // A flat path (all in one vertical plane) still gets a strip around it.
  if (dx < 0.2 * extent) { x0 -= (0.2 * extent - dx) / 2; dx = 0.2 * extent; }
  if (dz < 0.2 * extent) { z0 -= (0.2 * extent - dz) / 2; dz = 0.2 * extent; }
  x0 -= 0.04 * dx, dx *= 1.08;
  z0 -= 0.04 * dz, dz *= 1.08;
  const double pw_max = kWidth - kLeft - kRight;
  const double ph = std::clamp(pw_max * dz / dx, 160.0, top ? 560.0 : 380.0);
  const double scale = std::min(pw_max / dx, ph / dz);  // px per m, both axes
  const double pw = dx * scale;
  const double left = kLeft + (pw_max - pw) / 2;
  const double height = kTop + ph + kBottom;
  // Centre the data vertically in the area.
  const double zc = z0 + dz / 2;
  auto X = [&](double x) { return left + (x - x0) * scale; };
  auto Z = [&](double z) { return kTop + ph / 2 + v_sign * (z - zc) * scale; };
  const double zv0 = zc - ph / 2 / scale, zv1 = zc + ph / 2 / scale;  // visible Z range

  std::string s = Open(kWidth, height, title);
  const double step = NiceStep(std::max(dx, zv1 - zv0), 8);
  s += "<g font-size=\"11\" fill=\"#444\">";
  for (double x = std::ceil(x0 / step - 1e-9) * step; x <= x0 + dx + 1e-9 * step; x += step) {
    s += "<line x1=\"" + P(X(x)) + "\" y1=\"" + P(kTop) + "\" x2=\"" + P(X(x)) + "\" y2=\"" +
         P(kTop + ph) + "\" stroke=\"#ececec\"/>";
    s += "<text x=\"" + P(X(x)) + "\" y=\"" + P(kTop + ph + 18) + "\" text-anchor=\"middle\">" +
         TickLabel(x, step) + "</text>";
  }
  for (double z = std::ceil(zv0 / step - 1e-9) * step; z <= zv1 + 1e-9 * step; z += step) {
    s += "<line x1=\"" + P(left) + "\" y1=\"" + P(Z(z)) + "\" x2=\"" + P(left + pw) + "\" y2=\"" +
         P(Z(z)) + "\" stroke=\"#ececec\"/>";
    s += "<text x=\"" + P(left - 6) + "\" y=\"" + P(Z(z) + 4) + "\" text-anchor=\"end\">" +
         TickLabel(z, step) + "</text>";
  }
  s += "</g>";
  s += "<text x=\"" + P(left + pw / 2) + "\" y=\"" + P(height - 8) +
       "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#222\">X (m)</text>";
  s += "<text transform=\"translate(" + P(left - 48) + " " + P(kTop + ph / 2) +
       ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\" fill=\"#222\">" +
       std::string(top ? "Z (m), downwards" : "Y (m), up") + "</text>";
  auto project = [&](const std::vector<Vec3>& pts) {
    std::vector<std::pair<double, double>> out;
    out.reserve(pts.size());
    for (const Vec3& p : pts) out.emplace_back(X(p.x()), Z(p[v_axis]));
    return out;
  };
  Polyline(project(body.path), "#b8b8b8", 5, &s);
  for (const Vec3& t : body.targets) {
    s += "<circle cx=\"" + P(X(t.x())) + "\" cy=\"" + P(Z(t[v_axis])) + "\" r=\"1.6\" fill=\"#c0399b\"/>";
  }
  Polyline(project(body.trajectory), "#1f5fbf", 1.8, &s);
  for (size_t i = 0; i < body.keys.size(); ++i) {
    const Vec3& k = body.keys[i];
    s += "<rect x=\"" + P(X(k.x()) - 4) + "\" y=\"" + P(Z(k[v_axis]) - 4) +
         "\" width=\"8\" height=\"8\" fill=\"#333\"/>";
    if (body.keys.size() <= 30) {
      s += "<text x=\"" + P(X(k.x()) + 6) + "\" y=\"" + P(Z(k[v_axis]) - 6) +
           "\" font-size=\"11\" fill=\"#333\">" + std::to_string(i) + "</text>";
    }
  }
  if (!body.trajectory.empty()) {
    const Vec3& a = body.trajectory.front();
    const Vec3& b = body.trajectory.back();
    s += "<circle cx=\"" + P(X(a.x())) + "\" cy=\"" + P(Z(a[v_axis])) +
         "\" r=\"5\" fill=\"#2a9d3a\" stroke=\"#fff\" stroke-width=\"1\"/>";
    s += "<circle cx=\"" + P(X(b.x())) + "\" cy=\"" + P(Z(b[v_axis])) +
         "\" r=\"5\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2.5\"/>";
  }
  s += "<rect x=\"" + P(left) + "\" y=\"" + P(kTop) + "\" width=\"" + P(pw) + "\" height=\"" + P(ph) +
       "\" fill=\"none\" stroke=\"#888\"/>";
  s += Legend({{LegendItem::Kind::kLine, "#b8b8b8", "path"},
               {LegendItem::Kind::kSquare, "#333", "keys (numbered from 0)"},
               {LegendItem::Kind::kDot, "#c0399b", "target"},
               {LegendItem::Kind::kLine, "#1f5fbf", "body (frame origin)"},
               {LegendItem::Kind::kDot, "#2a9d3a", "start"},
               {LegendItem::Kind::kRing, "#d62728", "end"}},
              kLeft, 40);
  return s + "</svg>";
}

}  // namespace guidesim::report_svg
