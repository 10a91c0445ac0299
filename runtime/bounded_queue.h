#pragma once
// A bounded lock-free MPMC queue with an exact capacity, built on the packaged atomic_queue
// (libatomic-queue-dev). atomic_queue rounds its ring up to a large power of two; a reservation
// counter in front of it makes the bound exact, so a full queue is full at `capacity` items.

#include <atomic_queue/atomic_queue.h>

#include <atomic>
#include <cstdint>

namespace aotrack::runtime {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(unsigned capacity) : capacity_(capacity), ring_(capacity) {}

  // Moves `item` in and returns true, or returns false (item untouched) when full.
  bool try_push(T& item) {
    std::int64_t n = size_.load(std::memory_order_relaxed);
    do {
      if (n >= static_cast<std::int64_t>(capacity_)) return false;
    } while (!size_.compare_exchange_weak(n, n + 1, std::memory_order_acq_rel));
    // A slot is reserved; the ring is larger than capacity_, so this cannot fail.
    while (!ring_.try_push(std::move(item))) {
    }
    return true;
  }

  bool try_pop(T& out) {
    if (!ring_.try_pop(out)) return false;
    size_.fetch_sub(1, std::memory_order_acq_rel);
    return true;
  }

  // Approximate under concurrency; exact when quiescent.
  std::int64_t size() const { return size_.load(std::memory_order_acquire); }
  bool empty() const { return size() == 0; }
  unsigned capacity() const { return capacity_; }

 private:
  unsigned capacity_;
  atomic_queue::AtomicQueueB2<T> ring_;
  std::atomic<std::int64_t> size_{0};
};

}  // namespace aotrack::runtime
