#include "scene/model.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

namespace guidesim {
namespace {

// A non-negative count computed in double, saturated into the range of `max`.
std::int64_t Saturate(double count, std::int64_t max) {
  if (!(count > 0)) return 0;  // also NaN
  if (count >= static_cast<double>(max)) return max;
  return static_cast<std::int64_t>(count);
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

double FramesFor(double duration, double fps) { return std::floor(duration * fps + 1e-9) + 1; }

double StepsFor(double duration, double timestep) {
  return timestep > 0 ? std::ceil(duration / timestep - 1e-9) : 0;
}

std::int64_t Model::FrameCount64() const {
  return std::max<std::int64_t>(1, Saturate(FramesFor(duration, fps), INT64_MAX));
}

int Model::FrameCount() const {
  return static_cast<int>(std::min<std::int64_t>(FrameCount64(), INT_MAX));
}

std::int64_t Model::StepCount() const { return Saturate(StepsFor(duration, timestep), INT64_MAX); }

int Model::FindBody(const std::string& body_name) const {
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == body_name) return static_cast<int>(i);
  }
  return -1;
}

std::string FormatCount(double count) {
  char buf[64];
  if (std::abs(count) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", count);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", count);
  }
  return buf;
}

std::optional<Diagnostic> CheckCsvRows(const Model& model) {
  // In double: (steps + 1) x bodies may overflow int64 for a model built in code.
  const double steps = StepsFor(model.duration, model.timestep);
  const double rows = (std::max(steps, 0.0) + 1) * static_cast<double>(model.bodies.size());
  if (rows <= static_cast<double>(limits::kMaxCsvRows)) return std::nullopt;
  return Diagnostic{model.duration_loc,
                    "duration " + Num(model.duration) + " s at timestep " + Num(model.timestep) +
                        " s gives " + FormatCount(rows) + " telemetry rows (" +
                        FormatCount(std::max(steps, 0.0) + 1) + " times x " +
                        std::to_string(model.bodies.size()) +
                        " bodies); --csv is limited to " + FormatCount(limits::kMaxCsvRows) +
                        " rows (shorten the duration or lengthen the timestep)"};
}

std::vector<Vec3> WrittenTurns(const std::vector<std::optional<WrittenRotation>>& keys) {
  std::vector<Vec3> turns;
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    Vec3 turn = Vec3::Zero();
    if (keys[i] && keys[i + 1]) {
      const WrittenRotation& a = *keys[i];
      WrittenRotation b = *keys[i + 1];
      // A 0 angle is about any axis: the other key's.
      const Vec3 axis = a.angle != 0 ? a.axis : b.axis;
      if (b.angle == 0) b.axis = axis;
      if (b.axis.dot(axis) < 0) {  // the same axis the other way: -axis, -angle
        b.axis = -b.axis;
        b.angle = -b.angle;
      }
      if (axis.cross(b.axis).norm() < 1e-9) turn = axis * (b.angle - a.angle);
    }
    turns.push_back(turn);
  }
  return turns;
}

}  // namespace guidesim
