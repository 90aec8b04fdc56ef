// The shot report's figures from closed forms on synthetic snapshots (GuideSamples built by
// hand), its red flags exactly when their condition holds, the HTML's escaping and
// well-formedness, determinism (docs/report.md).
#include "report/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace guidesim {
namespace {

constexpr double kDt = 0.02;

// A scene of a floor and one ball guided along a straight path from (0,0,0) to `end`.
Model StraightModel(const Vec3& end = Vec3(3, 4, 0), double duration = 2.0) {
  Model m;
  m.file = "synthetic.yaml";
  m.name = "synthetic";
  m.duration = duration;
  m.timestep = kDt;
  m.substeps = 10;
  m.fps = 25;
  Body floor;
  floor.name = "floor";
  floor.is_static = true;
  floor.shape.kind = ShapeKind::kPlane;
  m.bodies.push_back(floor);
  Body ball;
  ball.name = "ball";
  ball.shape.kind = ShapeKind::kSphere;
  ball.shape.radius = 0.25;
  TranslationActuator ta;
  ta.max_force = 10;
  ta.alpha = 0.2;
  ta.basic_distance = 0.5;
  ta.keys = {Vec3(0, 0, 0), end};
  ball.translation = ta;
  m.bodies.push_back(ball);
  return m;
}

// A sample of body 1 at step k.
GuideSample Sample(int k, double u, double path_dist, bool saturated = false,
                   const Vec3& position = Vec3(0, 0, 0)) {
  GuideSample s;
  s.body = 1;
  s.time = k * kDt;
  s.position = position;
  s.has_translation = true;
  s.target_u = u;
  s.path_dist = path_dist;
  s.force = Vec3(saturated ? 10 : 5, 0, 0);
  s.force_saturated = saturated;
  s.external_force = Vec3(0, -9.81, 0);
  return s;
}

// Frames of one sample each (frame i holds the sample of step i).
ShotReport Build(const Model& m, const std::vector<GuideSample>& samples) {
  ReportBuilder b(m);
  for (size_t i = 0; i < samples.size(); ++i) {
    FrameSnapshot f;
    f.frame = static_cast<std::int64_t>(i);
    f.time = samples[i].time;
    f.samples.push_back(samples[i]);
    b.AddFrame(f);
  }
  return b.Build();
}

int CountFlags(const ShotReport& r, FlagKind kind) {
  int n = 0;
  for (const RedFlag& f : r.flags) n += f.kind == kind ? 1 : 0;
  return n;
}

// Samples that arrive cleanly: the target advances every step, reaches the end (u = 1) at
// step 9, the body at the last key from step 9; path_dist small; nothing saturated.
std::vector<GuideSample> CleanRun(int n = 20) {
  std::vector<GuideSample> s;
  for (int k = 0; k < n; ++k) {
    const double u = std::min(1.0, 0.1 * (k + 1));
    const Vec3 p = k >= 9 ? Vec3(3, 4, 0) : Vec3(0.3 * k, 0.4 * k, 0);
    s.push_back(Sample(k, u, 0.01, false, p));
  }
  return s;
}

TEST(ReportTest, CruiseTimeOfAStraightTwoKeyPathIsLengthOverAlphaDOverDt) {
  // |(3, 4, 0)| = 5 m; cruise speed 0.2 x 0.5 / 0.02 = 5 m/s: 1 s.
  const ShotReport r = Build(StraightModel(), CleanRun());
  ASSERT_EQ(r.bodies.size(), 1u);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_NEAR(a.path_length, 5.0, 1e-12);
  EXPECT_NEAR(a.cruise_speed, 5.0, 1e-12);
  EXPECT_NEAR(a.cruise_time, 1.0, 1e-12);
  // A tension makes the parameterisation uneven, not the straight path longer.
  Model m = StraightModel();
  m.bodies[1].translation->tension = 0.6;
  EXPECT_NEAR(PathArcLength(*m.bodies[1].translation), 5.0, 1e-12);
}

TEST(ReportTest, ArcLengthOfAQuarterTurnIsHalfPi) {
  RotationActuator ra;
  ra.keys = {Quat::Identity(), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))};
  EXPECT_NEAR(PathArcLength(ra), kPi / 2, 1e-9);
}

