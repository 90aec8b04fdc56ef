#pragma once
// Video output through the ffmpeg program: frames are piped to it as raw RGB. The file is
// written under a temporary name (core/atomic_file.h: ffmpeg writes it through an inherited
// descriptor) and renamed when ffmpeg succeeds, like the frames; ffmpeg's
// messages go to an unlinked temporary file and become the error message when it fails.
#include <sys/types.h>

#include <cstdio>
#include <memory>
#include <string>

#include "core/atomic_file.h"
#include "core/image.h"
#include "core/status.h"

namespace guidesim {

class VideoWriter {
 public:
  // True for the extensions guidesim can write: .mp4 (H.264), .webm (VP9), .gif.
  static bool SupportedExtension(const std::string& path);
  // The ffmpeg program on PATH, or an empty string.
  static std::string FindFfmpeg();
  // Ok when `path`'s folder exists and is writable (checked before anything starts), else
  // an error naming the folder.
  static Status CheckFolder(const std::string& path);

  ~VideoWriter();
  // Starts ffmpeg for frames of width x height at fps.
  Status Open(const std::string& path, int width, int height, double fps);
  // Pipes one frame to ffmpeg; an error when ffmpeg has stopped taking frames (its message).
  Status Write(const Image& image);
  // Ends the stream, waits for ffmpeg and renames the file into place.
  Status Close();

 private:
  // ffmpeg's stderr goes to log_fd_, an unlinked temporary file (nothing to clean up).
  std::string ReadLog() const;
  int Wait();  // waits for ffmpeg; its wait status
  std::string path_;
  std::unique_ptr<AtomicFile> out_;  // the temporary file ffmpeg writes (fd 3 of ffmpeg)
  int log_fd_ = -1;
  pid_t pid_ = -1;
  std::FILE* pipe_ = nullptr;
  int width_ = 0, height_ = 0;
};

}  // namespace guidesim
