// The overlay builder fed by the simulation's snapshots (sim/frames.h) gives, frame for
// frame, the overlay the app's builder made from the World before the snapshot stage: the
// same paths, targets, forces, trails and touching contacts, bit for bit. That former
// builder is written out here as the reference, from the World's state at each frame. (The
// sampler hands a timestep's frames out once the timestep is over, when the World has
// computed the next timestep's guidance: the reference keeps the guidance of the timestep's
// start, which is what the frames inside it were made with.)
// All tests sit in the suite `render_overlay_builder_sim` (`ctest -R render` selects them).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "render/overlay_builder.h"
#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

// app/commands.cpp's OverlayBuilder before issue 10, reading the World directly.
class FormerOverlayBuilder {
 public:
  explicit FormerOverlayBuilder(const World& world) : world_(world) {
    const Model& m = world.model();
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      if (!m.bodies[i].translation) continue;
      const CardinalSpline& path = *world.compiled().paths[i];
      guided_.push_back(i);
      std::vector<Vec3> line;
      const double end = path.MaxParam();
      const int samples = static_cast<int>(std::ceil(end * 32));
      for (int k = 0; k <= samples; ++k) line.push_back(path.Eval(end * k / samples));
      data_.paths.push_back(std::move(line));
    }
    data_.trails.resize(guided_.size());
    history_.resize(guided_.size());
    Step();
  }
  void Step() {
    guidance_ = world_.state().guidance;  // for the frames of the next timestep
    for (size_t k = 0; k < guided_.size(); ++k) {
      if (world_.state().bodies[guided_[k]].active) {
        history_[k].push_back(world_.OriginPosition(guided_[k]));
      }
    }
  }
  const OverlayData& Frame(const std::vector<BodyPose>& poses) {
    const State& s = world_.state();
    data_.targets.clear();
    data_.forces.clear();
    data_.contacts.clear();
    for (size_t k = 0; k < guided_.size(); ++k) {
      const size_t i = guided_[k];
      if (!s.bodies[i].active) continue;
      const GuidanceState& g = guidance_[i];
      data_.targets.push_back(g.target);
      data_.trails[k] = history_[k];
      data_.trails[k].push_back(poses[i].position);
      const double max_force = world_.model().bodies[i].translation->max_force;
      data_.forces.push_back({poses[i].position, g.force / max_force});
    }
    for (const Contact& c : world_.contacts()) {
      if (c.separation > 0.005) continue;
      data_.contacts.push_back({0.5 * (c.point_a + c.point_b), 0.25 * c.normal});
    }
    return data_;
  }

 private:
  const World& world_;
  std::vector<size_t> guided_;
  std::vector<std::vector<Vec3>> history_;
  std::vector<GuidanceState> guidance_;
  OverlayData data_;
};

bool SameArrows(const std::vector<OverlayData::Arrow>& a,
                const std::vector<OverlayData::Arrow>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].origin != b[i].origin || a[i].vector != b[i].vector) return false;
  }
  return true;
}

// Runs `scene` to frame `last`, comparing every frame; a second builder sees frames before
// `first` through Advance only (a partial render) and must agree from `first` on.
void CompareOverFrames(const std::string& scene, std::int64_t first, std::int64_t last,
                       int* frames_with_contacts, size_t* longest_trail) {
  const LoadResult loaded = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + scene);
  ASSERT_TRUE(loaded.model.has_value()) << loaded.diagnostics.Format();
  const Model& model = *loaded.model;
  World world(model);
  FormerOverlayBuilder former(world);
  OverlayBuilder full(model), partial(model);
  FrameSampler sampler(world);
  *frames_with_contacts = 0;
  *longest_trail = 0;
  OverlayData a, b;
  const bool ok = sampler.Run(
      last,
      [&](const FrameSnapshot& frame) {
        const OverlayData& expected = former.Frame(frame.poses);
        const Status s = full.Frame(frame, &a);
        EXPECT_TRUE(s.ok()) << s.message();
        EXPECT_EQ(a.paths, expected.paths) << "frame " << frame.frame;
        EXPECT_EQ(a.targets, expected.targets) << "frame " << frame.frame;
        EXPECT_EQ(a.trails, expected.trails) << "frame " << frame.frame;
        EXPECT_TRUE(SameArrows(a.forces, expected.forces)) << "frame " << frame.frame;
        EXPECT_TRUE(SameArrows(a.contacts, expected.contacts)) << "frame " << frame.frame;
        if (frame.frame < first) {
          EXPECT_TRUE(partial.Advance(frame).ok());
        } else {
          EXPECT_TRUE(partial.Frame(frame, &b).ok());
          EXPECT_EQ(b.trails, a.trails) << "frame " << frame.frame;
          EXPECT_EQ(b.targets, a.targets) << "frame " << frame.frame;
        }
        *frames_with_contacts += a.contacts.empty() ? 0 : 1;
        for (const auto& t : a.trails) *longest_trail = std::max(*longest_trail, t.size());
        return !::testing::Test::HasFailure();
      },
      [&]() {
        former.Step();
        return true;
      });
  EXPECT_TRUE(ok) << world.failure();
}

TEST(render_overlay_builder_sim, SimplyImplicitMatchesTheFormerBuilder) {
  int contacts = 0;
  size_t trail = 0;
  CompareOverFrames("simply_implicit_rigid.yaml", 20, 45, &contacts, &trail);
  EXPECT_GT(contacts, 0) << "the test should see contacts";
  EXPECT_GT(trail, 40u) << "the test should see trails grow";
}

TEST(render_overlay_builder_sim, KnockedAndBirdMatchTheFormerBuilder) {
  // A guided body knocked by a stone that spawns at 1.5 s; the paper's bird (joints).
  int contacts = 0;
  size_t trail = 0;
  CompareOverFrames("examples/knocked.yaml", 30, 60, &contacts, &trail);
  EXPECT_GT(trail, 20u);
  CompareOverFrames("bird.yaml", 10, 30, &contacts, &trail);
  EXPECT_GT(trail, 10u);
}

}  // namespace
}  // namespace guidesim
