#pragma once
// The daemon's meta feed, shared by the thread that pushes samples (the replay loop or the live
// UDP inputs) and the prepare stage that reads the pose at each frame's time. Thread-safe.

#include <mutex>

#include "core/meta_feed.h"

namespace aotrack::pipeline {

class SharedMetaFeed {
 public:
  explicit SharedMetaFeed(core::MetaFeedOptions o) : feed_(o) {}
  void push_nav(const core::NavSample& s) {
    std::lock_guard<std::mutex> l(m_);
    feed_.push_nav(s);
  }
  void push_attitude(const core::AttitudeSample& s) {
    std::lock_guard<std::mutex> l(m_);
    feed_.push_attitude(s);
  }
  core::FrameMeta at(core::UtcNs t) const {
    std::lock_guard<std::mutex> l(m_);
    return feed_.at(t);
  }
  // A live feed's memory bound: forget what is older than t (keeps the last sample before t).
  void drop_before(core::UtcNs t) {
    std::lock_guard<std::mutex> l(m_);
    feed_.drop_before(t);
  }

 private:
  mutable std::mutex m_;
  core::MetaFeed feed_;
};

}  // namespace aotrack::pipeline
