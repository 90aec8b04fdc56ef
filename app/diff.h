#pragma once
// `guidesim diff REF NEW`: image regression diffs between two frame folders (their
// frame_*.png files, matched by name) or two PNG files.
#include <optional>
#include <string>

namespace guidesim {

// The largest --psnr: far above the PSNR of any two different 8-bit frames diff reads (at
// most about 131 dB, one channel off by one in 67,108,864 pixels); identical frames have an
// infinite PSNR and pass any.
inline constexpr double kMaxPsnrDb = 1000;

struct DiffArgs {
  std::string ref;                 // folder or PNG file
  std::string cand;                // NEW: folder or PNG file (the same kind as ref)
  int max_diff = 0;                // a pixel differs when a channel differs by more, 0..255
  // Allowed fraction of differing pixels per frame, 0..1. When neither it nor min_psnr is
  // given, 0; with min_psnr alone, frames are judged by PSNR only.
  std::optional<double> max_fraction;
  std::optional<double> min_psnr;  // minimum PSNR in dB per frame, if given
  std::string out;                 // folder for the heat maps of frames that differ
  std::string json;                // machine-readable report (none when empty)
  bool summary = false;            // print the summary line only, not the table
};

// The fraction limit a frame is judged by: --max-fraction if given, else none when --psnr is
// given (PSNR alone judges), else 0.
std::optional<double> FractionLimit(const DiffArgs& args);

// Prints a table (unless args.summary) and a summary line to stdout. Heat maps are written
// only for frames with a differing pixel. Returns 0 when every frame is within
// tolerance and none is missing, extra or of another size; 1 otherwise (also for unreadable
// PNGs and unwritable outputs); 2 on usage errors.
int RunDiff(const DiffArgs& args);

}  // namespace guidesim
