// The contact reports behind the contacts CSV (issue 23, point 5: "telemetry that tells the
// truth"): World::ContactReports covers every pair that touched in any substep of the
// timestep, with the timestep's mean force (so force x dt is the pair's impulse) and its
// peak depth; crushed flesh keeps its depth, area and centre of pressure, and its frame
// mesh lies on the floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "deform/field.h"
#include "scene_text.h"
#include "sim/builders.h"
#include "sim/world.h"
#include "snapshot/snapshot.h"

namespace guidesim {
namespace {

using Report = World::ContactReport;

// shared/repro/crushed_flesh_vanishes.yaml: k = 500 N/m^3 carries 2.9 N of a 9.81 N weight,
// so the ball sinks through its 10 cm of flesh onto its core.
TEST(ContactReport, CrushedFleshKeepsItsDepthAreaAndCentreOfPressure) {
  const double R = 0.25, T = 0.1, k = 500;
  Model m = test::EmptyModel(1);
  m.bodies.push_back(test::Ground());
  Body b = test::SphereBody("ball", R, Vec3(0.3, 0.3, -0.2));
  b.mass = 1;
  Deformable d;
  d.thickness = T;
  d.stiffness = k;
  d.damping = 1;
  b.deformable = d;
  m.bodies.push_back(b);
  World w(m);
  std::vector<Report> reports;
  for (int s = 0; s < 50; ++s) w.Step();
  w.ContactReports(&reports);
  ASSERT_EQ(reports.size(), 1u);
  const Report& r = reports[0];
  EXPECT_EQ(r.kind, Report::Kind::kCore);
  // Fully compressed: the floor is at the core, depth T; S is the floor inside the rest
  // sphere, a disc of a^2 = 2 R d - d^2 at d = T.
  const double area = kPi * (2 * R * T - T * T);
  std::printf("crushed ball: depth %.6g m (T = %.3g), area %.6g m^2 (closed form %.6g), "
              "force %.6g N\n", r.depth_b, T, r.area, area, -r.force.y());
  EXPECT_NEAR(r.depth_b, T, 1e-3 * T);
  EXPECT_NEAR(r.area, area, 0.01 * area);
  EXPECT_NEAR(r.centre_of_pressure.x(), 0.3, 1e-6);
  EXPECT_NEAR(r.centre_of_pressure.y(), 0, 1e-6);
  EXPECT_NEAR(r.centre_of_pressure.z(), -0.2, 1e-6);
  EXPECT_NEAR(-r.force.y(), 9.81, 0.01);  // flesh and core together carry the weight, at rest
  // Its frame shows the flattened ball on its core: nothing sunk into the floor.
  std::vector<BodyPose> poses(2);
  for (size_t i = 0; i < 2; ++i) {
    poses[i].position = w.OriginPosition(i);
    poses[i].rotation = w.state().bodies[i].q;
  }
  std::vector<BodyMesh> meshes;
  w.FleshMeshes(poses, &meshes);
  ASSERT_EQ(meshes.size(), 1u);
  double lowest = 1e9;
  const Mat3 Rot = poses[1].rotation.toRotationMatrix();
  for (const Vec3& v : meshes[0].mesh.vertices) {
    lowest = std::min(lowest, (poses[1].position + Rot * v).y());
  }
  std::printf("crushed ball: lowest frame vertex at y = %.3g m (core %.3g m into the floor)\n",
              lowest, std::max(0.0, (R - T) - w.state().bodies[1].x.y()));
  // The core itself may sit up to the contact solver's slop in the floor (~0.1 mm).
  EXPECT_GT(lowest, -1e-3);
}

// shared/repro/contacts_csv_misses_impacts.yaml: a rigid ball's 3 bounces and a stiff
// deformable ball's bounces, watched by the scripts' contact events.
constexpr const char* kBounces = R"(guidesim: 1
name: bounces
duration: 3
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: ball, shape: {sphere: {radius: 0.2}}, mass: 1, position: [0, 2.2, 0], restitution: 0.8}
  - name: hard
    shape: {sphere: {radius: 0.25}}
    mass: 1
    position: [2, 3, 0]
    deformable: {thickness: 0.1, stiffness: 1e8, damping: 0.3}
scripts:
  - name: watch_ball
    states:
      - name: a
        transitions: [{when: {contact: [ball, floor]}, to: b}]
      - name: b
        transitions: [{when: {after: 0.1}, to: a}]
  - name: watch_hard
    states:
      - name: a
        transitions: [{when: {contact: [hard, floor]}, to: b}]
      - name: b
        transitions: [{when: {after: 0.1}, to: a}]
)";

