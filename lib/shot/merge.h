#pragma once
// guidesim merge: the finishing step of a farm render. The chunks (render --chunk, each a
// frame range rendered by its own process, maybe on its own machine, into one folder) list
// their frames in DIR/chunks/chunk_AAAAA-BBBBB.json. MergeShot checks that every frame of the
// range asked for is listed by one of them (or by DIR/manifest.json) and is a whole PNG of the
// shot's size, then writes DIR/manifest.json listing them all, removes the chunks' files and,
// if asked, encodes the video from the PNGs. When a frame is missing or bad, it writes nothing
// and says which frames and which chunk they belong to (docs/farm.md).
#include <cstdint>
#include <functional>
#include <string>

#include "scene/model.h"
#include "shot/shot.h"

namespace guidesim {

struct MergeShotOptions {
  std::string scene_path;        // its bytes: the scene hash every manifest must have
  std::string output;            // the shot's folder; empty: out/NAME
  std::int64_t first = 0, last = -1;  // the frames that must be there; last -1: the last frame
  std::string video;             // also encode the frames into this .mp4, .webm or .gif
  bool force = false;            // drop manifests of another shot instead of refusing
  bool progress = false;         // a progress bar on stderr
  std::function<int()> stop;     // polled after each frame: a signal's number stops the merge
};

// result.listed: frames manifest.json lists now; result.written: frames checked; result.kept:
// chunk manifests merged. kFailure with the missing or bad frames in result.error.
ShotResult MergeShot(const Model& model, const MergeShotOptions& options);

// Frame numbers as ranges, "3, 7:9, 12" (at most `max_ranges`, then "and N more").
std::string FrameRanges(const std::vector<std::int64_t>& frames, std::size_t max_ranges = 8);

}  // namespace guidesim
