// guidesim: guided physically-based animation (Lamouret, Gascuel & Gascuel).
//   guidesim check SCENE        validate and summarise a scene
//   guidesim simulate SCENE     run the simulation; telemetry CSV and stats
//   guidesim render SCENE       simulate and write the PNG frame sequence
//   guidesim export SCENE       the shot as a glTF 2.0 file (docs/export.md)
//   guidesim report SCENE       the shot report, report.html and report.md (docs/report.md)
//   guidesim diff REF NEW       compare two frame folders or PNG files
// Exit status: 0 success, 1 runtime failure, 2 bad input or usage.
#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/diff.h"
#include "app/option_checks.h"
#include "cache/cache.h"
#include "guidesim/version.h"

namespace {

// --assets DIR (repeatable), the same for every subcommand that reads a scene.
void AddAssetsOption(CLI::App* cmd, std::vector<std::string>& folders) {
  cmd->add_option("--assets", folders,
                  "Folder searched for mesh files after the scene's folder (repeatable; "
                  "then the folders of GUIDESIM_ASSETS)")
      ->allow_extra_args(false);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace guidesim;
  // A failed ffmpeg must give an error message, not kill us through its closed pipe.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"guidesim: guided physically-based animation, rendered offscreen to PNG frames",
               "guidesim"};
  app.set_version_flag("--version", std::string("guidesim ") + kVersion);
  app.require_subcommand(1);

  CheckArgs check;
  CLI::App* check_cmd = app.add_subcommand(
      "check", "Validate a scene and print its bodies, actuators, joints, frames and duration");
  check_cmd->add_option("scene", check.scene, "Scene file (YAML, format v1)")->required();
  AddAssetsOption(check_cmd, check.assets);

  SimulateArgs sim;
  CLI::App* sim_cmd =
      app.add_subcommand("simulate", "Run the simulation without rendering; write telemetry");
  sim_cmd->add_option("scene", sim.scene, "Scene file (YAML, format v1)")->required();
  AddAssetsOption(sim_cmd, sim.assets);
  sim_cmd->add_option("--csv", sim.csv, "Write the telemetry CSV (one row per body per timestep)");
  sim_cmd->add_option("--contacts-csv", sim.contacts_csv,
                      "Write the contacts CSV (one row per body pair in contact per timestep)");
  sim_cmd->add_option("--events-csv", sim.events_csv,
                      "Write the scripts' transitions: time,script,from,to,event (one row each)");
  sim_cmd->add_option("--cache", sim.cache,
                      "Write a simulation cache: every frame's snapshot and a State checkpoint "
                      "every --checkpoint-every frames (docs/cache-format.md)");
  CLI::Option* checkpoint_every =
      sim_cmd->add_option("--checkpoint-every", sim.checkpoint_every,
                          "Frames between the cache's checkpoints (0: none)")
          ->check(WholeNumberIn(0, kMaxCacheFrames))
          ->capture_default_str();
  sim_cmd->add_flag("--resume", sim.resume,
                    "With --cache: continue an interrupted cache from its last checkpoint");
  sim_cmd->add_flag("--profile", sim.profile,
                    "Print the time of each phase of the step (guide, detect, solve, ...)");
  sim_cmd->add_flag("--stats", sim.stats,
                    "Also print 'stats: steps=N wall_s=X ms_per_step=Y contacts_max=Z', last");
  sim_cmd->add_flag("-q,--quiet", sim.quiet, "No progress bar (it is drawn only on a terminal)");
  sim_cmd->add_flag("-v,--verbose", sim.verbose,
                    "Print every script transition on stderr as it fires");