TEST(ReportTest, SaturationShareIsSaturatedOverSamples) {
  std::vector<GuideSample> s = CleanRun(20);
  for (int k : {1, 4, 9}) s[static_cast<size_t>(k)].force_saturated = true;
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_EQ(a.steps, 20);
  EXPECT_EQ(a.saturated_steps, 3);
  EXPECT_DOUBLE_EQ(a.saturated_share, 0.15);
  EXPECT_EQ(CountFlags(r, FlagKind::kSaturated), 0);
  // 15 % is an amber note, not a flag.
  bool amber = false;
  for (const ReportNote& n : r.notes) amber |= n.level == NoteLevel::kAmber &&
                                               n.message.find("saturated 15.0%") != std::string::npos;
  EXPECT_TRUE(amber);
}

TEST(ReportTest, SaturationFlagExactlyAboveHalf) {
  std::vector<GuideSample> s = CleanRun(20);
  for (int k = 0; k < 10; ++k) s[static_cast<size_t>(k)].force_saturated = true;
  {
    const ShotReport r = Build(StraightModel(), s);  // exactly 50 %: not more than half
    EXPECT_EQ(CountFlags(r, FlagKind::kSaturated), 0);
    EXPECT_TRUE(r.flags.empty());
  }
  s[10].force_saturated = true;  // 11 of 20 = 55 %
  const ShotReport r = Build(StraightModel(), s);
  ASSERT_EQ(r.flags.size(), 1u);
  EXPECT_EQ(r.flags[0].kind, FlagKind::kSaturated);
  EXPECT_EQ(r.flags[0].body, 1);
  EXPECT_FALSE(r.flags[0].rotation);
  EXPECT_DOUBLE_EQ(r.flags[0].value, 0.55);
  EXPECT_NE(r.flags[0].message.find("ball: the translation actuator was saturated 55.0% of the "
                                    "shot (11 of 20 timesteps)"),
            std::string::npos)
      << r.flags[0].message;
  EXPECT_NE(r.flags[0].message.find("max_force of 10 N"), std::string::npos);
}

TEST(ReportTest, WorstAndMeanPathDistRelativeToTheBasicDistance) {
  std::vector<GuideSample> s = CleanRun(10);
  const double d[] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.3, 0.2, 0.1, 0.0, 0.4};
  for (int k = 0; k < 10; ++k) s[static_cast<size_t>(k)].path_dist = d[k];
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_DOUBLE_EQ(a.worst_error, 0.4);
  EXPECT_DOUBLE_EQ(a.worst_error_time, 4 * kDt);  // the first time it was reached
  EXPECT_NEAR(a.mean_error, 0.2, 1e-15);
  EXPECT_NEAR(a.worst_relative, 0.8, 1e-15);
  EXPECT_NEAR(a.mean_relative, 0.4, 1e-15);
  EXPECT_EQ(a.beyond_steps, 0);
  EXPECT_EQ(CountFlags(r, FlagKind::kDeviation), 0);
}

TEST(ReportTest, DeviationFlagExactlyBeyondTheBasicDistanceWithItsDuration) {
  std::vector<GuideSample> s = CleanRun(20);
  s[3].path_dist = 0.5;  // exactly D: not beyond
  {
    const ShotReport r = Build(StraightModel(), s);
    EXPECT_EQ(CountFlags(r, FlagKind::kDeviation), 0);
    EXPECT_EQ(r.bodies[0].translation->beyond_steps, 0);
  }
  // Beyond at steps 5..8 (4 steps) and 12..13 (2 steps): 6 timesteps = 0.12 s, two runs, the
  // longest from 0.1 s to 0.16 s; the worst 1.5 m at 0.14 s = 3 x D.
  for (int k : {5, 6, 8, 12, 13}) s[static_cast<size_t>(k)].path_dist = 0.6;
  s[7].path_dist = 1.5;
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_EQ(a.beyond_steps, 6);
  EXPECT_NEAR(a.beyond_time, 0.12, 1e-15);
  EXPECT_EQ(a.beyond_runs, 2);
  EXPECT_DOUBLE_EQ(a.longest_beyond.start, 5 * kDt);
  EXPECT_DOUBLE_EQ(a.longest_beyond.end, 8 * kDt);
  ASSERT_EQ(CountFlags(r, FlagKind::kDeviation), 1);
  ASSERT_EQ(r.flags.size(), 1u);
  EXPECT_DOUBLE_EQ(r.flags[0].value, 3.0);
  EXPECT_EQ(r.flags[0].message,
            "ball strayed up to 1.5 m from its path (at t = 0.14 s), 3 × its basic distance of "
            "0.5 m; it was farther than the basic distance for 0.12 s in all (6 timesteps, 2 "
            "times), the longest from 0.1 s to 0.16 s");
}

