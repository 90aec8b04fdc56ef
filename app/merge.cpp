// guidesim merge SCENE [-o DIR] [--frames A:B] [--video FILE] [--force]: the finishing step of
// a farm render (shot/merge.h, docs/farm.md): checks the frames the chunks rendered into DIR,
// merges their lists into DIR/manifest.json and, if asked, encodes the video.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/common.h"
#include "core/progress.h"
#include "io/video.h"
#include "shot/merge.h"

namespace guidesim {

int RunMerge(const MergeArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene, args.assets);
  if (!model) return kExitUsage;
  const Model& m = *model;
  MergeShotOptions o;
  o.scene_path = args.scene;
  o.output = args.output;
  if (!args.frames.empty()) {
    int first = 0, last = 0;
    std::string error;
    if (!ParseFrameRange(args.frames, m.FrameCount(), &first, &last, &error)) {
      std::cerr << "guidesim merge: error: " << error << "\n";
      return kExitUsage;
    }
    o.first = first;
    o.last = last;
  }
  if (!args.video.empty() && !VideoWriter::SupportedExtension(args.video)) {
    std::cerr << "guidesim merge: error: --video: expected a .mp4, .webm or .gif file, got '"
              << args.video << "'\n";
    return kExitUsage;
  }
  if (!CheckOutputFiles("merge", {{"--video", args.video}}, {{"SCENE", args.scene}})) {
    return kExitUsage;
  }
  o.video = args.video;
  o.force = args.force;
  o.progress = !args.quiet && Progress::StderrIsTerminal();
  std::optional<StopSignals> stop_signals(std::in_place);
  o.stop = []() { return StopSignal(); };
  const ShotResult r = MergeShot(m, o);
  stop_signals.reset();
  switch (r.exit) {
    case ShotExit::kUsage:
    case ShotExit::kFailure:
      std::cerr << "guidesim merge: error: " << r.error << "\n";
      return r.exit == ShotExit::kUsage ? kExitUsage : kExitFailure;
    case ShotExit::kInterrupted:
      std::fprintf(stderr, "guidesim merge: interrupted (%s)%s\n", SignalName(r.signal),
                   r.listed > 0 ? "; the manifest is merged, the video is not written"
                                : "; nothing merged");
      return 128 + r.signal;
    case ShotExit::kOk:
      break;
  }
  if (!r.note.empty()) std::cerr << "guidesim merge: " << r.note << "\n";
  std::printf("merged %s (frames %lld:%lld checked, %d listed in all) into %s%s%s in %.2f s\n",
              CountOf(r.kept, "chunk", "chunks").c_str(), static_cast<long long>(r.first),
              static_cast<long long>(r.last), r.listed,
              (r.dir / "manifest.json").string().c_str(), args.video.empty() ? "" : " and ",
              args.video.c_str(), r.wall);
  return kExitOk;
}

}  // namespace guidesim
