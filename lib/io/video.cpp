#include "io/video.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace guidesim {
namespace {

namespace fs = std::filesystem;

std::string Extension(const std::string& path) { return fs::path(path).extension().string(); }

// Single-quoted for the shell.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string Codec(const std::string& ext) {
  if (ext == ".mp4") {
    // yuv420p needs even sizes: pad by one pixel where needed.
    return "-vf " + Quote("pad=ceil(iw/2)*2:ceil(ih/2)*2") +
           " -c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p -movflags +faststart";
  }
  if (ext == ".webm") return "-c:v libvpx-vp9 -deadline realtime -cpu-used 8 -b:v 0 -crf 32";
  return "-filter_complex " + Quote("split[a][b];[a]palettegen[p];[b][p]paletteuse");  // .gif
}

std::string ReadLog(const std::string& log) {
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

bool VideoWriter::SupportedExtension(const std::string& path) {
  const std::string ext = Extension(path);
  return ext == ".mp4" || ext == ".webm" || ext == ".gif";
}

std::string VideoWriter::FindFfmpeg() {
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env ? env : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / "ffmpeg";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return {};
}

VideoWriter::~VideoWriter() {
  if (pipe_) {
    ::pclose(pipe_);
    std::remove(tmp_.c_str());
  }
  if (!log_.empty()) std::remove(log_.c_str());
}

std::string VideoWriter::Open(const std::string& path, int width, int height, double fps) {
  const std::string ffmpeg = FindFfmpeg();
  if (ffmpeg.empty()) {
    return "--video needs the ffmpeg program, and there is none on PATH (Debian package "
           "ffmpeg; scripts/install-deps.sh installs it)";
  }
  path_ = path;
  width_ = width;
  height_ = height;
  const fs::path p(path);
  const std::string tag = std::to_string(::getpid());
  tmp_ = (p.parent_path() / ("." + p.stem().string() + ".tmp." + tag + p.extension().string()))
             .string();
  log_ = (p.parent_path() / ("." + p.stem().string() + ".ffmpeg." + tag + ".log")).string();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string cmd = Quote(ffmpeg) + " -nostdin -hide_banner -loglevel error -y -f rawvideo " +
                          "-pix_fmt rgb24 -s " + std::to_string(width) + "x" +
                          std::to_string(height) + " -r " + rate + " -i - " +
                          Codec(p.extension().string()) + " " + Quote(tmp_) + " 2>" + Quote(log_);
  pipe_ = ::popen(cmd.c_str(), "w");
  if (!pipe_) return "cannot start ffmpeg: " + std::string(std::strerror(errno));
  return {};
}

std::string VideoWriter::Write(const Image& image) {
  if (!pipe_) return "video is not open";
  if (image.width != width_ || image.height != height_) return "video frame of the wrong size";
  if (std::fwrite(image.rgb.data(), 1, image.rgb.size(), pipe_) != image.rgb.size()) {
    return "ffmpeg stopped taking frames: " + ReadLog(log_);
  }
  return {};
}

std::string VideoWriter::Close() {
  if (!pipe_) return "video is not open";
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = ReadLog(log_);
    std::remove(tmp_.c_str());
    return "ffmpeg failed writing '" + path_ + "'" + (why.empty() ? "" : ": " + why);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string e = std::strerror(errno);
    std::remove(tmp_.c_str());
    return "cannot write '" + path_ + "': " + e;
  }
  return {};
}

}  // namespace guidesim
