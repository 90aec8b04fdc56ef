#pragma once
// `render SCENE --compare timed`: the paper's argument, side by side. The guided shot (left
// panel) beside the classic keyframe drive the paper argues against (right panel): the same
// bodies and actuators (alpha, max force and torque, sensor, compensation), but each
// actuator's target moved along the same path by the clock, at the constant speed that
// reaches the last key when the guided target did, never waiting (control/target.h,
// TimedTranslationParam and TimedRotationParam; Model actuators' timed_arrival).
//
// The travel time T of each actuator comes from a first simulation of the guided shot: the
// time from the body's spawn to the first timestep at whose end its target had reached the
// path's end (target_u >= MaxParam()). A loop has no end: T is the time its target took for
// one lap (target_u >= MaxParam(), the period), and the timed target goes on round at that
// pace. A target that never gets there within the shot's duration gets T = duration -
// spawn_time (reached = false): the timed target arrives at the last frame. That first run
// stops as soon as every T is known; then both shots are simulated in lockstep and each frame
// is rendered twice, one Renderer per panel (same options, same camera settings; a `follow`
// camera follows the body of its own panel).
//
// Each panel is the scene's (or --width x --height) full size, so the frames are 2 W x H: a
// panel keeps the shot's framing and vertical field of view, where W/2-wide panels would crop
// the sides of a wide shot to a portrait. A label on an opaque box at each panel's top-left
// corner says which is which (render/label.h, DejaVu Sans through FreeType).
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "scene/model.h"
#include "shot/shot.h"

namespace guidesim {

// Widest compared frame (2 W; render's --width is at most 8192, so only a library caller can
// pass it).
inline constexpr int kMaxCompareFrameWidth = 16384;

// The values `--compare` accepts, for the usage message.
inline constexpr const char* kCompareModes = "timed";

// One actuator's travel time T, measured on the guided shot.
struct GuidedArrival {
  int body = -1;                 // index in Model::bodies
  bool rotation = false;         // the rotation actuator (else the translation one)
  bool loop = false;             // T is one lap
  bool reached = false;          // the guided target got there within the shot
  double T = 0;                  // from the body's spawn_time (unit: s)
};

// Simulates the guided shot until every actuator's target has reached its path's end (or,
// on a loop, gone round once), or the shot's duration: one GuidedArrival per actuator, in
// body order, translation before rotation. Error: the world blew up (its failure).
Status MeasureGuidedArrivals(const Model& model, std::vector<GuidedArrival>* out);

// `model` with each actuator driven by the clock: its timed_arrival set to the arrival's T.
Model TimedModel(const Model& model, const std::vector<GuidedArrival>& arrivals);

// "body 'bird' translation: T = 5.34 s; 'wing' rotation (loop, one lap): T = 0.42 s; ..."
std::string DescribeArrivals(const Model& model, const std::vector<GuidedArrival>& arrivals);

// The panels' labels.
std::string GuidedPanelLabel(const Model& model);
std::string TimedPanelLabel(const Model& model);

// The label's colours (sRGB bytes) and size: the text's em height is the panel height /
// kLabelHeightDivisor (at least kMinLabelPixels), on a box at (margin, margin), margin =
// that height / 2.
inline constexpr std::uint8_t kLabelColor[3] = {255, 255, 255};
inline constexpr std::uint8_t kLabelBoxColor[3] = {24, 24, 28};
inline constexpr int kLabelHeightDivisor = 24;
inline constexpr int kMinLabelPixels = 9;

// Renders the compared shot into options.output (empty: out/NAME_compare_timed): frames
// 2 W x H named as render's, manifest.json (its width 2 W), and the video when asked.
// options.cache, options.resume and options.profile are refused (kUsage): the comparison
// simulates both shots itself; so is a scene without actuators (both panels would be alike). The result's note lists the travel times T found.
ShotResult RenderCompareShot(const Model& model, const RenderShotOptions& options);

}  // namespace guidesim
