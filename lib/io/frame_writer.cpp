#include "io/frame_writer.h"

#include <chrono>

#include "core/atomic_file.h"
#include "io/png.h"

namespace guidesim {

FrameWriter::FrameWriter(int threads, int max_queued)
    : max_queued_(static_cast<size_t>(max_queued > 0 ? max_queued : 1)) {
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

FrameWriter::~FrameWriter() {
  (void)Finish();  // errors were for the caller of Finish
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  has_job_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void FrameWriter::Write(const Job& job) {
  // WritePng's two halves, timed apart (render --profile: encode, write).
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t0) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  };
  std::string bytes;
  const auto t0 = Clock::now();
  Status s = EncodePng(job.image, &bytes);
  encode_ns_ += since(t0);
  if (!s.ok()) {
    s = s.Prefixed("cannot write '" + job.path + "': ");
  } else {
    const auto t1 = Clock::now();
    s = WriteFileAtomically(job.path, bytes);
    write_ns_ += since(t1);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!s.ok()) {
    if (error_.ok()) error_ = std::move(s);
  } else {
    written_.push_back(job.path);
  }
}

bool FrameWriter::Submit(std::string path, Image image) {
  if (workers_.empty()) {
    Write({std::move(path), std::move(image)});
    std::lock_guard<std::mutex> lock(mutex_);
    return error_.ok();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  has_room_.wait(lock, [&] { return queue_.size() < max_queued_ || !error_.ok(); });
  if (!error_.ok()) return false;
  queue_.push_back({std::move(path), std::move(image)});
  lock.unlock();
  has_job_.notify_one();
  return true;
}

void FrameWriter::Work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      has_job_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    has_room_.notify_one();
    Write(job);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    idle_.notify_all();
    has_room_.notify_one();
  }
}

Status FrameWriter::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return queue_.empty() && busy_ == 0; });
  return error_;
}

std::vector<std::string> FrameWriter::TakeWritten() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  out.swap(written_);
  return out;
}

}  // namespace guidesim