TEST(ReportTest, WaitingTimeCountsStepsWhoseTargetDidNotAdvanceBeforeTheEnd) {
  // u: 0 (from 0: waited), 0.1, 0.1 (waited), 0.2, 0.2, 0.2 (waited twice), 1 (the end), then
  // at the end: not waiting.
  const double u[] = {0, 0.1, 0.1, 0.2, 0.2, 0.2, 1, 1, 1};
  std::vector<GuideSample> s;
  for (int k = 0; k < 9; ++k) s.push_back(Sample(k, u[k], 0.01, false, Vec3(3, 4, 0)));
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_EQ(a.wait_steps, 4);
  EXPECT_NEAR(a.wait_time, 4 * kDt, 1e-15);
}

TEST(ReportTest, ALoopHasNoEndSoATargetPastTheKeyCountStillWaits) {
  Model m = StraightModel();
  m.bodies[1].translation->keys = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 2)};
  m.bodies[1].translation->loop = true;  // MaxParam = 3
  const double u[] = {2.5, 3.0, 3.0, 3.5, 4.0, 4.0};
  std::vector<GuideSample> s;
  for (int k = 0; k < 6; ++k) s.push_back(Sample(k, u[k], 0.01));
  const ShotReport r = Build(m, s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_EQ(a.wait_steps, 2);
  EXPECT_FALSE(a.arrived);
  EXPECT_EQ(CountFlags(r, FlagKind::kNeverArrived), 0);  // a loop has no last key
}

TEST(ReportTest, ArrivalIsTheFirstSampleAtTheEndAndWithinTheBasicDistance) {
  // The target at the end from step 6; the body within D (0.5 m) of (3, 4, 0) from step 9.
  std::vector<GuideSample> s;
  for (int k = 0; k < 15; ++k) {
    const double u = std::min(1.0, (k + 1) / 6.0);
    const double gap = std::max(0.0, 1.0 - 0.1 * (k - 4));  // 1 m at step 4, 0.5 at 9, 0 at 14
    s.push_back(Sample(k, u, 0.01, false, Vec3(3, 4 - gap, 0)));
  }
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_TRUE(a.target_reached_end);
  ASSERT_TRUE(a.arrived);
  EXPECT_DOUBLE_EQ(a.arrival_time, 9 * kDt);
  EXPECT_EQ(CountFlags(r, FlagKind::kNeverArrived), 0);
}

TEST(ReportTest, NeverArrivedFlagWithTheClosestApproach) {
  // The target reaches the end, the body stops 0.8 m short of the last key.
  std::vector<GuideSample> s;
  for (int k = 0; k < 12; ++k) {
    s.push_back(Sample(k, std::min(1.0, 0.2 * (k + 1)), 0.01, false,
                       Vec3(3, 4 - std::max(0.8, 2.0 - 0.2 * k), 0)));
  }
  const ShotReport r = Build(StraightModel(), s);
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_FALSE(a.arrived);
  EXPECT_NEAR(a.closest_to_end, 0.8, 1e-12);
  ASSERT_EQ(r.flags.size(), 1u);
  EXPECT_EQ(r.flags[0].kind, FlagKind::kNeverArrived);
  EXPECT_EQ(r.flags[0].message,
            "ball never reached its last key by the end of the shot (t = 0.22 s): the closest it "
            "came was 0.8 m (basic distance 0.5 m)");
  // The same body within D of the key but with the target never at the end: still never.
  for (GuideSample& g : s) g.target_u = 0.5, g.position = Vec3(3, 4, 0);
  const ShotReport r2 = Build(StraightModel(), s);
  ASSERT_EQ(CountFlags(r2, FlagKind::kNeverArrived), 1);
  EXPECT_NE(r2.flags[0].message.find("its target never reached the end of the path"),
            std::string::npos);
}

