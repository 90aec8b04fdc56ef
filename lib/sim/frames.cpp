#include "sim/frames.h"

#include <cmath>

namespace guidesim {

std::vector<BodyPose> PosesOf(const World& world, const State& s) {
  std::vector<BodyPose> poses(s.bodies.size());
  for (size_t i = 0; i < s.bodies.size(); ++i) {
    poses[i].position = world.OriginPosition(i, s.bodies[i]);
    poses[i].rotation = s.bodies[i].q;
    poses[i].visible = s.bodies[i].active;
  }
  return poses;
}

namespace {

std::vector<BodyPose> Interpolate(const World& world, const State& a, const State& b,
                                   double s) {
  std::vector<BodyPose> pa = PosesOf(world, a);
  if (s <= 0) return pa;
  std::vector<BodyPose> pb = PosesOf(world, b);
  if (s >= 1) return pb;
  for (size_t i = 0; i < pa.size(); ++i) {
    pa[i].position = (1 - s) * pa[i].position + s * pb[i].position;
    pa[i].rotation = pa[i].rotation.slerp(s, pb[i].rotation).normalized();
  }
  return pa;
}

}  // namespace

bool RunFrames(World& world, int first, int last,
               const std::function<bool(int, const std::vector<BodyPose>&)>& on_frame,
               const std::function<bool(const World&)>& on_step,
               const std::function<void(int, const std::vector<BodyPose>&)>& on_skipped_frame) {
  const Model& model = world.model();
  const double h = world.SubstepLength();
  // Frames before `first` are visited only when someone wants them.
  int next = on_skipped_frame ? 0 : first;
  bool stop = false;
  auto emit = [&](int i, const std::vector<BodyPose>& poses) {
    if (i >= first) return on_frame(i, poses);
    on_skipped_frame(i, poses);
    return true;
  };
  // Frames at or before the current time are taken from the current state.
  while (next <= last && model.FrameTime(next) <= world.state().time + 0.5e-9 * h) {
    if (!emit(next, PosesOf(world, world.state()))) return false;
    ++next;
  }
  while (next <= last && !stop) {
    world.Step([&](const State& before, const State& after) {
      while (!stop && next <= last && model.FrameTime(next) <= after.time + 0.5e-9 * h) {
        const double s = (model.FrameTime(next) - before.time) / (after.time - before.time);
        if (!emit(next, Interpolate(world, before, after, s))) stop = true;
        ++next;
      }
    });
    if (world.failed()) return false;  // World::failure() says why; no frame saw the blow-up
    if (!stop && on_step && !on_step(world)) stop = true;
  }
  return !stop;
}

}  // namespace guidesim
