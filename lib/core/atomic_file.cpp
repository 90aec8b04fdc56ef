#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace guidesim {
namespace {
std::atomic<unsigned> g_counter{0};
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

std::string AtomicFile::Open() {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) return "cannot write '" + path_ + "': " + std::strerror(errno);
  return {};
}

std::string AtomicFile::Commit() {
  if (!file_) return "cannot write '" + path_ + "': file is not open";
  std::string error;
  if (std::ferror(file_) || std::fflush(file_) != 0) error = std::strerror(errno);
  if (std::fclose(file_) != 0 && error.empty()) error = std::strerror(errno);
  file_ = nullptr;
  if (error.empty() && std::rename(tmp_.c_str(), path_.c_str()) != 0) error = std::strerror(errno);
  if (!error.empty()) {
    std::remove(tmp_.c_str());
    return "cannot write '" + path_ + "': " + error;
  }
  return {};
}

std::string WriteFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFile out(path);
  if (std::string e = out.Open(); !e.empty()) return e;
  if (std::fwrite(bytes.data(), 1, bytes.size(), out.file()) != bytes.size()) {
    return "cannot write '" + path + "': " + std::strerror(errno);
  }
  return out.Commit();
}

}  // namespace guidesim
