#pragma once
// A worker thread with a one-job mailbox, for work that must stay off the frame path (drawing
// and encoding previews): offer() never blocks on the work; a job offered while the previous
// one is still pending or running is refused (the caller counts it), never queued.
//
// The thread keeps the process's priority on purpose: the work uses OpenCV, whose TBB back-end
// may start TBB worker threads from it, and a thread inherits its creator's nice value, so a
// lowered encoder could leave the frame pipeline with lowered TBB workers. The mailbox bounds the
// work instead (one job at a time, the caller's rate).

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

namespace aotrack::app {

template <typename Job>
class LatestJobWorker {
 public:
  LatestJobWorker() = default;
  ~LatestJobWorker() { stop(); }
  LatestJobWorker(const LatestJobWorker&) = delete;
  LatestJobWorker& operator=(const LatestJobWorker&) = delete;

  void start(std::function<void(Job&)> work) {
    work_ = std::move(work);
    thread_ = std::thread([this] { loop(); });
  }
  bool running() const { return thread_.joinable(); }
  // True when the worker is idle and takes the job; false when it is busy (the job is dropped).
  bool offer(Job job) {
    std::lock_guard<std::mutex> l(m_);
    if (busy_ || job_ || stop_) return false;
    job_ = std::move(job);
    cv_.notify_one();
    return true;
  }
  // Finishes the job in hand (and a pending one), then joins the thread.
  void stop() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop() {
    for (;;) {
      Job j;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [&] { return stop_ || job_; });
        if (!job_) return;  // stopping, nothing pending
        j = std::move(*job_);
        job_.reset();
        busy_ = true;
      }
      work_(j);
      std::lock_guard<std::mutex> l(m_);
      busy_ = false;
    }
  }

  std::function<void(Job&)> work_;
  std::mutex m_;
  std::condition_variable cv_;
  std::optional<Job> job_;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace aotrack::app
