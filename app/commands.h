#pragma once
// The guidesim subcommands. Each returns the process exit status.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shot/manifest.h"
#include "shot/shot.h"

namespace guidesim {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // runtime failure (unwritable output, GL error, ...)
inline constexpr int kExitUsage = 2;    // bad input: scene errors, usage mistakes

struct CheckArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
};

struct SimulateArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
  std::string csv;
  std::string contacts_csv;
  std::string events_csv;        // the scripts' transitions (docs/guidance.md, "Scripts")
  bool verbose = false;          // -v: every script transition on stderr
  std::string cache;             // write the simulation cache (cache/cache.h)
  int checkpoint_every = 25;     // frames between the cache's State checkpoints; 0: none
  bool checkpoint_every_given = false;  // --checkpoint-every was on the command line
  bool resume = false;           // continue the cache from its last checkpoint
  bool profile = false;          // print the per-phase times
  bool stats = false;
  bool quiet = false;            // no progress bar
};

struct RenderArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
  std::string output;
  std::string frames;            // "A:B", "A", "A:" or ":B"
  std::optional<int> width, height, samples;
  std::optional<std::string> overlay;  // "paths,targets,..." or "none"; default: the scene's
  bool quiet = false;            // no progress bar
  bool verbose = false;          // -v: every script transition of the simulated frames on stderr
  int encode_threads = 1;        // PNG encoding threads beside rendering; 0: inline
  std::string video;             // also pipe the frames into ffmpeg: .mp4, .webm or .gif
  bool no_frames = false;        // with --video: no PNG files
  bool resume = false;           // keep the frames that match the folder's manifest
  bool force = false;            // overwrite a folder made by another shot
  std::string cache;             // render from this simulation cache, not by simulating
  bool profile = false;          // print the per-phase times
  std::string compare;           // "timed": the guided shot beside the timed keyframes (shot/compare.h)
  bool chunk = false;            // one chunk of a farm render (shot/shot.h, docs/farm.md)
};

// `--frames` text: "A:B" (inclusive), "A" (that frame only), "A:" (A to the last frame) or
// ":B" (0 to B), within [0, count). False and *error (the message) otherwise.
bool ParseFrameRange(const std::string& text, int count, int* first, int* last,
                     std::string* error);
// The identity of this build for the simulation cache: the version and a hash of the binary.
std::string BuildId();

int RunCheck(const CheckArgs& args);
int RunSimulate(const SimulateArgs& args);
int RunRender(const RenderArgs& args);

// guidesim export (app/export.cpp): the shot as a glTF 2.0 file (docs/export.md).
struct ExportArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
  std::string output;            // -o: a .glb or .gltf file
  std::string cache;             // read the frames from this simulation cache
  std::string frames;            // "A:B", "A", "A:" or ":B" (default: every frame)
  bool quiet = false;            // no progress bar
};
int RunExport(const ExportArgs& args);

// guidesim report (app/report.cpp): report.html and report.md of the shot (docs/report.md).
struct ReportArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
  std::string output;            // -o: the folder (default out/NAME/report)
  std::string cache;             // read the frames from this simulation cache
  bool quiet = false;            // no progress bar
};
int RunReport(const ReportArgs& args);

// guidesim merge (app/merge.cpp): a farm render's finishing step (shot/merge.h, docs/farm.md).
struct MergeArgs {
  std::string scene;
  std::vector<std::string> assets;  // --assets folders, searched for mesh files
  std::string output;            // -o: the shot's folder (default out/NAME)
  std::string frames;            // the frames that must be there (default: every frame)
  std::string video;             // also encode this video from the frames
  bool force = false;            // drop manifests of another shot
  bool quiet = false;            // no progress bar
};
int RunMerge(const MergeArgs& args);

}  // namespace guidesim
