// The report's figures (report.h; definitions in docs/report.md): running sums, extremes and
// bounded plot series over the guidance samples of the frames fed, then the red flags.
#include "report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "control/target.h"
#include "math/spline.h"
#include "report/text.h"

namespace guidesim {

using report_text::Num;
using report_text::Percent;
using report_text::Time;

// One implementation of the paths' lengths for the sim's timed targets, check and report
// (control/target.h).
double PathArcLength(const TranslationActuator& actuator) {
  const CardinalSpline path(actuator.keys, actuator.tension, actuator.loop);
  return PathLength(path, path.MaxParam());
}

double PathArcLength(const RotationActuator& actuator) {
  const QuatSpline path(actuator.keys, actuator.loop, actuator.turns);
  return PathAngle(path, path.MaxParam());
}

namespace {

// One plotted series: the smallest and largest value of each bucket, in time order.
struct SeriesAcc {
  std::int64_t bucket = -1;
  double t_lo = 0, v_lo = 0, t_hi = 0, v_hi = 0;
  PlotSeries out;

  void Add(std::int64_t b, double t, double v) {
    if (!std::isfinite(v)) return;
    if (b != bucket) {
      Flush(&out);
      bucket = b;
      t_lo = t_hi = t;
      v_lo = v_hi = v;
      return;
    }
    if (v < v_lo) { v_lo = v; t_lo = t; }
    if (v > v_hi) { v_hi = v; t_hi = t; }
  }
  void Flush(PlotSeries* s) const {
    if (bucket < 0) return;
    auto push = [s](double t, double v) { s->t.push_back(t); s->v.push_back(v); };
    if (t_lo == t_hi) {
      push(t_lo, v_lo);
    } else if (t_lo < t_hi) {
      push(t_lo, v_lo);
      push(t_hi, v_hi);
    } else {
      push(t_hi, v_hi);
      push(t_lo, v_lo);
    }
  }
  PlotSeries Finished() const {
    PlotSeries s = out;
    Flush(&s);
    return s;
  }
};

// Points of the top view: the first sample of each bucket, and the last sample.
struct PointsAcc {
  std::int64_t bucket = -1;
  std::vector<Vec3> out;
  Vec3 last{0, 0, 0};
  bool last_pushed = false;

  void Add(std::int64_t b, const Vec3& p) {
    if (!p.allFinite()) return;
    last = p;
    last_pushed = b != bucket;
    if (last_pushed) {
      out.push_back(p);
      bucket = b;
    }
  }
  std::vector<Vec3> Finished() const {
    std::vector<Vec3> v = out;
    if (bucket >= 0 && !last_pushed) v.push_back(last);
    return v;
  }
};

struct ActuatorAcc {
  ActuatorReport r;
  double max_param = 0;          // the path's MaxParam()
  Vec3 last_key{0, 0, 0};        // translation
  double sum_effort = 0, sum_error = 0, sum_ext = 0;
  bool have_previous = false;
  double previous_u = 0;
  // The current run over basic.
  bool in_run = false;
  std::int64_t run_steps = 0;
  double run_start = 0, run_last = 0;
  std::int64_t longest_steps = 0;
  bool closest_set = false;

