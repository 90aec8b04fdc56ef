#pragma once
// manifest.json of an output folder: what made its frames (the scene file's hash, the
// guidesim version, fps and size) and, per frame, a hash of the simulated state it shows.
// `render --resume` keeps the frames that still match; a folder made by another scene or
// version is refused unless `--force`.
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

struct Manifest {
  std::string version;
  std::string scene_hash;        // FNV-1a 64 of the scene file's bytes, hex
  double fps = 0;
  int width = 0, height = 0, samples = 0;
  int frame_count = 0;           // frames of the whole shot
  std::map<std::string, std::string> frames;  // file name -> state hash (hex)

  // The same scene, version and picture settings (frames may differ).
  bool SameShot(const Manifest& other) const;
  // The JSON text, in time linear in the frames (1e6 frames: docs/security.md).
  std::string ToJson() const;
  // Parses `text`; an error when it is not a guidesim manifest, or when it lists a name that
  // is not one of the shot's frames (FrameFileName(n), 0 <= n < frame_count) or a state hash
  // that is not 16 hex digits: a list that names other files is never taken.
  static Status FromJson(const std::string& text, Manifest* out);
};

}  // namespace guidesim
