#pragma once
// The shot report (issue 12, point 3; docs/report.md): where the guidance strained. Fed the
// frames of a shot one by one (FrameSnapshot::samples, the guidance of every timestep, and
// FrameSnapshot::contacts), it keeps running figures and bounded plot series, then gives a
// ShotReport (the figures, testable) and two documents: a self-contained report.html (inline
// CSS, the plots as inline SVG, no script, nothing fetched) and report.md (the same figures as
// tables). Pure and deterministic: the same Model and frames give the same bytes.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "math/types.h"
#include "scene/model.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// What the report keeps, bounded whatever the length of the shot (docs/report.md, "Limits").
namespace report_limits {
// Time buckets per plotted series: a series keeps the smallest and largest value of each
// bucket of ceil((timesteps + 1) / kMaxPlotBuckets) timesteps, so a peak is never lost.
inline constexpr int kMaxPlotBuckets = 1000;
// Contact intervals kept per body for the plots (all of them are counted).
inline constexpr int kMaxContactIntervals = 200;
// Chords per key interval for a path's arc length (and its drawing in the top view).
inline constexpr int kPathChordsPerKey = 256;
// Points of a path drawn in the top view: fewer chords per key interval past it.
inline constexpr int kMaxPathPoints = 4096;
}  // namespace report_limits

// The red flags' and notes' thresholds (docs/report.md, "Red flags").
namespace report_thresholds {
inline constexpr double kSaturatedFlagShare = 0.5;   // red: saturated more than this share
inline constexpr double kSaturatedNoteShare = 0.1;   // amber: more than this, up to the flag
inline constexpr double kLateNoteRatio = 1.25;       // amber: arrival later than this x cruise
inline constexpr double kRotationLagNote = 2.0;      // amber: worst rot_err over this x basic
// "Over the basic distance (angle)": more than basic x (1 + this). A rotation target is kept
// at the basic angle up to the round-off of its search, so rot_err sits on it.
inline constexpr double kOverBasicTolerance = 1e-6;
}  // namespace report_thresholds

struct TimeInterval {
  double start = 0;              // unit: s
  double end = 0;                // unit: s (end >= start; a one-frame event has end == start)
};

// A polyline of (time, value) points: every sample when the shot has at most
// kMaxPlotBuckets timesteps, else the smallest and the largest value of each bucket, in time
// order.
struct PlotSeries {
  std::vector<double> t;         // unit: s
  std::vector<double> v;         // the series' unit
};

struct ActuatorReport {
  bool rotation = false;         // false: translation (force, m); true: rotation (torque, rad)
  double limit = 0;              // max_force (N) or max_torque (N m)
  double alpha = 0;
  double basic = 0;              // basic_distance (m) or basic_angle (rad)
  bool loop = false;
  std::int64_t steps = 0;        // samples: one per timestep the body was active, t = spawn included
  std::int64_t saturated_steps = 0;
  double saturated_share = 0;    // saturated_steps / steps (0 without samples)
  double peak_effort = 0;        // max |F| / max_force (or |M| / max_torque)
  double mean_effort = 0;        // mean of the same
  // path_dist (m) for translation, rot_err (rad) for rotation.
  double worst_error = 0;
  double worst_error_time = 0;   // the first time it was reached (s)
  double mean_error = 0;
  double worst_relative = 0;     // worst_error / basic
  double mean_relative = 0;      // mean_error / basic
  std::int64_t beyond_steps = 0;     // samples with the error over basic
  double beyond_time = 0;            // beyond_steps x timestep (s)
  TimeInterval longest_beyond;       // the longest run of consecutive samples over basic
  std::int64_t beyond_runs = 0;      // how many such runs
  // The target waited: samples whose target parameter did not advance from the previous
  // sample's (the first sample: from 0) while that one was not at the end of an open path.
  std::int64_t wait_steps = 0;
  double wait_time = 0;          // wait_steps x timestep (s)
  // Disabled (enabled: false, a script's disable): those samples are not waits. Counted in
  // all, and before the arrival (what the arrival's delay leaves out).
  std::int64_t disabled_steps = 0;
  double disabled_time = 0;      // disabled_steps x timestep (s)
  double disabled_before_arrival = 0;  // (s)
  std::string sync_group;        // the sync group the actuator is in ("" none)
  // Arrival (open paths only): the first sample whose target is at the end of the path and
  // whose body is within basic of the last key (translation: the frame origin's distance to
  // the last key; rotation: rot_err, the angle to the target, then the last key).
  bool target_reached_end = false;   // the target got to the end of the path at some time
  bool arrived = false;
  double arrival_time = 0;       // s (absolute shot time)
  double closest_to_end = 0;     // translation: min distance of the origin to the last key (m);
                                 // rotation: min rot_err while the target was at the end (rad)
  // The designer's keys at the cruise speed alpha basic / timestep (paper section 4.1).
  double path_length = 0;        // arc length of the spline (m, or rad of rotation); a loop: one lap
  double cruise_speed = 0;       // alpha x basic / timestep (m/s or rad/s)
  double cruise_time = 0;        // path_length / cruise_speed (s), counted from the spawn time
  // Translation only: the sensed external force |external_force| (N).
  double ext_peak = 0;
  double ext_peak_time = 0;      // s
  double ext_mean = 0;
};