TEST(ContactReport, EveryContactEventHasItsReport) {
  const Model model = test::LoadModel(kBounces);
  World w(model);
  std::vector<Report> reports;
  int events = 0, missing = 0, ball_bounces = 0;
  bool ball_was_touching = false;
  std::vector<double> ball_rows;
  while (w.state().time < w.model().duration - 1e-9) {
    w.Step();
    w.ContactReports(&reports);
    std::set<std::pair<int, int>> pairs;
    for (const Report& r : reports) pairs.insert({r.body_a, r.body_b});
    bool ball_row = false;
    for (const Report& r : reports) ball_row = ball_row || (r.body_a == 0 && r.body_b == 1);
    if (ball_row && !ball_was_touching) ++ball_bounces;
    ball_was_touching = ball_row;
    for (const ScriptLogEntry& e : w.script_log()) {
      if (e.event.rfind("contact", 0) != 0) continue;
      ++events;
      const int body = e.event.find("hard") != std::string::npos ? 2 : 1;
      if (!pairs.count({0, body})) {
        ++missing;
        ADD_FAILURE() << "t = " << e.time << " s: '" << e.event << "' has no report";
      }
    }
  }
  std::printf("bounces: %d contact events, %d without a report; the rigid ball's rows begin %d "
              "times\n", events, missing, ball_bounces);
  EXPECT_GE(events, 13);
  EXPECT_EQ(missing, 0);
  EXPECT_GE(ball_bounces, 3);  // each of its 3 bounces has rows
}

// The mean force over a timestep times dt is the impulse of the impact: the ball's momentum
// change less gravity's m g dt, for a rigid bounce (the solver's impulses, restitution
// included) and a deformable one (the pressure's), to round-off (1e-9 of the change).
TEST(ContactReport, MeanForceTimesTimestepIsTheImpactImpulse) {
  const Model model = test::LoadModel(kBounces);
  World w(model);
  const double dt = w.model().timestep;
  std::vector<Report> reports;
  double worst[3] = {0, 0, 0};
  int impacts[3] = {0, 0, 0};
  while (w.state().time < w.model().duration - 1e-9) {
    const std::vector<BodyState> before = w.state().bodies;
    const int n_before = w.substeps();
    w.Step();
    // A change of substep length moves the velocities by (h - h')/2 of gravity and of the
    // flesh's elastic force (World::Step): the flesh's part is in its report, gravity's here.
    const double dh = 0.5 * (dt / n_before - dt / w.substeps());
    w.ContactReports(&reports);
    for (const Report& r : reports) {
      if (r.body_a != 0) continue;
      const int i = r.body_b;
      const double m = 1;
      // The reported force is on body_a (the floor): the ball gets its opposite.
      const size_t b = static_cast<size_t>(i);
      const Vec3 dp = m * (w.state().bodies[b].v - before[b].v);
      const Vec3 impulse = -r.force * dt + m * w.model().gravity * (dt + dh);
      const double err = (impulse - dp).norm() / std::max(dp.norm(), 1e-3);
      if (dp.norm() > 0.5) ++impacts[i];  // an impact, not a resting step
      worst[i] = std::max(worst[i], err);
    }
  }
  std::printf("impulse = mean force x dt: rigid ball %d impacts, worst %.2e; deformable %d, "
              "worst %.2e (relative to the momentum change)\n",
              impacts[1], worst[1], impacts[2], worst[2]);
  EXPECT_GE(impacts[1], 3);
  EXPECT_GE(impacts[2], 5);
  EXPECT_LT(worst[1], 1e-9);
  EXPECT_LT(worst[2], 1e-9);
}

// A run that writes no contacts CSV skips the reports (World::SetContactReports): the same
// physics bit for bit, and no report.
TEST(ContactReport, TurnedOffTheyChangeNothingButTheirAbsence) {
  const Model model = test::LoadModel(kBounces);
  World on(model), off(model);
  off.SetContactReports(false);
  std::vector<Report> reports;
  size_t seen = 0;
  while (on.state().time < on.model().duration - 1e-9) {
    on.Step();
    off.Step();
    on.ContactReports(&reports);
    seen += reports.size();
    off.ContactReports(&reports);
    EXPECT_TRUE(reports.empty());
    for (size_t i = 0; i < on.state().bodies.size(); ++i) {
      const BodyState& a = on.state().bodies[i];
      const BodyState& b = off.state().bodies[i];
      ASSERT_TRUE(a.x == b.x && a.v == b.v && a.w == b.w && a.q.coeffs() == b.q.coeffs())
          << "body " << i << " at t = " << on.state().time;
    }
  }
  EXPECT_GT(seen, 10u);
}

}  // namespace
}  // namespace guidesim