  // One sample: u the target's parameter, error path_dist or rot_err, effort |F|/Fmax.
  void Add(double t, double u, double error, double effort, bool saturated, double end_distance,
           bool off, double timestep) {
    ++r.steps;
    if (off) {
      ++r.disabled_steps;
      if (!r.arrived) r.disabled_before_arrival += timestep;
    }
    if (saturated) ++r.saturated_steps;
    sum_effort += effort;
    r.peak_effort = std::max(r.peak_effort, effort);
    sum_error += error;
    if (r.steps == 1 || error > r.worst_error) {
      r.worst_error = error;
      r.worst_error_time = t;
    }
    const double over = r.basic * (1 + report_thresholds::kOverBasicTolerance);
    if (error > over) {
      ++r.beyond_steps;
      if (!in_run) {
        in_run = true;
        ++r.beyond_runs;
        run_steps = 0;
        run_start = t;
      }
      ++run_steps;
      run_last = t;
      if (run_steps > longest_steps) {
        longest_steps = run_steps;
        r.longest_beyond = {run_start, run_last};
      }
    } else {
      in_run = false;
    }
    // Waiting: the parameter did not advance while the target was not at an open path's end.
    const double previous = have_previous ? previous_u : 0.0;
    const bool previous_at_end = !r.loop && previous >= max_param;
    if (!previous_at_end && u <= previous && !off) ++r.wait_steps;
    have_previous = true;
    previous_u = u;
    // Arrival.
    const bool at_end = !r.loop && u >= max_param;
    if (at_end) r.target_reached_end = true;
    if (!r.rotation) {
      if (!closest_set || end_distance < r.closest_to_end) r.closest_to_end = end_distance;
      closest_set = true;
    } else if (at_end) {
      if (!closest_set || end_distance < r.closest_to_end) r.closest_to_end = end_distance;
      closest_set = true;
    }
    if (at_end && !r.arrived && end_distance <= over) {
      r.arrived = true;
      r.arrival_time = t;
    }
  }
  void AddExternal(double t, double ext) {
    sum_ext += ext;
    if (r.steps == 1 || ext > r.ext_peak) {
      r.ext_peak = ext;
      r.ext_peak_time = t;
    }
  }
  ActuatorReport Finished(double timestep) const {
    ActuatorReport a = r;
    if (a.steps > 0) {
      const double n = static_cast<double>(a.steps);
      a.saturated_share = static_cast<double>(a.saturated_steps) / n;
      a.mean_effort = sum_effort / n;
      a.mean_error = sum_error / n;
      a.ext_mean = sum_ext / n;
    }
    if (a.basic > 0) {
      a.worst_relative = a.worst_error / a.basic;
      a.mean_relative = a.mean_error / a.basic;
    }
    a.beyond_time = static_cast<double>(a.beyond_steps) * timestep;
    a.wait_time = static_cast<double>(a.wait_steps) * timestep;
    a.disabled_time = static_cast<double>(a.disabled_steps) * timestep;
    return a;
  }
};

struct BodyAcc {
  BodyReport meta;               // name, body, spawn_time, path, keys
  std::optional<ActuatorAcc> translation, rotation;
  bool any_sample = false;
  double first_time = 0, last_time = 0;
  SeriesAcc path_dist, force_ratio, ext_norm, ext_x, ext_y, ext_z, rot_err, torque_ratio;
  PointsAcc trajectory, targets;
  std::vector<TimeInterval> contacts;
  std::int64_t contact_runs = 0, contact_steps = 0;
  bool last_in_contact = false;  // the body's previous sample
};

}  // namespace

struct ReportBuilder::Impl {
  ShotReport header;              // the scene's figures and spawns, copied: no Model kept
  double dt = 0;
  std::int64_t bucket_steps = 1;  // timesteps per plot bucket
  std::vector<int> slot;          // body index -> index in bodies, -1 when not guided
  std::vector<BodyAcc> bodies;
  std::int64_t frames = 0, samples = 0;

