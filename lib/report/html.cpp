// report.html: one self-contained page (inline CSS, the plots as inline SVG, no script, nothing
// fetched), the red flags first. Every name from the scene goes through HtmlEscape.
#include <algorithm>
#include <string>

#include "report/report.h"
#include "report/svg.h"
#include "report/text.h"

namespace guidesim {

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

using report_text::Num;

constexpr const char* kStyle = R"css(
*{box-sizing:border-box}
body{margin:0;background:#eceae6;color:#222;font:14px/1.45 "DejaVu Sans","Liberation Sans",Arial,sans-serif}
main{max-width:1010px;margin:0 auto;padding:18px 24px 40px;background:#fff}
h1{font-size:24px;margin:6px 0 4px}
h2{font-size:19px;margin:30px 0 8px;padding-bottom:4px;border-bottom:1px solid #ddd}
h3{font-size:15px;margin:18px 0 6px;color:#333}
.meta{color:#555;margin:0 0 10px}
.flags{border:3px solid #c62828;background:#fdecea;border-radius:6px;padding:10px 18px 8px;margin:14px 0}
.flags h2{color:#b71c1c;border:none;margin:0 0 6px;padding:0;font-size:20px}
.flags ol{margin:0;padding-left:22px}
.flags li{color:#b71c1c;margin:6px 0}
.tag{display:inline-block;background:#c62828;color:#fff;font-weight:700;font-size:11px;letter-spacing:.04em;padding:1px 6px;border-radius:3px;margin-right:6px;text-transform:uppercase}
.noflags{border:2px solid #2e7d32;background:#edf7ed;color:#1b5e20;border-radius:6px;padding:8px 16px;margin:14px 0;font-weight:700}
ul.notes{list-style:none;padding:0;margin:10px 0}
ul.notes li{padding:5px 10px;margin:4px 0;border-left:4px solid}
li.amber{background:#fff4df;border-color:#e69500;color:#6b4500}
li.grey{background:#f3f3f3;border-color:#aaa;color:#444}
table{border-collapse:collapse;width:100%;font-size:13px;margin:6px 0 10px}
th,td{border:1px solid #d6d6d6;padding:4px 7px;text-align:left;vertical-align:top}
th{background:#f1f1ef}
table.figures th{width:32%;font-weight:600}
td.bad{color:#b71c1c;font-weight:700;background:#fdecea}
figure{margin:10px 0 16px}
figure svg{display:block;max-width:100%;height:auto;border:1px solid #e2e2e2}
figcaption{font-size:12px;color:#555;margin-top:3px}
footer{margin-top:30px;color:#666;font-size:12px;border-top:1px solid #ddd;padding-top:8px}
)css";

std::string Table(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string s = "<table class=\"figures\"><tbody>";
  for (const auto& [label, value] : rows) {
    s += "<tr><th>" + HtmlEscape(label) + "</th><td>" + HtmlEscape(value) + "</td></tr>";
  }
  return s + "</tbody></table>";
}

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + HtmlEscape(caption) + "</figcaption></figure>";
}

std::string BodySection(const ShotReport& r, const BodyReport& b) {
  using report_svg::Line;
  using report_svg::RefLine;
  using report_svg::TimePlot;
  std::string s = "<section class=\"body\" id=\"body-" + std::to_string(b.body) + "\"><h2>Body " +
                  HtmlEscape(b.name) + "</h2>";
  s += "<p class=\"meta\">" + HtmlEscape(report_text::ContactLine(b)) + "</p>";
  if (b.translation) s += "<h3>Translation actuator</h3>" + Table(report_text::ActuatorRows(b, *b.translation));
  if (b.rotation) s += "<h3>Rotation actuator</h3>" + Table(report_text::ActuatorRows(b, *b.rotation));

  auto base = [&](const std::string& title, const std::string& y_label) {
    TimePlot p;
    p.title = b.name + ": " + title;
    p.y_label = y_label;
    p.t0 = 0;
    p.t1 = r.duration;
    p.contacts = &b.contacts;
    p.spawns = &r.spawns;
    return p;
  };
  const std::string events =
      " Orange bands: the body in contact with another; dashed vertical lines: spawns.";
  if (b.translation) {
    const ActuatorReport& a = *b.translation;
    TimePlot p = base("distance to the path", "path_dist (m)");
    p.lines.push_back({"path_dist", "#1f5fbf", &b.path_dist, 1, 1.8});
    p.refs.push_back({"basic_distance " + Num(a.basic) + " m", "#d62728", a.basic});
    s += Figure(report_svg::RenderTimePlot(p),
                "path_dist: the distance of the guided point to the path, against the basic "
                "distance." + events);
  }
  if (b.rotation) {
    const ActuatorReport& a = *b.rotation;
    TimePlot p = base("angle to the rotation target", "rot_err (degrees)");
    p.lines.push_back({"rot_err", "#7b3fb5", &b.rot_err, RadToDeg(1.0), 1.8});
    p.refs.push_back({"basic_angle " + Num(RadToDeg(a.basic)) + "°", "#d62728", RadToDeg(a.basic)});
    s += Figure(report_svg::RenderTimePlot(p),
                "rot_err: the angle between the body's orientation and its rotation target." + events);
  }
  {
    TimePlot p = base("actuator effort", "effort (1 = saturated)");
    if (b.translation) p.lines.push_back({"|F| / max_force", "#1f5fbf", &b.force_ratio, 1, 1.6});
    if (b.rotation) p.lines.push_back({"|M| / max_torque", "#7b3fb5", &b.torque_ratio, 1, 1.3});
    p.refs.push_back({"1: saturated", "#d62728", 1.0});
    s += Figure(report_svg::RenderTimePlot(p),
                "The actuators' force and torque over their limits; at 1 the law's demand was "
                "clamped." + events);
  }
  if (b.translation) {
    const ActuatorReport& a = *b.translation;
    TimePlot p = base("sensed external force", "force (N)");
    p.lines.push_back({"|F_ext|", "#222222", &b.ext_norm, 1, 2.0});
    p.lines.push_back({"x", "#d62728", &b.ext_x, 1, 1.1});
    p.lines.push_back({"y (up)", "#2ca02c", &b.ext_y, 1, 1.1});
    p.lines.push_back({"z", "#1f77b4", &b.ext_z, 1, 1.1});
    if (a.limit <= 1.5 * std::max(a.ext_peak, 1e-9)) {
      p.refs.push_back({"max_force " + Num(a.limit) + " N", "#ff7f0e", a.limit});
    }
    s += Figure(report_svg::RenderTimePlot(p),
                "The sensor's estimate of the external force (gravity reads as -m g on y); the "
                "actuator cancels its lasting part when compensate is on." + events);
    s += Figure(report_svg::RenderPlaneView(b, b.name + ": top view (X-Z plane, seen from above)",
                                            report_svg::PlaneView::kTop),
                "The path (the spline the simulation follows), its keys, the target at each "
                "timestep and the body's frame origin, one scale on both axes; Y is up.");
    s += Figure(report_svg::RenderPlaneView(b, b.name + ": side view (X-Y plane, Y up)",
                                            report_svg::PlaneView::kSide),
                "The same from the side (seen from +Z): climbs, sags and falls.");
  }
  return s + "</section>";
}

}  // namespace

std::string ReportHtml(const ShotReport& r) {
  std::string s;
  s += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/><title>Shot report: " +
       HtmlEscape(r.scene_name) + "</title><style>" + kStyle + "</style></head>\n<body><main>\n";
  s += "<h1>Shot report: " + HtmlEscape(r.scene_name) + "</h1>\n<p class=\"meta\">" +
       HtmlEscape(report_text::MetaLine(r)) + "</p>\n";
  if (!r.flags.empty()) {
    s += "<section class=\"flags\" id=\"red-flags\"><h2>Red flags: " + std::to_string(r.flags.size()) +
         "</h2><ol>";
    for (const RedFlag& f : r.flags) {
      s += "<li class=\"flag\"><span class=\"tag\">" + std::string(report_text::FlagKindName(f.kind)) +
           "</span>" + HtmlEscape(f.message) + "</li>";
    }
    s += "</ol></section>\n";
  } else {
    s += "<p class=\"noflags\" id=\"red-flags\">No red flags: no actuator saturated more than " +
         Num(100 * report_thresholds::kSaturatedFlagShare) + "%" +
         " of the shot, every open path reached its last key, no body strayed beyond its basic "
         "distance.</p>\n";
  }
  if (!r.notes.empty()) {
    s += "<ul class=\"notes\">";
    for (const ReportNote& n : r.notes) {
      s += std::string("<li class=\"note ") + (n.level == NoteLevel::kAmber ? "amber" : "grey") +
           "\">" + HtmlEscape(n.message) + "</li>";
    }
    s += "</ul>\n";
  }
  if (!r.bodies.empty()) {
    s += "<section id=\"summary\"><h2>Summary</h2><table><thead><tr>";
    for (const std::string& h : report_text::SummaryHeader()) s += "<th>" + HtmlEscape(h) + "</th>";
    s += "</tr></thead><tbody>";
    for (const report_text::SummaryRow& row : report_text::SummaryRows(r)) {
      s += "<tr>";
      for (size_t i = 0; i < row.cells.size(); ++i) {
        const std::string cell = i == 0 ? "<a href=\"#body-" + std::to_string(row.body) + "\">" +
                                              HtmlEscape(row.cells[i]) + "</a>"
                                        : HtmlEscape(row.cells[i]);
        s += std::string(row.bad[i] ? "<td class=\"bad\">" : "<td>") + cell + "</td>";
      }
      s += "</tr>";
    }
    s += "</tbody></table></section>\n";
    for (const BodyReport& b : r.bodies) s += BodySection(r, b) + "\n";
  }
  s += "<footer>guidesim shot report. Definitions of every figure, the red flags and their "
       "thresholds: docs/report.md. Times in s, distances in m, angles in degrees, forces in N."
       "</footer>\n</main></body></html>\n";
  return s;
}

}  // namespace guidesim
