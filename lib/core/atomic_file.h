#pragma once
// Atomic output: write to a temporary file in the destination folder, then rename it over
// the destination. An interrupted run never leaves a truncated file under the final name.
#include <cstdio>
#include <functional>
#include <string>

namespace guidesim {

// A file being written under a temporary name next to `path`. Commit() closes it and renames
// it to `path`; destroying it uncommitted removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Empty string on success, else a message such as "cannot write 'x': Permission denied".
  std::string Open();
  std::FILE* file() { return file_; }
  std::string Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
  std::FILE* file_ = nullptr;
};

// Writes `bytes` to `path` atomically. Empty string on success, else a message.
std::string WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace guidesim
