#pragma once
// The daemon's terrain horizon, computed off the frame path. The flare stage asks for the horizon
// at each frame's position; recomputing it from the DTM (tens of milliseconds at 8 MP rates,
// every ~1.3 s at 60 m/s) inside the stage would make that frame miss its deadline. Here the
// stage always gets the newest profile at once, and a profile that has gone stale (the observer
// moved more than min(max_move_m, max_error_rad x its nearest horizon distance), the rule of
// terrain::HorizonCache) is recomputed by a low-priority thread of its own, meanwhile the stale
// one is served. Until the first DTM profile is ready the ellipsoid's horizon is served (cheap,
// computed in place): the same fallback as without a DTM.
//
// Threading: at() from any thread (the flare stage); one refresh thread per instance.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/geodesy.h"
#include "terrain/dtm.h"
#include "terrain/horizon.h"

namespace aotrack::pipeline {

class HorizonRefresher {
 public:
  HorizonRefresher(std::shared_ptr<const terrain::Dtm> dtm, terrain::HorizonOptions options,
                   terrain::HorizonCache::Reuse reuse = {});
  ~HorizonRefresher();
  HorizonRefresher(const HorizonRefresher&) = delete;
  HorizonRefresher& operator=(const HorizonRefresher&) = delete;

  // The newest profile for `observer`; nullptr only for an invalid position.
  std::shared_ptr<const terrain::HorizonProfile> at(const core::Geodetic& observer);

  std::uint64_t recomputations() const { return recomputations_; }
  std::uint64_t stale_served() const { return stale_served_; }  // at() calls answered while stale
  std::uint64_t failures() const { return failures_; }

 private:
  void loop();

  std::shared_ptr<const terrain::Dtm> dtm_;
  terrain::HorizonOptions options_;
  terrain::HorizonCache::Reuse reuse_;

  std::mutex m_;
  std::condition_variable cv_;
  std::shared_ptr<const terrain::HorizonProfile> current_;  // guarded by m_
  std::optional<core::Geodetic> request_;                   // guarded by m_
  bool busy_ = false;                                       // guarded by m_
  bool stop_ = false;                                       // guarded by m_
  std::atomic<std::uint64_t> recomputations_{0}, stale_served_{0}, failures_{0};
  std::thread thread_;
};

}  // namespace aotrack::pipeline
