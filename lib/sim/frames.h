#pragma once
// Frame sampling, the simulation's side of the frame-snapshot stage: frame i shows the state
// at time i / fps. Frame times rarely fall on a substep, so the poses are interpolated
// between the two substeps around them (linear for positions, slerp for orientations): exact
// at a substep, second-order accurate between. Each frame becomes a FrameSnapshot
// (snapshot/snapshot.h): the poses, the overlay marks (targets, forces, trails, contacts) and
// the guidance samples of the timesteps since the previous frame.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/status.h"
#include "math/pose.h"
#include "math/types.h"
#include "sim/world.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// What the sampler carries between timesteps besides the World's State: the next frame to
// make and the trail points gathered since the last one. A checkpoint of a shot is a State
// and a SamplerState, both at the same timestep boundary.
struct SamplerState {
  std::int64_t next_frame = 0;
  // Per body with a translation actuator (in body order): its frame origin at the end of the
  // timesteps since the last frame (GuideMark::trail).
  std::vector<std::vector<Vec3>> trails;
  // The guidance samples of the timesteps since the last frame (FrameSnapshot::samples).
  std::vector<GuideSample> samples;
};
void EncodeSamplerState(const SamplerState& state, std::string* out);
Status DecodeSamplerState(std::string_view bytes, const Model& model, SamplerState* out);

class FrameSampler {
 public:
  // Starts at the world's state: a World at t = 0 begins with frame 0 (its trails with the
  // initial positions); a World restored from a checkpoint with the SamplerState saved with it.
  explicit FrameSampler(World& world);
  FrameSampler(World& world, SamplerState state);

  // Steps the world until frame `last` (inclusive) has been made, calling on_frame for every
  // frame from state().next_frame on, in order; on_step (optional) after every timestep,
  // between frames (where a checkpoint may be taken). The frames inside a timestep are made
  // at their substeps but handed to on_frame once the timestep is over (so that a frame at
  // its end carries that timestep's guidance sample): on_frame reads the snapshot, not the
  // World. False when a callback returns false or the world fails (World::failure() says
  // why; no snapshot ever shows the broken state).
  bool Run(std::int64_t last, const std::function<bool(const FrameSnapshot&)>& on_frame,
           const std::function<bool()>& on_step = nullptr);

  const SamplerState& state() const { return state_; }
  // The time the phase "snapshot" of the world's profile counts (World::SetProfile).
  void SetProfile(StepProfile* profile) { profile_ = profile; }
  // Whether the snapshots get the deformed surfaces (FrameSnapshot::meshes; default true). A
  // reader that never draws them (the report) skips their cost; nothing else changes.
  void SetMakeMeshes(bool make) { make_meshes_ = make; }

 private:
  void MakeSnapshot(std::int64_t frame, const std::vector<BodyState>& a,
                    const std::vector<BodyState>& b, double s, FrameSnapshot* out);
  // At a timestep boundary: the trail points and the guidance samples.
  void GatherStep();

  World& world_;
  SamplerState state_;
  std::vector<size_t> guided_;   // bodies with a translation actuator
  std::vector<size_t> sampled_;  // bodies with a translation or a rotation actuator
  StepProfile* profile_ = nullptr;
  bool make_meshes_ = true;
};

// The poses of every body with the bodies in `bodies`.
std::vector<BodyPose> PosesOf(const World& world, const std::vector<BodyState>& bodies);

// Runs `world` from its current state (normally t = 0) until frame `last` and calls
// on_frame for frames first..last in order; the frames before `first` are simulated and,
// when on_skipped_frame is given, passed to it (per-frame state that depends on every frame:
// a smoothed follow camera, the overlay's trails). A FrameSampler underneath.
bool RunFrames(World& world, std::int64_t first, std::int64_t last,
               const std::function<bool(const FrameSnapshot&)>& on_frame,
               const std::function<void(const FrameSnapshot&)>& on_skipped_frame = nullptr);

}  // namespace guidesim
