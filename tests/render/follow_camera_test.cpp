// The moving follow camera (`camera: {follow: {body, offset, smoothing}}`, render/camera.h):
// the rig's arithmetic, a render in which the followed ball stays at the image centre while a
// static box slides across it, and a partial render (RunFrames from frame A, the frames
// before it passed to AdvanceCamera) that gives the same pixels as the full one.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "scene_text.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

// A red ball flying along +X at 2 m/s without gravity, under a static green box at x = 0;
// the camera looks at the ball from 6 m in front. `follow` is the camera's follow value.
std::string Scene(const std::string& follow) {
  return "guidesim: 1\n"
         "duration: 1\n"
         "fps: 10\n"
         "gravity: [0, 0, 0]\n"
         "render: {width: 96, height: 64, samples: 1, shadows: false}\n"
         "camera: {position: [0, 0, 6], follow: " + follow + ", fov: 40}\n"
         "lights: [{type: ambient, intensity: 1}]\n"
         "bodies:\n"
         "  - name: ball\n"
         "    shape: {sphere: {radius: 0.4}}\n"
         "    velocity: [2, 0, 0]\n"
         "    material: {color: \"#ff0000\", specular: 0}\n"
         "  - name: box\n"
         "    type: static\n"
         "    shape: {box: {size: [0.6, 0.6, 0.6]}}\n"
         "    position: [0, 1.3, -2]\n"
         "    material: {color: \"#00ff00\", specular: 0}\n";
}

Model LoadOrDie(const std::string& text) { return test::LoadModel(text, "", "follow.yaml"); }

// Centroid (x) of the pixels of one pure colour channel: red (0) or green (1); -1 if none.
double CentroidX(const Image& image, int channel, double* y_out = nullptr) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      const int other = channel == 0 ? 1 : 0;
      if (p[channel] > 150 && p[other] < 80 && p[2] < 80) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
  }
  if (y_out) *y_out = n ? sy / n : -1;
  return n ? sx / n : -1;
}

// Renders frames first..last of `model` (frames before `first` advance the camera only when
// `advance_skipped`); returns the images of first..last. The renderer's error, if any, goes
// to *error (then expected), else the run must succeed.
std::vector<Image> RenderFrames(const Model& model, int first, int last, bool advance_skipped,
                                Status* error = nullptr) {
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  EXPECT_TRUE(created.ok()) << created.message();
  std::vector<Image> images;
  if (!renderer) return images;
  World world(model);
  Status status;
  const bool ok = RunFrames(
      world, first, last,
      [&](const FrameSnapshot& frame) {
        Image image;
        status = renderer->Render(frame, &image);
        if (!status.ok()) return false;
        images.push_back(std::move(image));
        return true;
      },
      advance_skipped ? std::function<void(const FrameSnapshot&)>(
                            [&](const FrameSnapshot& frame) { renderer->AdvanceCamera(frame); })
                      : nullptr);
  if (error != nullptr) {
    *error = status;
  } else {
    EXPECT_TRUE(ok) << status.message();
  }
  return images;
}

TEST(render_follow_camera, RigidRigKeepsTheOffset) {
  const Model model = LoadOrDie(Scene("{body: ball}"));
  ASSERT_TRUE(model.camera.follow_moves);
  CameraRig rig(model);
  std::vector<BodyPose> poses = {{Vec3(0, 0, 0), Quat::Identity(), true},
                                 {Vec3(0, 1.3, -2), Quat::Identity(), true}};
  rig.Advance(poses);
  EXPECT_EQ(rig.frame(), 0);
  EXPECT_EQ(rig.View().eye, Vec3(0, 0, 6));  // the file's view at frame 0
  poses[0].position = Vec3(3, -1, 0.5);
  rig.Advance(poses);
  EXPECT_EQ(rig.View().eye, Vec3(3, -1, 6.5));
  EXPECT_EQ(rig.View().target, Vec3(3, -1, 0.5));
}

TEST(render_follow_camera, SmoothedRigLagsByTheTimeConstant) {
  const Model model = LoadOrDie(Scene("{body: ball, smoothing: 0.5}"));
  CameraRig rig(model);
  std::vector<BodyPose> poses = {{Vec3(0, 0, 0), Quat::Identity(), true},
                                 {Vec3(0, 1.3, -2), Quat::Identity(), true}};
  rig.Advance(poses);  // frame 0: at the body
  EXPECT_EQ(rig.View().eye, Vec3(0, 0, 6));
  poses[0].position = Vec3(1, 0, 0);
  rig.Advance(poses);  // frame 1, 0.1 s later: 1 - exp(-0.1 / 0.5) of the way
  const double k = 1 - std::exp(-0.1 / 0.5);
  EXPECT_NEAR(rig.View().eye.x(), k, 1e-15);
  EXPECT_EQ(rig.View().target, Vec3(1, 0, 0));  // always aimed at the body itself
  rig.Advance(poses);
  EXPECT_NEAR(rig.View().eye.x(), k + (1 - k) * k, 1e-15);
}