  RenderArgs render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Simulate the scene (or read a simulation cache) and write its "
                                   "frames as PNG files");
  render_cmd->add_option("scene", render.scene, "Scene file (YAML, format v1)")->required();
  AddAssetsOption(render_cmd, render.assets);
  render_cmd->add_option("-o,--output", render.output,
                         "Output folder (default: out/NAME, NAME the scene's name)");
  render_cmd->add_option("--frames", render.frames,
                         "Frames to write: A:B (inclusive), A (that one), A: (A to the last) or "
                         ":B (0 to B); the simulation still starts at 0 (or, with --cache, the "
                         "frames are read from the cache)");
  render_cmd->add_option("--width", render.width, "Frame width in pixels, 16..8192")
      ->check(WholeNumberIn(16, 8192));
  render_cmd->add_option("--height", render.height, "Frame height in pixels, 16..8192")
      ->check(WholeNumberIn(16, 8192));
  render_cmd->add_option("--samples", render.samples, "Multisampling: 1, 2 or 4")
      ->check(WholeNumberOf({1, 2, 4}));
  render_cmd->add_option("--overlay", render.overlay,
                         "Debug overlays, comma-separated: paths, targets, trails, forces, "
                         "contacts; or none (default: the scene's render.overlay)");
  render_cmd->add_flag("-q,--quiet", render.quiet,
                       "No progress bar (it is drawn only on a terminal)");
  render_cmd->add_flag("-v,--verbose", render.verbose,
                       "Print every script transition of the simulated frames on stderr as it "
                       "fires (frames read from a cache have none)");
  render_cmd->add_option("--encode-threads", render.encode_threads,
                         "Threads that encode and write PNGs while the next frame renders "
                         "(0: none, encode in turn; the bytes are the same either way)")
      ->check(WholeNumberIn(0, 16))
      ->capture_default_str();
  render_cmd->add_option("--video", render.video,
                         "Also write a video (.mp4, .webm or .gif) through the ffmpeg program");
  render_cmd->add_flag("--no-frames", render.no_frames, "With --video: write no PNG frames");
  render_cmd->add_flag("--resume", render.resume,
                       "Skip frames whose files exist, are valid and match manifest.json");
  render_cmd->add_flag("--force", render.force,
                       "Overwrite an output folder made by another scene, version or settings");
  render_cmd->add_option("--cache", render.cache,
                         "Render the frames of a simulation cache (simulate --cache) instead of "
                         "simulating; frames it lacks are simulated from its last checkpoint");
  render_cmd->add_flag("--profile", render.profile,
                       "Print the time of each phase (simulation, snapshot, render, encode, write)");
  render_cmd->add_flag("--chunk", render.chunk,
                       "One chunk of a farm render: --frames A:B into the folder while other "
                       "chunks render theirs into it; listed in DIR/chunks/, merged by "
                       "'guidesim merge' (docs/farm.md)");
  render_cmd->add_option("--compare", render.compare,
                         "timed: render the guided shot beside the classic keyframe drive (the "
                         "same actuators, targets moved at constant speed, never waiting), two "
                         "panels per frame (default folder out/NAME_compare_timed)");

  ExportArgs export_args;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Write the shot as a glTF 2.0 file (.glb or .gltf) for Blender, Houdini, ... "
                "(docs/export.md)");
  export_cmd->add_option("scene", export_args.scene, "Scene file (YAML, format v1)")->required();
  export_cmd->add_option("-o,--output", export_args.output,
                         "Output file: shot.glb (binary) or shot.gltf (JSON, buffer embedded)")
      ->required();
  AddAssetsOption(export_cmd, export_args.assets);
  export_cmd->add_option("--cache", export_args.cache,
                         "Read the frames from a simulation cache (simulate --cache) instead of "
                         "simulating; frames it lacks are simulated from its last checkpoint");
  export_cmd->add_option("--frames", export_args.frames,
                         "Frames to export: A:B (inclusive), A, A: or :B; keys keep their times "
                         "frame / fps");
  export_cmd->add_flag("-q,--quiet", export_args.quiet,
                       "No progress bar (it is drawn only on a terminal)");

  ReportArgs report_args;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "Write the shot report: report.html (plots, red flags) and report.md, where the "
                "guidance strained (docs/report.md)");
  report_cmd->add_option("scene", report_args.scene, "Scene file (YAML, format v1)")->required();
  report_cmd->add_option("-o,--output", report_args.output,
                         "Output folder (default: out/NAME/report, NAME the scene's name)");
  AddAssetsOption(report_cmd, report_args.assets);
  report_cmd->add_option("--cache", report_args.cache,
                         "Read the frames from a simulation cache (simulate --cache) instead of "
                         "simulating; frames it lacks are simulated from its last checkpoint");
  report_cmd->add_flag("-q,--quiet", report_args.quiet,
                       "No progress bar (it is drawn only on a terminal)");

  MergeArgs merge;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge", "Finish a farm render: check the frames its chunks (render --chunk) wrote, "
               "merge their lists into manifest.json, make the video (docs/farm.md)");
  merge_cmd->add_option("scene", merge.scene, "Scene file (YAML, format v1)")->required();
  merge_cmd->add_option("-o,--output", merge.output,
                        "The shot's folder (default: out/NAME, NAME the scene's name)");
  AddAssetsOption(merge_cmd, merge.assets);
  merge_cmd->add_option("--frames", merge.frames,
                        "The frames that must be there: A:B (inclusive), A, A: or :B (default: "
                        "every frame)");
  merge_cmd->add_option("--video", merge.video,
                        "Also encode the frames into a video (.mp4, .webm or .gif) with ffmpeg");
  merge_cmd->add_flag("--force", merge.force,
                      "Drop manifests of another shot (scene, version or size) instead of "
                      "refusing");
  merge_cmd->add_flag("-q,--quiet", merge.quiet,
                      "No progress bar (it is drawn only on a terminal)");

  DiffArgs diff;
  CLI::App* diff_cmd = app.add_subcommand(
      "diff", "Compare two frame folders (frame_*.png, matched by name) or two PNG files");
  diff_cmd->add_option("ref", diff.ref, "Reference folder or PNG file")->required();
  diff_cmd->add_option("new", diff.cand, "New folder or PNG file (same kind as REF)")->required();
  diff_cmd->add_option("--max-diff", diff.max_diff,
                       "A pixel differs when a channel differs by more than N, 0..255 (default 0)")
      ->check(WholeNumberIn(0, 255));
  diff_cmd->add_option("--max-fraction", diff.max_fraction,
                       "Allowed fraction of differing pixels per frame, 0..1 (default 0; with "
                       "--psnr alone, not checked)")
      ->check(NumberIn(0.0, 1.0));
  diff_cmd->add_option("--psnr", diff.min_psnr, "Minimum PSNR per frame in dB")
      ->check(NumberIn(0.0, kMaxPsnrDb));
  diff_cmd->add_option("--out", diff.out,
                       "Write heat-map difference images into this folder (for frames that "
                       "differ)");
  diff_cmd->add_option("--json", diff.json, "Write a machine-readable JSON report");
  diff_cmd->add_flag("--summary", diff.summary, "Print the summary line only, not the table");

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }

  if (*check_cmd) return RunCheck(check);
  if (*sim_cmd) {
    sim.checkpoint_every_given = checkpoint_every->count() > 0;
    return RunSimulate(sim);
  }
  if (*render_cmd) return RunRender(render);
  if (*diff_cmd) return RunDiff(diff);
  if (*export_cmd) return RunExport(export_args);
  if (*report_cmd) return RunReport(report_args);
  if (*merge_cmd) return RunMerge(merge);
  return kExitUsage;
}