TEST(ReportTest, ArrivalIsSetAgainstTheCruiseTimeFromTheSpawn) {
  // Spawned at 0.2 s; cruise time 1 s (5 m at 5 m/s). Arriving at 1.6 s is 1.4 x the cruise
  // time after the spawn (an amber note, over 1.25 x); at 1.3 s, 1.1 x (no note).
  Model m = StraightModel();
  m.bodies[1].spawn_time = 0.2;
  for (const int arrive : {80, 65}) {
    std::vector<GuideSample> s;
    for (int k = 10; k <= 90; ++k) {
      const bool there = k >= arrive;
      s.push_back(Sample(k, there ? 1.0 : 0.01 * k, 0.01, false,
                         there ? Vec3(3, 4, 0) : Vec3(0, 0, 0)));
    }
    const ShotReport r = Build(m, s);
    const ActuatorReport& a = *r.bodies[0].translation;
    ASSERT_TRUE(a.arrived);
    EXPECT_DOUBLE_EQ(a.arrival_time, arrive * kDt);
    EXPECT_EQ(a.steps, 81);
    EXPECT_TRUE(r.flags.empty());
    bool late = false;
    for (const ReportNote& n : r.notes) late |= n.message.find("reached its last key") != std::string::npos;
    EXPECT_EQ(late, arrive == 80);
    if (arrive == 80) {
      EXPECT_EQ(r.notes[0].message,
                "ball reached its last key at 1.6 s, 1.4 × the 1 s its keys take at the cruise speed");
    }
  }
}

TEST(ReportTest, ACleanShotHasNoRedFlag) {
  const ShotReport r = Build(StraightModel(), CleanRun());
  EXPECT_TRUE(r.flags.empty());
  const ActuatorReport& a = *r.bodies[0].translation;
  EXPECT_TRUE(a.arrived);
  EXPECT_DOUBLE_EQ(a.arrival_time, 9 * kDt);
  const std::string html = ReportHtml(r);
  EXPECT_NE(html.find("No red flags"), std::string::npos);
  EXPECT_EQ(html.find("class=\"flags\""), std::string::npos);
}

TEST(ReportTest, RotationFiguresFromRotErrAndTheRotationTarget) {
  Model m = StraightModel();
  RotationActuator ra;
  ra.max_torque = 2;
  ra.alpha = 0.3;
  ra.basic_angle = DegToRad(10);
  ra.keys = {Quat::Identity(), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))};
  m.bodies[1].rotation_actuator = ra;
  std::vector<GuideSample> s = CleanRun(10);
  for (int k = 0; k < 10; ++k) {
    GuideSample& g = s[static_cast<size_t>(k)];
    g.has_rotation = true;
    g.target_ru = k < 3 ? 0.0 : std::min(1.0, 0.2 * k);  // waits at 0 for steps 0..2
    g.rot_err = DegToRad(k < 3 ? 25.0 : 5.0);             // 2.5 x the basic angle, then 0.5 x
    g.torque = Vec3(0, k < 5 ? 2 : 1, 0);
    g.torque_saturated = k < 5;
  }
  const ShotReport r = Build(m, s);
  const ActuatorReport& a = *r.bodies[0].rotation;
  EXPECT_TRUE(a.rotation);
  EXPECT_DOUBLE_EQ(a.saturated_share, 0.5);
  EXPECT_NEAR(a.worst_relative, 2.5, 1e-12);
  EXPECT_EQ(a.wait_steps, 3);
  EXPECT_NEAR(a.path_length, kPi / 2, 1e-9);
  EXPECT_NEAR(a.cruise_time, (kPi / 2) / (0.3 * DegToRad(10) / kDt), 1e-9);
  ASSERT_TRUE(a.arrived);
  EXPECT_DOUBLE_EQ(a.arrival_time, 5 * kDt);  // target_ru reaches 1 at step 5
  // Saturated exactly half: no flag; rot_err over its basic angle is no deviation flag, but
  // over twice is an amber note.
  EXPECT_TRUE(r.flags.empty());
  bool lag = false;
  for (const ReportNote& n : r.notes) lag |= n.message.find("orientation lagged up to 25°") != std::string::npos;
  EXPECT_TRUE(lag);
}

TEST(ReportTest, ContactRunsBecomeIntervalsOfTimesteps) {
  std::vector<GuideSample> s = CleanRun(10);
  // In contact during the timesteps ending at samples 2, 3, 4 and 7.
  for (int k : {2, 3, 4, 7}) s[static_cast<size_t>(k)].in_contact = true;
  const ShotReport r = Build(StraightModel(), s);
  const BodyReport& b = r.bodies[0];
  EXPECT_EQ(b.contact_steps, 4);
  EXPECT_EQ(b.contact_runs, 2);
  ASSERT_EQ(b.contacts.size(), 2u);
  EXPECT_DOUBLE_EQ(b.contacts[0].start, 1 * kDt);  // the timestep ending at sample 2 starts at 1 dt
  EXPECT_DOUBLE_EQ(b.contacts[0].end, 4 * kDt);
  EXPECT_DOUBLE_EQ(b.contacts[1].start, 6 * kDt);
  EXPECT_DOUBLE_EQ(b.contacts[1].end, 7 * kDt);
}

