#pragma once
// The guidesim subcommands. Each returns the process exit status.
#include <optional>
#include <string>

namespace guidesim {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // runtime failure (unwritable output, GL error, ...)
inline constexpr int kExitUsage = 2;    // bad input: scene errors, usage mistakes

struct CheckArgs {
  std::string scene;
};

struct SimulateArgs {
  std::string scene;
  std::string csv;
  bool stats = false;
  bool quiet = false;            // no progress bar
};

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string frames;            // "A:B"
  std::optional<int> width, height, samples;
  std::optional<std::string> overlay;  // "paths,targets,..." or "none"; default: the scene's
  bool quiet = false;            // no progress bar
  int encode_threads = 1;        // PNG encoding threads beside rendering; 0: inline
  std::string video;             // also pipe the frames into ffmpeg: .mp4, .webm or .gif
  bool no_frames = false;        // with --video: no PNG files
  bool resume = false;           // keep the frames that match the folder's manifest
  bool force = false;            // overwrite a folder made by another shot
};

int RunCheck(const CheckArgs& args);
int RunSimulate(const SimulateArgs& args);
int RunRender(const RenderArgs& args);

}  // namespace guidesim
