#pragma once
// The scene's camera, frame by frame: fixed (look_at), aimed at a body (`follow: NAME`), or
// moving with it (`follow: {body, offset, smoothing}`).
//
// A moving camera keeps an anchor point that follows the body's position (its origin) with
// exponential smoothing from frame to frame, computed from the frame times:
//   anchor_0 = body_0,  anchor_i = anchor_{i-1} + (1 - exp(-(t_i - t_{i-1}) / smoothing))
//                                                 (body_i - anchor_{i-1}),
// (smoothing 0: anchor_i = body_i). The eye is anchor_i + offset, aimed at body_i, so the body
// stays at the image centre and the camera lags behind it by about `smoothing` seconds.
// The anchor depends on every earlier frame: Advance must see every frame from 0 in order,
// also those not drawn (before --frames A, kept by --resume), so that a partial render shows
// the same pictures as the full one.
#include <vector>

#include "math/pose.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim {

// The camera of one frame (world coordinates).
struct CameraView {
  Vec3 eye{0, 3, 12};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  double fov = DegToRad(45);     // vertical (unit: rad)
};

class CameraRig {
 public:
  // `model` must outlive the rig.
  explicit CameraRig(const Model& model);

  // Moves on to the next frame (the first call is frame 0) with the bodies at `poses`
  // (one per Model::bodies entry).
  void Advance(const std::vector<BodyPose>& poses);
  // Index of the frame the rig is at; -1 before the first Advance.
  int frame() const { return frame_; }
  // The view at the current frame (before the first Advance: the view at the model's
  // initial poses).
  CameraView View() const;

 private:
  const Model& model_;
  int frame_ = -1;
  Vec3 anchor_{0, 0, 0};   // moving camera: the smoothed body position
  Vec3 body_{0, 0, 0};     // followed body's position at the current frame
};

}  // namespace guidesim
