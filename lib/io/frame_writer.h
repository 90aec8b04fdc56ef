#pragma once
// Pipelined frame output: PNG encoding and writing run on worker threads while the caller
// simulates and renders the next frame. The queue is bounded (memory stays flat however many
// frames a shot has), and each frame's bytes do not depend on the thread that wrote it.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/image.h"
#include "core/status.h"

namespace guidesim {

class FrameWriter {
 public:
  // threads = 0 encodes and writes on the caller's thread, in Submit.
  explicit FrameWriter(int threads, int max_queued = 2);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues `image` for `path` (written atomically); blocks while the queue is full. Returns
  // false once any write has failed (Finish says why).
  bool Submit(std::string path, Image image);
  // Waits for every queued frame. Returns the first error (ok when every write succeeded).
  Status Finish();
  // The paths whole on disk (written and renamed) since the last call, in no set order:
  // what a manifest may list.
  std::vector<std::string> TakeWritten();
  // Time spent so far encoding PNGs and writing files, summed over the threads (unit: ns).
  std::int64_t encode_nanoseconds() const { return encode_ns_.load(); }
  std::int64_t write_nanoseconds() const { return write_ns_.load(); }

 private:
  struct Job {
    std::string path;
    Image image;
  };
  void Work();
  void Write(const Job& job);

  std::mutex mutex_;
  std::condition_variable has_job_, has_room_, idle_;
  std::deque<Job> queue_;
  std::vector<std::thread> workers_;
  int busy_ = 0;
  size_t max_queued_;
  bool stop_ = false;
  Status error_;  // the first write that failed
  std::vector<std::string> written_;
  std::atomic<std::int64_t> encode_ns_{0}, write_ns_{0};
};

}  // namespace guidesim