TEST(ReportTest, LongShotsKeepBoundedSeriesAndTheirPeaks) {
  // 100 s at 0.001 s: 100001 samples, 1000 buckets of 101 steps; one spike at step 54321.
  Model m = StraightModel(Vec3(3, 4, 0), 100.0);
  m.timestep = 0.001;
  ReportBuilder b(m);
  FrameSnapshot f;
  for (int k = 0; k <= 100000; ++k) {
    GuideSample g = Sample(0, 0.5, k == 54321 ? 7.0 : 0.01);
    g.time = k * 0.001;
    f.samples.push_back(g);
    if (f.samples.size() == 1000 || k == 100000) {
      b.AddFrame(f);
      ++f.frame;
      f.samples.clear();
    }
  }
  const ShotReport r = b.Build();
  const BodyReport& body = r.bodies[0];
  EXPECT_EQ(body.translation->steps, 100001);
  EXPECT_LE(body.path_dist.t.size(), 2u * report_limits::kMaxPlotBuckets);
  EXPECT_LE(body.trajectory.size(), report_limits::kMaxPlotBuckets + 1u);
  double peak = 0, peak_t = 0;
  for (size_t i = 0; i < body.path_dist.v.size(); ++i) {
    if (body.path_dist.v[i] > peak) peak = body.path_dist.v[i], peak_t = body.path_dist.t[i];
  }
  EXPECT_DOUBLE_EQ(peak, 7.0);
  EXPECT_DOUBLE_EQ(peak_t, 54321 * 0.001);
  for (size_t i = 1; i < body.path_dist.t.size(); ++i) {
    EXPECT_LT(body.path_dist.t[i - 1], body.path_dist.t[i]) << i;
  }
}

TEST(ReportTest, EveryNameIsEscapedInTheHtmlAndTheMarkdown) {
  Model m = StraightModel();
  m.name = "<b>shot</b>";
  m.file = "a\"&'.yaml";
  m.bodies[1].name = "<script>alert(1)</script>";
  std::vector<GuideSample> s = CleanRun();
  for (int k = 0; k < 15; ++k) s[static_cast<size_t>(k)].force_saturated = true;  // a flag naming it
  const ShotReport r = Build(m, s);
  ASSERT_EQ(r.flags.size(), 1u);
  const std::string html = ReportHtml(r);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("a&quot;&amp;&#39;.yaml"), std::string::npos);
  const std::string md = ReportMarkdown(r);
  EXPECT_EQ(md.find("<script"), std::string::npos);
  EXPECT_NE(md.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(HtmlEscape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
  EXPECT_EQ(MarkdownEscape("a|b_c*"), "a\\|b\\_c\\*");
  EXPECT_EQ(MarkdownEscape("-x"), "\\-x");
}

// A tiny checker of the markup: every tag closed in order, attributes quoted, no stray '<'.
// Void elements must be written self-closed (<meta .../>), as report.html does. Returns "" or
// what is wrong; counts the elements by name.
std::string CheckMarkup(const std::string& s, std::map<std::string, int>* counts) {
  std::vector<std::string> stack;
  size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    if (s.compare(i, 9, "<!DOCTYPE") == 0) {
      i = s.find('>', i);
      continue;
    }
    const size_t end = s.find('>', i);
    if (end == std::string::npos) return "unclosed '<' at " + std::to_string(i);
    std::string tag = s.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.find('<') != std::string::npos) return "'<' inside a tag: " + tag;
    // Quotes balanced in the tag.
    size_t quotes = 0;
    for (char c : tag) quotes += c == '"' ? 1 : 0;
    if (quotes % 2) return "unbalanced quotes in <" + tag + ">";
    if (tag.empty()) return "empty tag";
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        return "</" + name + "> closes <" + (stack.empty() ? std::string("nothing") : stack.back()) + ">";
      }
      stack.pop_back();
      continue;
    }
    const bool self_closed = tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" /"));
    ++(*counts)[name];
    if (!self_closed) stack.push_back(name);
  }
  if (!stack.empty()) return "<" + stack.back() + "> never closed";
  // A '>' outside a tag in the text would be legal HTML but is escaped here anyway.
  return "";
}

