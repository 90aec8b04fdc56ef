#include "io/frame_writer.h"

#include "io/png.h"

namespace guidesim {

FrameWriter::FrameWriter(int threads, int max_queued)
    : max_queued_(static_cast<size_t>(max_queued > 0 ? max_queued : 1)) {
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

FrameWriter::~FrameWriter() {
  Finish();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  has_job_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void FrameWriter::Write(const Job& job) {
  const std::string e = WritePng(job.path, job.image);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!e.empty()) {
    if (error_.empty()) error_ = e;
  } else {
    written_.push_back(job.path);
  }
}

bool FrameWriter::Submit(std::string path, Image image) {
  if (workers_.empty()) {
    Write({std::move(path), std::move(image)});
    std::lock_guard<std::mutex> lock(mutex_);
    return error_.empty();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  has_room_.wait(lock, [&] { return queue_.size() < max_queued_ || !error_.empty(); });
  if (!error_.empty()) return false;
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

std::string FrameWriter::Finish() {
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
