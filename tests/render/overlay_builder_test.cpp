// The overlay builder (render/overlay_builder.h): paths sampled from the Model, and the
// targets, forces, trails and contacts of each frame from its FrameSnapshot, with the trails
// accumulated over every frame given, drawn or not. Snapshots are written by hand here.
// All tests sit in the suite `render_overlay_builder` (`ctest -R render` selects them).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "math/spline.h"
#include "render/overlay_builder.h"
#include "scenes.h"

namespace guidesim {
namespace {

using testing::AddBody;
using testing::Sphere;

const Vec3 kO = Vec3::Zero();

// Three bodies: "a" (guided, open path of 3 keys), "free" (no actuator), "b" (guided, a loop
// of 4 keys with tension).
Model GuidedModel() {
  Model model;
  Body& a = AddBody(&model, "a", Sphere(0.2), Vec3(0, 0, 0), -1);
  a.translation.emplace();
  a.translation->max_force = 10;
  a.translation->keys = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  AddBody(&model, "free", Sphere(0.2), Vec3(5, 0, 0), -1);
  Body& b = AddBody(&model, "b", Sphere(0.2), Vec3(0, 0, 3), -1);
  b.translation.emplace();
  b.translation->max_force = 4;
  b.translation->tension = 0.5;
  b.translation->loop = true;
  b.translation->keys = {Vec3(0, 0, 3), Vec3(2, 0, 3), Vec3(2, 0, 5), Vec3(0, 0, 5)};
  return model;
}

GuideMark Mark(int body, bool active, const Vec3& target, const Vec3& force,
               std::vector<Vec3> trail) {
  GuideMark m;
  m.body = body;
  m.active = active;
  m.target = target;
  m.force = force;
  m.trail = std::move(trail);
  return m;
}

// A snapshot of `frame` with "a" at x = frame, "b" at z = 3 + frame, the given marks.
FrameSnapshot Frame(const Model& model, std::int64_t frame, std::vector<GuideMark> guides) {
  FrameSnapshot s = testing::Snapshot(testing::InitialPoses(model), frame);
  s.time = static_cast<double>(frame) / 30;
  s.poses[0].position = Vec3(static_cast<double>(frame), 0, 0);
  s.poses[2].position = Vec3(0, 0, 3.0 + static_cast<double>(frame));
  s.guides = std::move(guides);
  return s;
}

TEST(render_overlay_builder, PathsAreTheSplinesSampled32TimesPerKey) {
  const Model model = GuidedModel();
  OverlayBuilder builder(model);
  OverlayData data;
  const Status s = builder.Frame(Frame(model, 0, {Mark(0, true, kO, kO, {}),
                                                  Mark(2, true, kO, kO, {})}),
                                 &data);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(data.paths.size(), 2u);
  // Open path of 3 keys: MaxParam 2, 64 intervals; a loop of 4: MaxParam 4 (back to key 0),
  // 128 intervals.
  ASSERT_EQ(data.paths[0].size(), 65u);
  ASSERT_EQ(data.paths[1].size(), 129u);
  EXPECT_LT((data.paths[0].front() - Vec3(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((data.paths[0].back() - Vec3(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((data.paths[1][32] - Vec3(2, 0, 3)).norm(), 1e-12);     // u = 1: key 1
  EXPECT_LT((data.paths[1].back() - Vec3(0, 0, 3)).norm(), 1e-12);  // u = 4: key 0 again
  const CardinalSpline loop(model.bodies[2].translation->keys, 0.5, true);
  for (int k = 0; k <= 128; ++k) {
    EXPECT_EQ(data.paths[1][static_cast<size_t>(k)], loop.Eval(4.0 * k / 128)) << "sample " << k;
  }
}

TEST(render_overlay_builder, MarksOfTheFrameAndAccumulatedTrails) {
  const Model model = GuidedModel();
  OverlayBuilder builder(model);
  OverlayData data;
  // Frame 0: the initial positions; frame 1: two steps' points each.
  ASSERT_TRUE(builder
                  .Frame(Frame(model, 0, {Mark(0, true, Vec3(0.5, 0, 0), Vec3(1, 0, 0),
                                               {Vec3(0, 0, 0)}),
                                          Mark(2, true, Vec3(0, 0, 3.5), Vec3(0, 0, 0.5),
                                               {Vec3(0, 0, 3)})}),
                         &data)
                  .ok());
  ASSERT_EQ(data.trails.size(), 2u);
  EXPECT_EQ(data.trails[0], (std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0, 0, 0)}));
  FrameSnapshot f1 = Frame(model, 1, {Mark(0, true, Vec3(1.5, 0, 0), Vec3(0.25, 0.5, 0),
                                           {Vec3(0.4, 0, 0), Vec3(0.8, 0, 0)}),
                                      Mark(2, true, Vec3(0, 0, 4.5), Vec3(0, 0, -1),
                                           {Vec3(0, 0, 3.5), Vec3(0, 0, 3.9)})});
  f1.contacts = {{Vec3(1, -0.2, 0), Vec3(0, 1, 0)}, {Vec3(0, 0, 4), Vec3(0.6, 0.8, 0)}};
  ASSERT_TRUE(builder.Frame(f1, &data).ok());
  EXPECT_EQ(data.targets, (std::vector<Vec3>{Vec3(1.5, 0, 0), Vec3(0, 0, 4.5)}));
  ASSERT_EQ(data.forces.size(), 2u);
  // The arrows start at the frame's pose and are the snapshot's force (already / max_force).
  EXPECT_EQ(data.forces[0].origin, Vec3(1, 0, 0));
  EXPECT_EQ(data.forces[0].vector, Vec3(0.25, 0.5, 0));
  EXPECT_EQ(data.forces[1].origin, Vec3(0, 0, 4));
  EXPECT_EQ(data.forces[1].vector, Vec3(0, 0, -1));
  // Every point given so far, then the frame's pose.
  EXPECT_EQ(data.trails[0], (std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0.4, 0, 0),
                                               Vec3(0.8, 0, 0), Vec3(1, 0, 0)}));
  EXPECT_EQ(data.trails[1], (std::vector<Vec3>{Vec3(0, 0, 3), Vec3(0, 0, 3.5),
                                               Vec3(0, 0, 3.9), Vec3(0, 0, 4)}));
  // Contacts: 0.25 m along the normal from the point.
  ASSERT_EQ(data.contacts.size(), 2u);
  EXPECT_EQ(data.contacts[0].origin, Vec3(1, -0.2, 0));
  EXPECT_EQ(data.contacts[0].vector, Vec3(0, 0.25, 0));
  EXPECT_EQ(data.contacts[1].vector, Vec3(0.15, 0.2, 0));
  // Frame 2 without contacts: none left over from frame 1.
  ASSERT_TRUE(builder.Frame(Frame(model, 2, {Mark(0, true, kO, kO, {}),
                                             Mark(2, true, kO, kO, {})}),
                            &data)
                  .ok());
  EXPECT_TRUE(data.contacts.empty());
  EXPECT_EQ(data.trails[0].size(), 4u);  // 3 points, then the pose at x = 2
  EXPECT_EQ(data.trails[0].back(), Vec3(2, 0, 0));
}

TEST(render_overlay_builder, FramesNotDrawnStillExtendTheTrails) {
  const Model model = GuidedModel();
  OverlayBuilder all(model), skipping(model);
  OverlayData every, skipped;
  for (std::int64_t f = 0; f < 6; ++f) {
    const double x = static_cast<double>(f);
    const FrameSnapshot frame =
        Frame(model, f, {Mark(0, true, Vec3(x, 1, 0), Vec3(0, 1, 0), {Vec3(x - 0.5, 0, 0)}),
                         Mark(2, true, Vec3(0, 1, x), Vec3(1, 0, 0), {Vec3(0, 0, 2.5 + x)})});
    ASSERT_TRUE(all.Frame(frame, &every).ok());
    if (f < 4) {
      ASSERT_TRUE(skipping.Advance(frame).ok());  // --frames 4:5, --resume
    } else {
      ASSERT_TRUE(skipping.Frame(frame, &skipped).ok());
    }
    EXPECT_EQ(skipping.next_frame(), f + 1);
  }
  EXPECT_EQ(skipped.trails, every.trails);
  EXPECT_EQ(skipped.targets, every.targets);
  EXPECT_EQ(skipped.paths, every.paths);
  ASSERT_EQ(every.trails[0].size(), 7u);  // six points, then the pose
}

TEST(render_overlay_builder, InactiveBodiesShowOnlyTheirPath) {
  // "b" spawns at frame 2: before, no target, force or trail of its own (an empty one).
  const Model model = GuidedModel();
  OverlayBuilder builder(model);
  OverlayData data;
  ASSERT_TRUE(builder.Frame(Frame(model, 0, {Mark(0, true, Vec3(1, 1, 1), kO, {kO}),
                                             Mark(2, false, Vec3(9, 9, 9), kO, {})}),
                            &data)
                  .ok());
  EXPECT_EQ(data.paths.size(), 2u);
  EXPECT_EQ(data.targets, (std::vector<Vec3>{Vec3(1, 1, 1)}));
  EXPECT_EQ(data.forces.size(), 1u);
  ASSERT_EQ(data.trails.size(), 2u);
  EXPECT_TRUE(data.trails[1].empty());
  ASSERT_TRUE(builder.Advance(Frame(model, 1, {Mark(0, true, kO, kO, {}),
                                               Mark(2, false, kO, kO, {})}))
                  .ok());
  ASSERT_TRUE(builder.Frame(Frame(model, 2, {Mark(0, true, kO, kO, {}),
                                             Mark(2, true, Vec3(0, 0, 6), kO, {Vec3(0, 0, 4.8)})}),
                            &data)
                  .ok());
  EXPECT_EQ(data.targets.size(), 2u);
  EXPECT_EQ(data.trails[1], (std::vector<Vec3>{Vec3(0, 0, 4.8), Vec3(0, 0, 5)}));
}

TEST(render_overlay_builder, RefusesSnapshotsThatDoNotFit) {
  const Model model = GuidedModel();
  OverlayBuilder builder(model);
  OverlayData data;
  const std::vector<GuideMark> good = {Mark(0, true, kO, kO, {Vec3(1, 2, 3)}),
                                       Mark(2, true, kO, kO, {})};
  // Not frame 0 first.
  EXPECT_EQ(builder.Advance(Frame(model, 2, good)).message(),
            "overlay: got frame 2 where frame 0 was due (the trails need every frame from 0, "
            "in order)");
  // A pose short.
  FrameSnapshot short_poses = Frame(model, 0, good);
  short_poses.poses.pop_back();
  EXPECT_EQ(builder.Frame(short_poses, &data).message(),
            "overlay: frame 0: 2 poses for 3 bodies");
  // Marks not one per guided body, or of the wrong body.
  EXPECT_EQ(builder.Advance(Frame(model, 0, {good[0]})).message(),
            "overlay: frame 0: 1 guide marks for 2 bodies with a translation actuator");
  EXPECT_EQ(builder.Advance(Frame(model, 0, {good[0], Mark(1, true, kO, kO, {})})).message(),
            "overlay: frame 0: guide mark 1 is of body 1, not of body 'b' (2)");
  // None of those kept anything: frame 0 is still due and the trail starts afresh.
  EXPECT_EQ(builder.next_frame(), 0);
  ASSERT_TRUE(builder.Frame(Frame(model, 0, good), &data).ok());
  EXPECT_EQ(data.trails[0], (std::vector<Vec3>{Vec3(1, 2, 3), Vec3(0, 0, 0)}));
  EXPECT_EQ(builder.Advance(Frame(model, 0, good)).message(),
            "overlay: got frame 0 where frame 1 was due (the trails need every frame from 0, "
            "in order)");
}

TEST(render_overlay_builder, ModelWithoutActuatorsGivesOnlyContacts) {
  Model model;
  AddBody(&model, "ball", Sphere(0.2), kO, -1);
  OverlayBuilder builder(model);
  FrameSnapshot frame = testing::InitialSnapshot(model);
  frame.contacts = {{Vec3(0, -0.2, 0), Vec3(0, 1, 0)}};
  OverlayData data;
  ASSERT_TRUE(builder.Frame(frame, &data).ok());
  EXPECT_TRUE(data.paths.empty());
  EXPECT_TRUE(data.trails.empty());
  EXPECT_TRUE(data.targets.empty());
  EXPECT_TRUE(data.forces.empty());
  ASSERT_EQ(data.contacts.size(), 1u);
  EXPECT_EQ(data.contacts[0].vector, Vec3(0, 0.25, 0));
}

}  // namespace
}  // namespace guidesim