  explicit Impl(const Model& m) : dt(m.timestep) {
    header.scene_name = m.name;
    header.scene_file = m.file;
    header.duration = m.duration;
    header.timestep = m.timestep;
    header.fps = m.fps;
    header.substeps = m.substeps;
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const Body& b = m.bodies[i];
      if (b.spawn_time > 0 && b.spawn_time <= m.duration) {
        header.spawns.push_back({static_cast<int>(i), b.name, b.spawn_time});
      }
    }
    const std::int64_t steps = std::max<std::int64_t>(0, m.StepCount()) + 1;
    bucket_steps = std::max<std::int64_t>(
        1, (steps + report_limits::kMaxPlotBuckets - 1) / report_limits::kMaxPlotBuckets);
    slot.assign(m.bodies.size(), -1);
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const Body& b = m.bodies[i];
      if (b.is_static || (!b.translation && !b.rotation_actuator)) continue;
      slot[i] = static_cast<int>(bodies.size());
      BodyAcc& acc = bodies.emplace_back();
      acc.meta.body = static_cast<int>(i);
      acc.meta.name = b.name;
      acc.meta.spawn_time = b.spawn_time;
      if (b.translation) {
        const TranslationActuator& ta = *b.translation;
        ActuatorAcc& t = acc.translation.emplace();
        t.r.rotation = false;
        t.r.limit = ta.max_force;
        t.r.alpha = ta.alpha;
        t.r.basic = ta.basic_distance;
        t.r.loop = ta.loop;
        const CardinalSpline path(ta.keys, ta.tension, ta.loop);
        t.max_param = path.MaxParam();
        t.last_key = ta.keys.back();
        t.r.path_length = PathArcLength(ta);
        t.r.cruise_speed = dt > 0 ? ta.alpha * ta.basic_distance / dt : 0;
        t.r.cruise_time = t.r.cruise_speed > 0 ? t.r.path_length / t.r.cruise_speed : 0;
        acc.meta.keys = ta.keys;
        const std::int64_t intervals = static_cast<std::int64_t>(std::ceil(path.MaxParam()));
        const std::int64_t per_key = std::clamp<std::int64_t>(
            report_limits::kMaxPathPoints / std::max<std::int64_t>(1, intervals), 1,
            report_limits::kPathChordsPerKey);
        const std::int64_t n = per_key * intervals;
        for (std::int64_t k = 0; k <= n; ++k) {
          acc.meta.path.push_back(
              path.Eval(path.MaxParam() * static_cast<double>(k) / static_cast<double>(n)));
        }
      }
      if (b.rotation_actuator) {
        const RotationActuator& ra = *b.rotation_actuator;
        ActuatorAcc& r = acc.rotation.emplace();
        r.r.rotation = true;
        r.r.limit = ra.max_torque;
        r.r.alpha = ra.alpha;
        r.r.basic = ra.basic_angle;
        r.r.loop = ra.loop;
        const QuatSpline path(ra.keys, ra.loop, ra.turns);
        r.max_param = path.MaxParam();
        r.r.path_length = PathArcLength(ra);
        r.r.cruise_speed = dt > 0 ? ra.alpha * ra.basic_angle / dt : 0;
        r.r.cruise_time = r.r.cruise_speed > 0 ? r.r.path_length / r.r.cruise_speed : 0;
        if (ra.sync == RotationSync::kTranslation && acc.translation) {
          // Its keys are reached with the translation's: the translation's cruise time.
          r.r.cruise_time = acc.translation->r.cruise_time;
          r.r.cruise_speed = r.r.cruise_time > 0 ? r.r.path_length / r.r.cruise_time : 0;
        }
      }
    }
    // The sync groups the actuators are in: their waits may be the group's.
    for (const SyncGroup& g : m.sync_groups) {
      for (const SyncMember& member : g.members) {
        const int k = slot[static_cast<size_t>(member.actuator.body)];
        if (k < 0) continue;
        BodyAcc& acc = bodies[static_cast<size_t>(k)];
        std::optional<ActuatorAcc>& a =
            member.actuator.kind == ActuatorKind::kTranslation ? acc.translation : acc.rotation;
        if (a) a->r.sync_group = g.name;
      }
    }
  }

  std::int64_t BucketOf(double t) const {
    if (!(dt > 0) || !std::isfinite(t)) return 0;
    const std::int64_t step = std::max<std::int64_t>(0, std::llround(t / dt));
    return std::min<std::int64_t>(step / bucket_steps, report_limits::kMaxPlotBuckets - 1);
  }

  void AddSample(const GuideSample& s) {
    if (s.body < 0 || static_cast<size_t>(s.body) >= slot.size()) return;
    const int k = slot[static_cast<size_t>(s.body)];
    if (k < 0) return;
    BodyAcc& b = bodies[static_cast<size_t>(k)];
    ++samples;
    if (!b.any_sample) b.first_time = s.time;
    b.any_sample = true;
    b.last_time = s.time;
    const std::int64_t bucket = BucketOf(s.time);
    if (b.translation && s.has_translation) {
      ActuatorAcc& a = *b.translation;
      const double effort = a.r.limit > 0 ? s.force.norm() / a.r.limit : 0;
      a.Add(s.time, s.target_u, s.path_dist, effort, s.force_saturated,
            (s.position - a.last_key).norm(), s.translation_off, dt);
      const double ext = s.external_force.norm();
      a.AddExternal(s.time, ext);
      b.path_dist.Add(bucket, s.time, s.path_dist);
      b.force_ratio.Add(bucket, s.time, effort);
      b.ext_norm.Add(bucket, s.time, ext);
      b.ext_x.Add(bucket, s.time, s.external_force.x());
      b.ext_y.Add(bucket, s.time, s.external_force.y());
      b.ext_z.Add(bucket, s.time, s.external_force.z());
      b.targets.Add(bucket, s.target);
    }
    if (b.rotation && s.has_rotation) {
      ActuatorAcc& a = *b.rotation;
      const double effort = a.r.limit > 0 ? s.torque.norm() / a.r.limit : 0;
      a.Add(s.time, s.target_ru, s.rot_err, effort, s.torque_saturated, s.rot_err,
            s.rotation_off, dt);
      b.rot_err.Add(bucket, s.time, s.rot_err);
      b.torque_ratio.Add(bucket, s.time, effort);
    }
    b.trajectory.Add(bucket, s.position);
    AddContact(b, s);
  }

  // A sample in contact extends the run of the body's previous sample, or starts one at the
  // start of its timestep (time - dt).
  void AddContact(BodyAcc& b, const GuideSample& s) {
    if (!s.in_contact) {
      b.last_in_contact = false;
      return;
    }
    ++b.contact_steps;
    if (b.last_in_contact) {
      if (b.contact_runs <= report_limits::kMaxContactIntervals) b.contacts.back().end = s.time;
    } else {
      ++b.contact_runs;
      if (b.contact_runs <= report_limits::kMaxContactIntervals) {
        b.contacts.push_back({std::max(0.0, s.time - dt), s.time});
      }
    }
    b.last_in_contact = true;
  }
};

