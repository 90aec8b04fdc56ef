#pragma once
// Frame sampling: frame i shows the state at time i / fps. Frame times rarely fall on a
// substep, so the poses are interpolated between the two substeps around them (linear for
// positions, slerp for orientations): exact at a substep, second-order accurate between.
#include <functional>
#include <vector>

#include "math/pose.h"
#include "math/types.h"
#include "sim/world.h"

namespace guidesim {

// Runs `world` from its current state until the last frame's time and calls
// `on_frame(i, poses)` for frames first..last in order (0-based, inclusive). The simulation
// always starts where the world is (normally t = 0), so skipped frames are still simulated.
// `on_step` (optional) is called after every control timestep. `on_skipped_frame` (optional)
// is called, in order, for the frames 0..first-1 that are simulated but not wanted, with their
// poses: for per-frame state that depends on every frame, such as a smoothed follow camera
// (Renderer::AdvanceCamera). Returns false early when a callback returns false,
// or when the world fails (World::failure()).
bool RunFrames(
    World& world, int first, int last,
    const std::function<bool(int frame, const std::vector<BodyPose>& poses)>& on_frame,
    const std::function<bool(const World&)>& on_step = nullptr,
    const std::function<void(int frame, const std::vector<BodyPose>& poses)>& on_skipped_frame =
        nullptr);

// Poses of every body in state `s`.
std::vector<BodyPose> PosesOf(const World& world, const State& s);

}  // namespace guidesim
