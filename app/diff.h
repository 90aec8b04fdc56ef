#pragma once
// `guidesim diff REF NEW`: image regression diffs between two frame folders (their
// frame_*.png files, matched by name) or two PNG files.
#include <optional>
#include <string>

namespace guidesim {

struct DiffArgs {
  std::string ref;                 // folder or PNG file
  std::string cand;                // NEW: folder or PNG file (the same kind as ref)
  int max_diff = 0;                // a pixel differs when a channel differs by more, 0..255
  double max_fraction = 0.0;       // allowed fraction of differing pixels per frame, 0..1
  std::optional<double> min_psnr;  // minimum PSNR in dB per frame, if given
  std::string out;                 // folder for the heat maps (none when empty)
  std::string json;                // machine-readable report (none when empty)
};

// Prints a table and a summary line to stdout. Returns 0 when every frame is within
// tolerance and none is missing, extra or of another size; 1 otherwise (also for unreadable
// PNGs and unwritable outputs); 2 on usage errors.
int RunDiff(const DiffArgs& args);

}  // namespace guidesim
