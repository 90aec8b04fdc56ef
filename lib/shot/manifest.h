#pragma once
// manifest.json of an output folder: what made its frames (the shot: the scene's hash, with
// its meshes' geometry as loaded, the guidesim version, fps, size and multisampling) and, per
// frame, a hash of the simulated state it shows and of the options it was drawn with (its
// look: size, multisampling, overlays). `render --resume` keeps the frames whose state and
// look still match, and draws the others again; a folder made by another shot is refused
// unless `--force`.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/hash.h"
#include "core/status.h"
#include "math/pose.h"

namespace guidesim {

// An output folder's manifest.json is read only up to this size (one entry is about 70
// bytes: room for the most frames a scene may have, limits::kMaxFrames = 1,000,000).
inline constexpr std::uint64_t kMaxManifestBytes = std::uint64_t{128} << 20;  // 128 MiB

// "frame_NNNNN.png", the name of a frame's file.
std::string FrameFileName(std::int64_t frame);
// The reverse: true when `name` is FrameFileName(n) for some frame n >= 0 (its one spelling).
bool ParseFrameFileName(const std::string& name, std::int64_t* frame);

// The hash of the poses a frame shows (positions, orientations, visibility).
std::uint64_t HashPoses(const std::vector<BodyPose>& poses);

// A frame's look: every render option that changes its pixels and is not the scene's (the
// scene's own render keys are in its hash), as 16 hex digits. `overlays`: their names, in
// the order drawn, comma-separated ("" none).
std::string FrameLook(int width, int height, int samples, const std::string& overlays);

// What one frame's file shows: the state hash (HashPoses, hex) and the look (FrameLook).
struct FrameEntry {
  std::string state_hash;
  std::string look;
  bool operator==(const FrameEntry&) const = default;
};

struct Manifest {
  std::string version;
  std::string scene_hash;        // FNV-1a 64 of the scene file's bytes, hex
  double fps = 0;
  int width = 0, height = 0, samples = 0;
  int frame_count = 0;           // frames of the whole shot
  std::string overlays;          // the last run's overlays (FrameLook's spelling), for people
  std::map<std::string, FrameEntry> frames;  // file name -> what it shows

  // The same scene, version and picture settings (frames may differ).
  bool SameShot(const Manifest& other) const;
  // The JSON text, in time linear in the frames (1e6 frames: docs/security.md).
  std::string ToJson() const;
  // Parses `text`; an error when it is not a guidesim manifest, or when it lists a name that
  // is not one of the shot's frames (FrameFileName(n), 0 <= n < frame_count) or a state hash
  // or look that is not 16 hex digits: a list that names other files is never taken. A frame
  // with no look (written before looks were kept) gets "", which matches no run's.
  static Status FromJson(const std::string& text, Manifest* out);
};

}  // namespace guidesim
