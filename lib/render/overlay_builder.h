#pragma once
// The debug overlays of each frame (render.overlay, --overlay; the paper's Figure 1), made
// from the Model and the frames' snapshots: no physics here, the snapshots carry what the
// simulation knew (sim/frames.h makes them, cache/ stores them).
//
//   paths     each translation actuator's Cardinal spline through its keys, sampled once at
//             ceil(MaxParam() * 32) + 1 evenly spaced parameters (both ends included)
//   targets   the translation target of every active guided body (GuideMark::target)
//   trails    per guided body: every GuideMark::trail point of the frames so far, then the
//             frame's pose position (an inactive body keeps its last trail; empty before)
//   forces    per active guided body, an arrow from its pose position along
//             GuideMark::force (already divided by max_force: 1 m at full force)
//   contacts  per touching contact, an arrow of 0.25 m along its normal from its point
//
// Lists run in body order (paths and trails: one entry per body with a translation
// actuator, active or not; targets and forces: active bodies only).
#include <cstdint>
#include <vector>

#include "core/status.h"
#include "render/renderer.h"
#include "scene/model.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// Length of the contact arrows (unit: m).
inline constexpr double kContactArrowLength = 0.25;
// Path samples per unit of spline parameter (per key interval).
inline constexpr int kPathSamplesPerKey = 32;

class OverlayBuilder {
 public:
  // Samples the paths. `model` must outlive the builder.
  explicit OverlayBuilder(const Model& model);

  // Takes the snapshot of the next frame, drawn or not: every frame from 0 must be given in
  // order (to Advance or Frame), since the trails accumulate. Fails, and keeps nothing of
  // `frame`, when it is not the frame due ("got frame 7 where frame 5 was due") or does not
  // fit the model (pose count, guide marks not one per guided body in body order).
  Status Advance(const FrameSnapshot& frame);

  // Advance, then the overlay of `frame` into *out.
  Status Frame(const FrameSnapshot& frame, OverlayData* out);

  // The frame due next (0 before the first).
  std::int64_t next_frame() const { return next_frame_; }

 private:
  const Model& model_;
  std::vector<int> guided_;                 // bodies with a translation actuator, in order
  std::vector<std::vector<Vec3>> paths_;    // per guided body, then the scripts' set_path paths
  std::vector<std::vector<Vec3>> history_;  // per guided body: the trail points so far
  std::vector<std::vector<Vec3>> trails_;   // per guided body: the last trail shown
  std::int64_t next_frame_ = 0;
};

}  // namespace guidesim