TEST(render_follow_camera, AimOnlyFollowDoesNotMove) {
  const Model model = LoadOrDie(Scene("ball"));
  ASSERT_FALSE(model.camera.follow_moves);
  CameraRig rig(model);
  rig.Advance({{Vec3(5, 0, 0), Quat::Identity(), true}, {Vec3(0, 1.3, -2), Quat::Identity(), true}});
  EXPECT_EQ(rig.View().eye, Vec3(0, 0, 6));
  EXPECT_EQ(rig.View().target, Vec3(5, 0, 0));
}

TEST(render_follow_camera, BodyStaysCentredWhileTheBackgroundShifts) {
  const Model model = LoadOrDie(Scene("{body: ball}"));
  const std::vector<Image> frames = RenderFrames(model, 0, 10, false);
  ASSERT_EQ(frames.size(), 11u);
  const double centre = 0.5 * model.render.width;
  const double ball_0 = CentroidX(frames[0], 0), ball_10 = CentroidX(frames[10], 0);
  const double box_0 = CentroidX(frames[0], 1), box_10 = CentroidX(frames[10], 1);
  ASSERT_GT(ball_0, 0);
  ASSERT_GT(box_0, 0);
  ASSERT_GT(box_10, 0);
  // The ball moved 2 m but is still at the centre ...
  EXPECT_NEAR(ball_0, centre, 0.5);
  EXPECT_NEAR(ball_10, centre, 0.5);
  // ... and the box, 8 m from the camera, slid left by 2 m at that depth:
  // 2 / (8 tan 20deg) * 32 px = 22 px.
  const double expected = 2.0 / (8.0 * std::tan(DegToRad(20))) * 0.5 * model.render.height;
  EXPECT_NEAR(box_0, centre, 0.5);
  EXPECT_NEAR(box_0 - box_10, expected, 1.5);

  // The aim-only camera stays put and turns to keep the ball centred instead: by
  // atan(2 / 6) = 18.4 degrees, which puts the box about 29 px left of the centre.
  const Model aim = LoadOrDie(Scene("ball"));
  const std::vector<Image> turned = RenderFrames(aim, 10, 10, false);
  ASSERT_EQ(turned.size(), 1u);
  EXPECT_NEAR(CentroidX(turned[0], 0), centre, 0.5);
  EXPECT_LT(CentroidX(turned[0], 1), box_10 - 3);
}

TEST(render_follow_camera, PartialRenderMatchesTheFullOne) {
  const Model model = LoadOrDie(Scene("{body: ball, smoothing: 0.3}"));
  const std::vector<Image> full = RenderFrames(model, 0, 10, false);
  const std::vector<Image> partial = RenderFrames(model, 7, 10, true);
  ASSERT_EQ(full.size(), 11u);
  ASSERT_EQ(partial.size(), 4u);
  for (int i = 7; i <= 10; ++i) {
    EXPECT_EQ(full[static_cast<size_t>(i)].rgb, partial[static_cast<size_t>(i - 7)].rgb)
        << "frame " << i;
  }
  // The smoothed camera lags behind the ball but still aims at it.
  EXPECT_NEAR(CentroidX(full[10], 0), 0.5 * model.render.width, 0.5);
  // Without the skipped frames the camera would start at frame 7 where the ball is and the
  // picture would differ (this is what AdvanceCamera is for): the renderer refuses instead.
  Status error;
  const std::vector<Image> wrong = RenderFrames(model, 7, 10, false, &error);
  EXPECT_TRUE(wrong.empty());
  EXPECT_EQ(error.message(),
            "the renderer got frame 7 where frame 0 was due: a camera that follows a body with "
            "smoothing must see every frame from 0, in order (the frames not drawn through "
            "AdvanceCamera)");
}

TEST(render_follow_camera, OnlyASmoothedCameraNeedsTheEarlierFrames) {
  // A rigid follow camera (no smoothing) depends on the frame alone: frame 10 by itself is
  // frame 10 of the full render.
  const Model model = LoadOrDie(Scene("{body: ball}"));
  const std::vector<Image> full = RenderFrames(model, 0, 10, false);
  const std::vector<Image> alone = RenderFrames(model, 10, 10, false);
  ASSERT_EQ(full.size(), 11u);
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_EQ(full[10].rgb, alone[0].rgb);
}

}  // namespace
}  // namespace guidesim
