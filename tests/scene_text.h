#pragma once
// Scenes that a test writes as YAML text, loaded as if read from a file.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "scene/loader.h"

namespace guidesim::test {

// The shipped meshes' folder (cube.obj, floor_bumps.obj, ...): mesh files of a scene loaded
// with base_dir = kAssetsDir resolve there.
inline const std::string kAssetsDir = std::string(GUIDESIM_SOURCE_DIR) + "/assets";

// The Model of `yaml`, read as the file `file` of the folder `base_dir` (where its mesh files
// resolve); the test fails, showing the messages, when it does not load.
inline Model LoadModel(const std::string& yaml, const std::string& base_dir = "",
                       const std::string& file = "scene.yaml") {
  const LoadResult r = LoadSceneFromString(yaml, file, base_dir);
  EXPECT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  return r.model ? *r.model : Model{};
}

// `text` loaded as the file scene.yaml of `base_dir`, with features not supported yet allowed
// (check_supported off), for tests of what the reader says.
inline LoadResult LoadText(const std::string& text, const std::string& base_dir = "") {
  LoadOptions options;
  options.check_supported = false;
  return LoadSceneFromString(text, "scene.yaml", base_dir, options);
}

// The 1-based line of the first occurrence of `needle` in `text`.
inline int LineOf(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  if (pos == std::string::npos) return 0;
  const auto end = text.begin() + static_cast<long>(pos);
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

// Expects LoadText(text, base_dir) to give exactly one error, in scene.yaml at line:col (col
// 0: not checked), whose message is `message` exactly or, when `substring` is set, contains it.
// Returns the message found ("" when not exactly one error).
inline std::string ExpectOneError(const std::string& text, int line, int col,
                                  const std::string& message, bool substring = false,
                                  const std::string& base_dir = "") {
  SCOPED_TRACE(text.size() < 200 ? text : text.substr(0, 200) + "...");
  const LoadResult r = LoadText(text, base_dir);
  EXPECT_FALSE(r.model.has_value());
  if (r.diagnostics.Total() != 1 || r.diagnostics.Items().empty()) {
    ADD_FAILURE() << "expected exactly one error, got " << r.diagnostics.Total() << ":\n"
                  << r.diagnostics.Format();
    return "";
  }
  const Diagnostic& d = r.diagnostics.Items()[0];
  EXPECT_EQ(d.loc.file, "scene.yaml");
  EXPECT_EQ(d.loc.line, line) << r.diagnostics.Format();
  if (col > 0) {
    EXPECT_EQ(d.loc.col, col) << r.diagnostics.Format();
  }
  if (substring) {
    EXPECT_NE(d.message.find(message), std::string::npos) << r.diagnostics.Format();
  } else {
    EXPECT_EQ(d.message, message);
  }
  return d.message;
}

}  // namespace guidesim::test