struct BodyReport {
  int body = -1;                 // index in Model::bodies
  std::string name;
  double spawn_time = 0;         // s
  double first_time = 0, last_time = 0;  // of its samples (s)
  std::optional<ActuatorReport> translation, rotation;
  // Contact events: runs of consecutive timesteps during which the body touched another body
  // (GuideSample::in_contact), from the start of the run's first timestep to the end of its
  // last. Only the first kMaxContactIntervals are kept; contact_runs counts them all,
  // contact_steps the timesteps.
  std::vector<TimeInterval> contacts;
  std::int64_t contact_runs = 0;
  std::int64_t contact_steps = 0;
  // Plot series (decimated as PlotSeries says).
  PlotSeries path_dist;          // m
  PlotSeries force_ratio;        // |F| / max_force
  PlotSeries ext_norm, ext_x, ext_y, ext_z;  // N
  PlotSeries rot_err;            // rad
  PlotSeries torque_ratio;       // |M| / max_torque
  // Top view: the path sampled (kPathChordsPerKey chords per key interval, at most
  // kMaxPathPoints points), the keys, and the body frame
  // origin and the target, one per bucket (the first sample of each) and the last sample.
  std::vector<Vec3> path;
  std::vector<Vec3> keys;
  std::vector<Vec3> trajectory;
  std::vector<Vec3> targets;
};

enum class FlagKind {
  kSaturated,     // an actuator saturated more than kSaturatedFlagShare of its samples
  kNeverArrived,  // an open path whose last key was never reached
  kDeviation,     // worst path_dist over the basic distance
};

struct RedFlag {
  FlagKind kind = FlagKind::kSaturated;
  int body = -1;                 // index in Model::bodies
  bool rotation = false;         // which actuator
  double value = 0;              // the number: share (0..1), closest approach, worst/basic
  std::string message;           // plain text, the body's name in it (escape it for HTML)
};

enum class NoteLevel { kAmber, kGrey };

struct ReportNote {
  NoteLevel level = NoteLevel::kGrey;
  int body = -1;                 // -1: about the whole shot
  std::string message;
};

struct SpawnEvent {
  int body = -1;
  std::string name;
  double time = 0;               // s
};

struct ShotReport {
  std::string scene_name;
  std::string scene_file;
  double duration = 0, timestep = 0, fps = 0;  // s, s, 1/s
  int substeps = 0;
  std::int64_t frames = 0;       // frames fed
  std::int64_t samples = 0;      // guidance samples fed (all bodies)
  std::vector<SpawnEvent> spawns;    // bodies with 0 < spawn_time <= duration, in body order
  std::vector<BodyReport> bodies;    // the guided bodies, in body order
  std::vector<RedFlag> flags;        // in body order: translation then rotation
  std::vector<ReportNote> notes;
};

class ReportBuilder {
 public:
  // Copies what it needs of `model` (which need not outlive the builder).
  explicit ReportBuilder(const Model& model);
  ReportBuilder(const ReportBuilder&) = delete;
  ReportBuilder& operator=(const ReportBuilder&) = delete;
  ~ReportBuilder();  // out of line: Impl is defined in report.cpp

  // The next frame, in frame order. Samples of bodies without actuators are ignored.
  void AddFrame(const FrameSnapshot& frame);
  // The figures of the frames fed so far (it may be called again after more frames).
  ShotReport Build() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The two documents (docs/report.md). Every name from the scene is escaped.
std::string ReportHtml(const ShotReport& report);
std::string ReportMarkdown(const ShotReport& report);

// Text escaping, exposed for the tests: & < > " ' as entities (HTML); the same and the
// Markdown punctuation that would change a table (| \ ` * _ [ ] # and a leading -+) escaped.
std::string HtmlEscape(const std::string& text);
std::string MarkdownEscape(const std::string& text);

// The arc length of a key-frame path (one lap for a loop): m for a Cardinal spline (Gauss-
// Legendre, control/target.h PathLength, as the timed targets), rad for orientations (the
// angles of 256 chords per key interval, PathAngle).
double PathArcLength(const TranslationActuator& actuator);
double PathArcLength(const RotationActuator& actuator);

}  // namespace guidesim
