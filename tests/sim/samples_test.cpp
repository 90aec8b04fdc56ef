// The guidance samples of the frame snapshots (FrameSnapshot::samples, issue 12): over all
// frames they are the telemetry CSV's rows of the guided bodies, the same numbers bit for
// bit, whatever the frame rate against the timestep; the contact marks name their bodies.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/telemetry.h"
#include "sim/world.h"

namespace guidesim {
namespace {

Model Load(const std::string& path) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  return r.model ? *r.model : Model{};
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A telemetry row without its velocity columns (vx..wz), which the samples do not carry.
std::string WithoutVelocities(const std::string& row) {
  std::vector<std::string> c = Split(row);
  c.erase(c.begin() + 9, c.begin() + 15);
  std::string out;
  for (size_t i = 0; i < c.size(); ++i) out += (i ? "," : "") + c[i];
  return out;
}

// The same columns, from a sample.
std::string Row(const Model& m, const GuideSample& s) {
  std::string out;
  AppendNumber(s.time, &out);
  out += ',' + m.bodies[static_cast<size_t>(s.body)].name;
  auto num = [&](double v) {
    out += ',';
    AppendNumber(v, &out);
  };
  for (double v : {s.position.x(), s.position.y(), s.position.z(), s.rotation.w(), s.rotation.x(),
                   s.rotation.y(), s.rotation.z()}) {
    num(v);
  }
  if (s.has_translation) {
    for (double v : {s.target_u, s.target.x(), s.target.y(), s.target.z(), s.path_dist,
                     s.force.x(), s.force.y(), s.force.z(), s.force_saturated ? 1.0 : 0.0,
                     s.external_force.x(), s.external_force.y(), s.external_force.z()}) {
      num(v);
    }
  } else {
    out.append(12, ',');
  }
  if (s.has_rotation) {
    for (double v : {s.target_ru, s.rot_err, s.torque.x(), s.torque.y(), s.torque.z(),
                     s.torque_saturated ? 1.0 : 0.0}) {
      num(v);
    }
  } else {
    out.append(6, ',');
  }
  return out;
}

// Runs the scene to frame `last`, collecting the telemetry rows of the guided bodies (every
// timestep, t = 0 included) and the frames' samples, both as rows.
void Collect(const Model& m, std::int64_t last, std::vector<std::string>* telemetry,
             std::vector<std::string>* samples, std::vector<FrameSnapshot>* frames) {
  World world(m);
  auto add_rows = [&]() {
    std::string text;
    AppendTelemetryRows(world, &text);
    std::stringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      const std::string body = Split(line)[1];
      for (const Body& b : m.bodies) {
        if (b.name == body && (b.translation || b.rotation_actuator)) {
          telemetry->push_back(WithoutVelocities(line));
        }
      }
    }
  };
  add_rows();
  FrameSampler sampler(world);
  ASSERT_TRUE(sampler.Run(
      last,
      [&](const FrameSnapshot& f) {
        for (const GuideSample& s : f.samples) samples->push_back(Row(m, s));
        if (frames) frames->push_back(f);
        return true;
      },
      [&]() {
        add_rows();
        return true;
      }));
}

TEST(GuideSamples, AreTheTelemetryOfTheGuidedBodies) {
  // The bird hit by balls: a translation and a rotation actuator, contacts; 30 fps on a
  // 0.01 s timestep (frames between timesteps).
  const Model m = Load("scenes/bird/balls.yaml");
  ASSERT_FALSE(m.bodies.empty());
  std::vector<std::string> telemetry, samples;
  std::vector<FrameSnapshot> frames;
  const std::int64_t last = std::min<std::int64_t>(60, m.FrameCount() - 1);
  Collect(m, last, &telemetry, &samples, &frames);
  ASSERT_GT(samples.size(), 10u);
  // The frames hold the timesteps up to the last frame's time, that one included (frame 60
  // at 2 s is the end of timestep 100): every row of the telemetry up to 2 s.
  std::vector<std::string> until_last;
  for (const std::string& row : telemetry) {
    if (std::stod(Split(row)[0]) <= frames.back().time + 1e-12) until_last.push_back(row);
  }
  ASSERT_EQ(samples.size(), until_last.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    ASSERT_EQ(samples[i], until_last[i]) << "sample " << i;
  }
  // Frame 0 holds the state at t = 0 only; each later frame the timesteps since the previous.
  ASSERT_FALSE(frames[0].samples.empty());
  for (const GuideSample& s : frames[0].samples) EXPECT_EQ(s.time, 0.0);
  for (size_t f = 1; f < frames.size(); ++f) {
    for (const GuideSample& s : frames[f].samples) {
      EXPECT_GT(s.time, frames[f - 1].time - 1e-12) << "frame " << f;
      EXPECT_LE(s.time, frames[f].time + 1e-12) << "frame " << f;
    }
  }
}

TEST(GuideSamples, ASceneWithAFrameEveryFewTimesteps) {
  const Model m = Load("scenes/examples/knocked.yaml");
  ASSERT_FALSE(m.bodies.empty());
  std::vector<std::string> telemetry, samples;
  Collect(m, m.FrameCount() - 1, &telemetry, &samples, nullptr);
  // The whole shot: its last frame is its last timestep's end, so every row.
  ASSERT_EQ(samples.size(), telemetry.size());
  for (size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(samples[i], telemetry[i]) << i;
}

// The knocked body is hit by the stone: some of its timesteps are in contact, and those are the
// timesteps whose sensed force jumps (the sensor reads the same flag).
TEST(GuideSamples, MarkTheTimestepsInContact) {
  const Model m = Load("scenes/examples/knocked.yaml");
  World world(m);
  FrameSampler sampler(world);
  int in_contact = 0, samples = 0;
  ASSERT_TRUE(sampler.Run(m.FrameCount() - 1, [&](const FrameSnapshot& f) {
    for (const GuideSample& s : f.samples) {
      ++samples;
      in_contact += s.in_contact ? 1 : 0;
      if (s.time == 0) {
        EXPECT_FALSE(s.in_contact);
      }
    }
    return true;
  }));
  EXPECT_GT(in_contact, 0);
  EXPECT_LT(in_contact, samples / 4);  // an impact, not the whole shot
}

TEST(ContactMarks, NameTheTwoBodiesTouching) {
  const Model m = Load("scenes/examples/knocked.yaml");
  World world(m);
  int marks = 0;
  FrameSampler sampler(world);
  ASSERT_TRUE(sampler.Run(m.FrameCount() - 1, [&](const FrameSnapshot& f) {
    for (const ContactMark& c : f.contacts) {
      EXPECT_GE(c.body_a, 0);
      EXPECT_GE(c.body_b, 0);
      EXPECT_LT(c.body_a, static_cast<int>(m.bodies.size()));
      EXPECT_LT(c.body_b, static_cast<int>(m.bodies.size()));
      EXPECT_NE(c.body_a, c.body_b);
      ++marks;
    }
    return true;
  }));
  EXPECT_GT(marks, 0);
}

}  // namespace
}  // namespace guidesim
