#pragma once
// The YAML reader for scene format v1 (docs/scene-format.md) and its validation.
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "scene/model.h"

namespace guidesim {

struct LoadOptions {
  // Refuse, with a "not supported yet" error at their line, the parts of format v1 whose
  // behaviour is not built yet (see CheckSupported). Tests of the reader turn this off.
  bool check_supported = true;
  // Folders searched for relative mesh files after the scene's own folder, in order (the
  // command line's --assets folders, then those of GUIDESIM_ASSETS; see AssetPathFolders).
  // Relative folders resolve against the current directory.
  std::vector<std::string> asset_dirs;
};

// The folders of a colon-separated asset path such as $GUIDESIM_ASSETS, in order (empty
// entries skipped).
std::vector<std::string> AssetPathFolders(const std::string& colon_separated);

struct LoadResult {
  std::optional<Model> model;    // set only when there are no errors
  Diagnostics diagnostics;
};

// Reads and validates the scene file at `path`. Relative mesh files resolve against its folder.
LoadResult LoadScene(const std::string& path, const LoadOptions& options = {});

// Same, from text; `file_name` is used in messages and `base_dir` to resolve mesh files.
LoadResult LoadSceneFromString(const std::string& text, const std::string& file_name,
                               const std::string& base_dir, const LoadOptions& options = {});

// Adds a "not supported yet" error for each part of `model` whose behaviour is not built.
void CheckSupported(const Model& model, Diagnostics& diagnostics);

}  // namespace guidesim