TEST(ReportTest, TheHtmlIsWellFormedWithOneSvgPerPlot) {
  Model m = StraightModel();
  RotationActuator ra;
  ra.max_torque = 2;
  ra.basic_angle = DegToRad(10);
  ra.keys = {Quat::Identity(), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))};
  m.bodies[1].rotation_actuator = ra;
  m.bodies[1].spawn_time = 0.0;
  Body stone;
  stone.name = "stone";
  stone.spawn_time = 0.1;
  m.bodies.push_back(stone);
  std::vector<GuideSample> s = CleanRun();
  for (GuideSample& g : s) g.has_rotation = true, g.target_ru = 1, g.rot_err = 0.01;
  s[4].in_contact = s[5].in_contact = true;  // a contact band on the plots
  const ShotReport r = Build(m, s);
  ASSERT_EQ(r.spawns.size(), 1u);
  EXPECT_EQ(r.spawns[0].name, "stone");
  const std::string html = ReportHtml(r);
  std::map<std::string, int> counts;
  EXPECT_EQ(CheckMarkup(html, &counts), "");
  // path_dist, rot_err, effort, sensed force, top view, side view.
  EXPECT_EQ(counts["svg"], 6);
  EXPECT_EQ(counts["title"], 7);  // the page's and one per plot
  EXPECT_EQ(counts["script"], 0);
  EXPECT_EQ(html.find("http://", html.find("</style>")), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  // The spawn and the contact band are drawn.
  EXPECT_NE(html.find(">stone</text>"), std::string::npos);
  EXPECT_NE(html.find("fill=\"#f0a030\""), std::string::npos);
  // Each svg on its own is well-formed too.
  size_t at = 0;
  while ((at = html.find("<svg", at)) != std::string::npos) {
    const size_t end = html.find("</svg>", at);
    ASSERT_NE(end, std::string::npos);
    std::map<std::string, int> c2;
    EXPECT_EQ(CheckMarkup(html.substr(at, end + 6 - at), &c2), "");
    at = end;
  }
}

TEST(ReportTest, SameFramesSameBytes) {
  std::vector<GuideSample> s = CleanRun();
  for (int k = 0; k < 12; ++k) s[static_cast<size_t>(k)].force_saturated = true;
  s[3].path_dist = 0.7;
  const ShotReport a = Build(StraightModel(), s), b = Build(StraightModel(), s);
  EXPECT_EQ(ReportHtml(a), ReportHtml(b));
  EXPECT_EQ(ReportMarkdown(a), ReportMarkdown(b));
  EXPECT_EQ(a.flags.size(), 2u);
  // Build() again after more frames is allowed and gives the later figures.
  ReportBuilder builder(StraightModel());
  FrameSnapshot f;
  f.samples = {s.begin(), s.begin() + 5};
  builder.AddFrame(f);
  EXPECT_EQ(builder.Build().bodies[0].translation->steps, 5);
  f.frame = 1;
  f.samples = {s.begin() + 5, s.end()};
  builder.AddFrame(f);
  EXPECT_EQ(builder.Build().bodies[0].translation->steps, 20);
  const ShotReport built = builder.Build();
  const ActuatorReport& x = *built.bodies[0].translation;
  const ActuatorReport& y = *a.bodies[0].translation;
  EXPECT_EQ(x.saturated_steps, y.saturated_steps);
  EXPECT_EQ(x.worst_error, y.worst_error);
  EXPECT_EQ(x.mean_error, y.mean_error);
  EXPECT_EQ(x.arrival_time, y.arrival_time);
}

TEST(ReportTest, ASceneWithoutGuidedBodiesSaysSo) {
  Model m = StraightModel();
  m.bodies[1].translation.reset();
  const ShotReport r = Build(m, {});
  EXPECT_TRUE(r.bodies.empty());
  EXPECT_TRUE(r.flags.empty());
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].message.find("no guided body"), std::string::npos);
  const std::string html = ReportHtml(r);
  EXPECT_NE(html.find("no guided body"), std::string::npos);
  std::map<std::string, int> counts;
  EXPECT_EQ(CheckMarkup(html, &counts), "");
  EXPECT_EQ(counts["svg"], 0);
  EXPECT_NE(ReportMarkdown(r).find("no guided body"), std::string::npos);
}

}  // namespace
}  // namespace guidesim
