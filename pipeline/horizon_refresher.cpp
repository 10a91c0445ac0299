#include "pipeline/horizon_refresher.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace aotrack::pipeline {

HorizonRefresher::HorizonRefresher(std::shared_ptr<const terrain::Dtm> dtm,
                                   terrain::HorizonOptions options,
                                   terrain::HorizonCache::Reuse reuse)
    : dtm_(std::move(dtm)), options_(options), reuse_(reuse) {
  if (dtm_) thread_ = std::thread([this] { loop(); });
}

HorizonRefresher::~HorizonRefresher() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<const terrain::HorizonProfile> HorizonRefresher::at(
    const core::Geodetic& observer) {
  std::shared_ptr<const terrain::HorizonProfile> cur;
  {
    std::lock_guard<std::mutex> l(m_);
    cur = current_;
  }
  if (cur && !cur->from_ellipsoid && reuse_.covers(*cur, observer)) return cur;
  if (!dtm_ || !cur || cur->from_ellipsoid) {
    // The ellipsoid's horizon, exact for this position and cheap: without a DTM, and until the
    // first DTM profile is in.
    auto e = terrain::ellipsoid_horizon(observer, options_);
    if (!e) return cur;
    auto p = std::make_shared<const terrain::HorizonProfile>(std::move(*e));
    if (!dtm_) return p;
    std::lock_guard<std::mutex> l(m_);
    if (!current_ || current_->from_ellipsoid) {
      if (!busy_) request_ = observer;
      cv_.notify_one();
      return p;
    }
    return current_;  // the DTM profile arrived meanwhile
  }
  // A stale DTM profile: serve it and have the thread compute the new one.
  ++stale_served_;
  {
    std::lock_guard<std::mutex> l(m_);
    if (!busy_) request_ = observer;
  }
  cv_.notify_one();
  return cur;
}

void HorizonRefresher::loop() {
  // Below the pipeline's threads: a refresh may take a while, a frame may not.
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10);
  terrain::DtmSampler sampler(dtm_);
  for (;;) {
    core::Geodetic at;
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return stop_ || request_.has_value(); });
      if (stop_) return;
      at = *request_;
      request_.reset();
      busy_ = true;
    }
    auto p = terrain::compute_horizon(sampler, at, options_);
    std::lock_guard<std::mutex> l(m_);
    busy_ = false;
    if (p) {
      current_ = std::make_shared<const terrain::HorizonProfile>(std::move(*p));
      ++recomputations_;
    } else {
      ++failures_;
      spdlog::warn("horizon at lat {:.5f} lon {:.5f}: {}", core::rad2deg(at.lat_rad),
                   core::rad2deg(at.lon_rad), p.error().message);
    }
  }
}

}  // namespace aotrack::pipeline
