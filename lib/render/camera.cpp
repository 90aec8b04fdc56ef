#include "render/camera.h"

#include <cmath>

namespace guidesim {

CameraRig::CameraRig(const Model& model) : model_(model) {
  const int i = model.camera.follow_index;
  if (i >= 0 && i < static_cast<int>(model.bodies.size())) {
    body_ = model.bodies[static_cast<size_t>(i)].position;
  }
  anchor_ = body_;
}

void CameraRig::Advance(const std::vector<BodyPose>& poses) {
  ++frame_;
  const Camera& c = model_.camera;
  if (c.follow_index < 0 || c.follow_index >= static_cast<int>(poses.size())) return;
  body_ = poses[static_cast<size_t>(c.follow_index)].position;
  if (frame_ == 0 || !(c.follow_smoothing > 0)) {
    anchor_ = body_;
    return;
  }
  const double dt = model_.FrameTime(frame_) - model_.FrameTime(frame_ - 1);
  const double k = 1 - std::exp(-dt / c.follow_smoothing);
  anchor_ += k * (body_ - anchor_);
}

CameraView CameraRig::View() const {
  const Camera& c = model_.camera;
  CameraView v;
  v.up = c.up;
  v.fov = c.fov;
  v.eye = c.position;
  v.target = c.look_at;
  if (c.follow_index >= 0 && c.follow_index < static_cast<int>(model_.bodies.size())) {
    v.target = body_;
    if (c.follow_moves) v.eye = anchor_ + c.follow_offset;
  }
  return v;
}

}  // namespace guidesim
