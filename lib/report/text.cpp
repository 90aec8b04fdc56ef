#include "report/text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace guidesim::report_text {

std::string Num(double v, int sig) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (v == 0) return "0";
  const double a = std::fabs(v);
  char buf[64];
  if (a >= 1e-3 && a < 1e7) {
    const int magnitude = static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, sig - 1 - magnitude);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
  }
  std::snprintf(buf, sizeof buf, "%.*e", std::max(0, sig - 1), v);
  return buf;
}

std::string Time(double t) {
  if (!std::isfinite(t) || std::fabs(t) >= 1e9) return Num(t);
  std::string s = Fixed(t, 3);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string Percent(double share) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * share);
  std::string s = buf;
  if (s == "-0.0%") s = "0.0%";
  return s;
}

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  // "-0.00" -> "0.00"
  bool zero = true;
  for (const char c : s) {
    if (c != '-' && c != '0' && c != '.') zero = false;
  }
  if (zero && !s.empty() && s[0] == '-') s.erase(0, 1);
  return s;
}

}  // namespace guidesim::report_text

namespace guidesim::report_text {
namespace {

// An error (m, or rad shown in degrees) with its unit.
std::string Err(const ActuatorReport& a, double v) {
  return a.rotation ? Num(RadToDeg(v)) + "°" : Num(v) + " m";
}

std::string Seconds(double t) { return Time(t) + " s"; }

std::string Steps(std::int64_t n) {
  return std::to_string(n) + (n == 1 ? " timestep" : " timesteps");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ActuatorRows(const BodyReport& body,
                                                               const ActuatorReport& a) {
  std::vector<std::pair<std::string, std::string>> rows;
  const bool rot = a.rotation;
  const std::string f = rot ? "|M|" : "|F|";
  const std::string limit_name = rot ? "max_torque" : "max_force";
  const std::string limit_unit = rot ? " N m" : " N";
  const std::string err = rot ? "rot_err" : "path_dist";
  const std::string basic = rot ? "basic_angle" : "basic_distance";
  rows.push_back({"samples", Steps(a.steps) + (a.steps > 0 ? ", from " + Seconds(body.first_time) +
                                                                  " to " + Seconds(body.last_time)
                                                            : std::string())});
  rows.push_back({"saturated (" + f + " clamped to " + limit_name + ")",
                  Percent(a.saturated_share) + " of the timesteps (" +
                      std::to_string(a.saturated_steps) + " of " + std::to_string(a.steps) +
                      "); " + limit_name + " " + Num(a.limit) + limit_unit});
  rows.push_back({"effort " + f + " / " + limit_name,
                  "peak " + Num(a.peak_effort) + ", mean " + Num(a.mean_effort)});
  rows.push_back({"worst " + err, Err(a, a.worst_error) + " at t = " + Seconds(a.worst_error_time) +
                                      ": " + Num(a.worst_relative) + " × " + basic + " (" +
                                      Err(a, a.basic) + ")"});
  rows.push_back({"mean " + err, Err(a, a.mean_error) + ": " + Num(a.mean_relative) + " × " + basic});
  if (a.beyond_steps > 0) {
    rows.push_back({err + " over " + basic,
                    Seconds(a.beyond_time) + " (" + Steps(a.beyond_steps) + ", " +
                        std::to_string(a.beyond_runs) + (a.beyond_runs == 1 ? " run" : " runs") +
                        "); the longest from " + Seconds(a.longest_beyond.start) + " to " +
                        Seconds(a.longest_beyond.end)});
  } else {
    rows.push_back({err + " over " + basic, "never"});
  }
  rows.push_back({"target waited", Seconds(a.wait_time) + " (" + Steps(a.wait_steps) + ")" +
                                       (a.sync_group.empty() ? "" : ", in sync group " + a.sync_group)});
  if (a.disabled_steps > 0) {
    rows.push_back({"disabled", Seconds(a.disabled_time) + " (" + Steps(a.disabled_steps) + ")"});
  }
  const std::string speed_unit = rot ? "°/s" : " m/s";
  const double speed = rot ? RadToDeg(a.cruise_speed) : a.cruise_speed;
  rows.push_back({std::string(a.loop ? "path (one lap)" : "path"),
                  "length " + Err(a, a.path_length) + "; cruise speed alpha × " + basic +
                      " / timestep = " + Num(speed) + speed_unit + "; " + Seconds(a.cruise_time) +
                      " at cruise speed"});
  std::string arrival;
  if (a.loop) {
    arrival = "none: the path is a loop";
  } else if (a.arrived) {
    const double taken = a.arrival_time - body.spawn_time - a.disabled_before_arrival;
    arrival = Seconds(a.arrival_time);
    if (body.spawn_time > 0) arrival += " (" + Seconds(a.arrival_time - body.spawn_time) + " after its spawn)";
    if (a.disabled_before_arrival > 0) {
      arrival += " (" + Seconds(a.disabled_before_arrival) + " of it disabled)";
    }
    arrival += "; at cruise speed " + Seconds(body.spawn_time + a.disabled_before_arrival + a.cruise_time);
    if (a.cruise_time > 0) arrival += ": " + Num(taken / a.cruise_time) + " × the cruise time";
  } else {
    arrival = "never (at cruise speed: " + Seconds(body.spawn_time + a.cruise_time) + "); ";
    if (!rot) {
      arrival += "closest to the last key " + Num(a.closest_to_end) + " m";
    } else if (a.target_reached_end) {
      arrival += "smallest angle to the last key " + Num(RadToDeg(a.closest_to_end)) + "°";
    }
    if (!rot) arrival += "; ";
    arrival += std::string("the target ") + (a.target_reached_end ? "reached" : "never reached") +
               " the end of the path";
  }
  rows.push_back({rot ? "arrival at the last orientation key" : "arrival at the last key", arrival});
  if (!rot) {
    rows.push_back({"sensed external force |F_ext|", "peak " + Num(a.ext_peak) + " N at t = " +
                                                        Seconds(a.ext_peak_time) + ", mean " +
                                                        Num(a.ext_mean) + " N"});
  }
  return rows;
}

std::vector<std::string> SummaryHeader() {
  return {"body",          "actuator",        "saturated",        "worst error / basic",
          "mean error / basic", "over basic", "target waited", "arrival",
          "at cruise speed", "peak sensed force"};
}

std::vector<SummaryRow> SummaryRows(const ShotReport& report) {
  std::vector<SummaryRow> out;
  for (const BodyReport& b : report.bodies) {
    for (const ActuatorReport* a : {b.translation ? &*b.translation : nullptr,
                                    b.rotation ? &*b.rotation : nullptr}) {
      if (!a) continue;
      SummaryRow r;
      r.body = b.body;
      auto cell = [&r](std::string text, bool bad) {
        r.cells.push_back(std::move(text));
        r.bad.push_back(bad);
      };
      cell(b.name, false);
      cell(a->rotation ? "rotation" : "translation", false);
      cell(Percent(a->saturated_share), a->saturated_share > report_thresholds::kSaturatedFlagShare);
      cell(Err(*a, a->worst_error) + " (" + Num(a->worst_relative) + " ×)",
           !a->rotation && a->beyond_steps > 0);
      cell(Err(*a, a->mean_error) + " (" + Num(a->mean_relative) + " ×)", false);
      cell(Seconds(a->beyond_time), false);
      cell(Seconds(a->wait_time), false);
      cell(a->loop ? "loop" : a->arrived ? Seconds(a->arrival_time) : "never",
           !a->loop && !a->arrived && a->steps > 0);
      cell(a->loop ? "lap " + Seconds(a->cruise_time) : Seconds(b.spawn_time + a->cruise_time), false);
      cell(a->rotation ? "—" : Num(a->ext_peak) + " N", false);
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::string MetaLine(const ShotReport& r) {
  return "scene " + r.scene_file + "; duration " + Seconds(r.duration) + ", timestep " +
         Seconds(r.timestep) + " × " + std::to_string(r.substeps) + " substeps, " + Num(r.fps) +
         " fps, " + std::to_string(r.frames) + " frames; " + std::to_string(r.bodies.size()) +
         (r.bodies.size() == 1 ? " guided body" : " guided bodies");
}

std::string ContactLine(const BodyReport& b) {
  std::string s;
  if (b.spawn_time > 0) s = "spawns at " + Seconds(b.spawn_time) + "; ";
  if (b.contact_steps == 0) return s + "no contact";
  return s + "in contact " + std::to_string(b.contact_steps) +
         (b.contact_steps == 1 ? " timestep" : " timesteps") + " (" +
         std::to_string(b.contact_runs) + (b.contact_runs == 1 ? " contact" : " contacts") + ")";
}

const char* FlagKindName(FlagKind kind) {
  switch (kind) {
    case FlagKind::kSaturated: return "saturated";
    case FlagKind::kNeverArrived: return "never arrived";
    case FlagKind::kDeviation: return "off the path";
  }
  return "?";
}

}  // namespace guidesim::report_text
