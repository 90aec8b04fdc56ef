#pragma once
// What every guidesim subcommand shares: loading the scene (its messages on stderr) and
// stopping cleanly on SIGINT or SIGTERM.
#include <csignal>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "scene/model.h"
#include "shot/frame_source.h"

namespace guidesim {

// Loads the scene; prints its warnings to stderr; on errors prints them all to stderr and
// returns nullopt (the command exits 2). Mesh files are looked for in the scene's folder,
// then in `assets`, then in the folders of GUIDESIM_ASSETS.
std::optional<Model> LoadOrReport(const std::string& path, const std::vector<std::string>& assets);

// Registers the files a command reads (core/atomic_file.h ProtectInputFile), so that no
// output of the run can replace them: the scene file and every mesh file of `model`
// (LoadOrReport does it), and `cache` when it is read (render, export, report).
void ProtectSceneInputs(const Model& model);
void ProtectCacheInput(const std::string& cache);

// Two outputs naming one file, or an output naming an input (CheckDistinctFiles): prints
// "guidesim COMMAND: error: ..." and returns false (the command exits 2).
bool CheckOutputFiles(const char* command, const std::vector<NamedPath>& outputs,
                      const std::vector<NamedPath>& inputs);

// While one lives, SIGINT and SIGTERM set StopSignal() (the signal's number) instead of
// killing the process, so that a command stops after the current frame or step and leaves
// only whole files; the previous handlers come back when it is destroyed.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction int_ {}, term_ {};
};
// The signal received since the last StopSignals was made (0: none).
int StopSignal();
const char* SignalName(int sig);  // "SIGINT", "SIGTERM"

// The frames of `scene`'s shot (ForEachShotFrame): from `cache` when not empty (made by this
// build), else by simulating; stopped by StopSignal() (a StopSignals must live meanwhile).
ShotFramesOptions ShotFrames(const std::string& scene, const std::string& cache);

// "1 guided body", "2 guided bodies": n and the singular or the plural.
std::string CountOf(long long n, const char* singular, const char* plural);

}  // namespace guidesim