ReportBuilder::ReportBuilder(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
ReportBuilder::~ReportBuilder() = default;

void ReportBuilder::AddFrame(const FrameSnapshot& frame) {
  ++impl_->frames;
  for (const GuideSample& s : frame.samples) impl_->AddSample(s);
}

namespace {

const char* ActuatorName(bool rotation) { return rotation ? "rotation" : "translation"; }

void FlagsOf(const BodyReport& b, const ActuatorReport& a, ShotReport* out) {
  using namespace report_thresholds;
  const std::string who = b.name + ": the " + ActuatorName(a.rotation) + " actuator";
  const char* limit_name = a.rotation ? "max_torque" : "max_force";
  const char* limit_unit = a.rotation ? "N m" : "N";
  if (a.steps == 0) return;
  if (a.saturated_share > kSaturatedFlagShare) {
    out->flags.push_back(
        {FlagKind::kSaturated, b.body, a.rotation, a.saturated_share,
         who + " was saturated " + Percent(a.saturated_share) + " of the shot (" +
             std::to_string(a.saturated_steps) + " of " + std::to_string(a.steps) +
             " timesteps), more than " + Num(100 * kSaturatedFlagShare) + "%: its " + limit_name +
             " of " + Num(a.limit) + " " + limit_unit +
             " is too weak for what the path asks (raise it, or lower alpha)"});
  } else if (a.saturated_share > kSaturatedNoteShare) {
    out->notes.push_back({NoteLevel::kAmber, b.body,
                          who + " was saturated " + Percent(a.saturated_share) + " of the shot (" +
                              std::to_string(a.saturated_steps) + " of " +
                              std::to_string(a.steps) + " timesteps)"});
  }
  if (!a.loop && !a.arrived) {
    std::string why;
    if (!a.rotation) {
      why = "the closest it came was " + Num(a.closest_to_end) + " m (basic distance " +
            Num(a.basic) + " m)";
      if (!a.target_reached_end) why += "; its target never reached the end of the path";
    } else if (a.target_reached_end) {
      why = "the smallest angle to it was " + Num(RadToDeg(a.closest_to_end)) +
            "° (basic angle " + Num(RadToDeg(a.basic)) + "°)";
    } else {
      why = "its target never reached the end of the orientation path";
    }
    out->flags.push_back({FlagKind::kNeverArrived, b.body, a.rotation, a.closest_to_end,
                          b.name + " never reached its last " +
                              (a.rotation ? "orientation key" : "key") +
                              " by the end of the shot (t = " + Time(b.last_time) + " s): " + why});
  }
  if (!a.rotation && a.beyond_steps > 0) {
    out->flags.push_back(
        {FlagKind::kDeviation, b.body, false, a.worst_relative,
         b.name + " strayed up to " + Num(a.worst_error) + " m from its path (at t = " +
             Time(a.worst_error_time) + " s), " + Num(a.worst_relative) +
             " × its basic distance of " + Num(a.basic) + " m; it was farther than the basic "
             "distance for " + Time(a.beyond_time) + " s in all (" + std::to_string(a.beyond_steps) +
             " timesteps, " + std::to_string(a.beyond_runs) + (a.beyond_runs == 1 ? " time" : " times") +
             "), the longest from " + Time(a.longest_beyond.start) + " s to " +
             Time(a.longest_beyond.end) + " s"});
  }
  if (a.arrived && a.cruise_time > 0) {
    const double taken = a.arrival_time - b.spawn_time - a.disabled_before_arrival;
    if (taken > kLateNoteRatio * a.cruise_time) {
      out->notes.push_back(
          {NoteLevel::kAmber, b.body,
           b.name + " reached its last " + (a.rotation ? "orientation key" : "key") + " at " +
               Time(a.arrival_time) + " s, " + Num(taken / a.cruise_time) + " × the " +
               Num(a.cruise_time) + " s its keys take at the cruise speed" +
               (a.disabled_before_arrival > 0
                    ? " (not counting the " + Time(a.disabled_before_arrival) + " s it was disabled)"
                    : "")});
    }
  }
  if (a.rotation && a.basic > 0 && a.worst_error > kRotationLagNote * a.basic) {
    out->notes.push_back({NoteLevel::kAmber, b.body,
                          b.name + ": the orientation lagged up to " +
                              Num(RadToDeg(a.worst_error)) + "° behind its target (at t = " +
                              Time(a.worst_error_time) + " s), " + Num(a.worst_relative) +
                              " × the basic angle of " + Num(RadToDeg(a.basic)) + "°"});
  }
  if (a.wait_steps > 0) {
    out->notes.push_back({NoteLevel::kGrey, b.body,
                          b.name + ": the " + ActuatorName(a.rotation) + " target waited " +
                              Time(a.wait_time) + " s (" + std::to_string(a.wait_steps) +
                              " timesteps) for the body to come within the basic " +
                              (a.rotation ? "angle" : "distance") +
                              (a.sync_group.empty() ? ""
                                                    : ", or for its sync group '" + a.sync_group + "'")});
  }
  if (a.disabled_steps > 0) {
    out->notes.push_back({NoteLevel::kGrey, b.body,
                          b.name + ": the " + ActuatorName(a.rotation) + " actuator was disabled " +
                              Time(a.disabled_time) + " s (" + std::to_string(a.disabled_steps) +
                              " timesteps: enabled: false, or disabled by a script)"});
  }
}

}  // namespace

ShotReport ReportBuilder::Build() const {
  const Impl& m = *impl_;
  ShotReport r = m.header;
  r.frames = m.frames;
  r.samples = m.samples;
  for (const BodyAcc& acc : m.bodies) {
    BodyReport b = acc.meta;
    b.first_time = acc.first_time;
    b.last_time = acc.last_time;
    if (acc.translation) b.translation = acc.translation->Finished(m.dt);
    if (acc.rotation) b.rotation = acc.rotation->Finished(m.dt);
    b.contacts = acc.contacts;
    b.contact_runs = acc.contact_runs;
    b.contact_steps = acc.contact_steps;
    b.path_dist = acc.path_dist.Finished();
    b.force_ratio = acc.force_ratio.Finished();
    b.ext_norm = acc.ext_norm.Finished();
    b.ext_x = acc.ext_x.Finished();
    b.ext_y = acc.ext_y.Finished();
    b.ext_z = acc.ext_z.Finished();
    b.rot_err = acc.rot_err.Finished();
    b.torque_ratio = acc.torque_ratio.Finished();
    b.trajectory = acc.trajectory.Finished();
    b.targets = acc.targets.Finished();
    r.bodies.push_back(std::move(b));
  }
  for (const BodyReport& b : r.bodies) {
    const bool sampled =
        (b.translation && b.translation->steps > 0) || (b.rotation && b.rotation->steps > 0);
    if (!sampled) {
      r.notes.push_back({NoteLevel::kGrey, b.body,
                         b.name + ": no guidance sample (the body never became active in the "
                         "frames given)"});
      continue;
    }
    if (b.translation) FlagsOf(b, *b.translation, &r);
    if (b.rotation) FlagsOf(b, *b.rotation, &r);
  }
  if (r.bodies.empty()) {
    r.notes.push_back({NoteLevel::kGrey, -1,
                       "no guided body: no body of the scene has an actuator, so there is no "
                       "guidance to report on"});
  }
  return r;
}

}  // namespace guidesim
