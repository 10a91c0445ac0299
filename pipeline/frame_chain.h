#pragma once
// The per-frame detection chain in stage-sized steps, shared by the sequential evaluation
// runner and the daemon's pipeline stages (app/daemon.cpp), so both run the same code:
//
//   decode -> prepare (meta, sky mask, flare, previous frame) -> morph | diff -> fuse -> track
//
// One FrameSet is one instant of every camera (frames with the same frame_index).
//
// Threading contract (what the daemon's stages rely on):
//   - decode() may run concurrently on different frame sets (it touches only the set and a
//     per-call reader).
//   - prepare() keeps per-camera state (flare verification, horizon cache, previous frame):
//     call it in frame order, one set at a time.
//   - detect_morph() and detect_diff() may run concurrently with each other on the same set
//     (they write disjoint fields) and each must be called in frame order, one set at a time
//     (each keeps per-camera scratch buffers).
//   - fuse() may run concurrently on different frame sets (it reads the chain's cameras and
//     writes only the set).
//   - track() in frame order, one set at a time.

#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/detection.h"
#include "core/meta_feed.h"
#include "core/status.h"
#include "flare/flare_result.h"
#include "pipeline/sequential_runner.h"
#include "sequence/sequence_loader.h"
#include "terrain/horizon.h"
#include "tracking/track_report.h"
#include "tracking/tracker_input.h"

namespace aotrack::pipeline {

// Per camera, per frame set.
struct CameraFrame {
  bool present = false;  // the camera has a frame with this index
  std::size_t row = 0;   // row of the camera's frame table
  cv::Mat image;         // CV_8UC1 after decode
  cv::Mat sky;           // 255 = sky (search region); empty without meta
  cv::Mat flare_mask;    // 255 = flare; empty with the lens flare filter off
  std::shared_ptr<const flare::FlareResult> flare;
  // The previous frame of this camera (for differencing), attached by prepare().
  cv::Mat prev_image, prev_flare;
  std::optional<Eigen::Matrix3d> prev_R_BN;
  std::int64_t prev_index = -1;
  std::vector<core::Detection> morph, diff;
  // The rotation since prev_index that the differencing detector's registration measured from
  // the images (the tracker's attitude aiding); empty when it did not align the images.
  std::optional<tracking::ImageRotation> image_rotation;
};

struct FrameSet {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  core::FrameMeta meta;  // set by prepare() from the meta feed
  std::vector<CameraFrame> cameras;
  // Set by fuse(): every present camera's model, detections of both detectors, flare line and
  // mask and image rotation, and their per-camera objects (tracking/fusion.h); track() consumes
  // them.
  std::vector<tracking::CameraDetections> tracker_cameras;
  std::optional<std::vector<tracking::CameraObject>> objects;
  tracking::TrackerOutput output;  // set by track()
};

class FrameChain {
 public:
  // seq: the loaded sequence (its directory, cameras and frame tables); it must outlive the
  // chain. Fails with the reason on an invalid configuration or unreadable DTM.
  static core::Result<std::unique_ptr<FrameChain>> create(const sequence::LoadedSequence& seq,
                                                          const PipelineOptions& options);
  // A live source: the cameras come from seq.description (seq.dir resolves its DTM path); there
  // are no frame tables, size() is 0 and sets come from make_live_set().
  static core::Result<std::unique_ptr<FrameChain>> create_live(const sequence::LoadedSequence& seq,
                                                               const PipelineOptions& options);
  ~FrameChain();

  // Frame sets in order of the first camera's frame table.
  std::size_t size() const;
  FrameSet make_set(std::size_t row) const;  // recorded chains only
  // A set of live frames: images[c] is camera c's frame (CV_8UC1, already decoded; empty = no
  // frame from that camera at this instant). decode() then only checks it.
  FrameSet make_live_set(std::int64_t frame_index, core::UtcNs utc_ns,
                         std::vector<cv::Mat> images) const;

  core::Status decode(FrameSet& set) const;
  // meta: the pose at the set's time (the caller owns the meta feed: a file's, or a live one).
  core::Status prepare(FrameSet& set, const core::FrameMeta& meta);
  core::Status detect_morph(FrameSet& set);
  core::Status detect_diff(FrameSet& set);
  // The fusion stage: both detectors' detections of each camera merged into objects with
  // camera rays and covariances. track() runs it when it has not run.
  core::Status fuse(FrameSet& set);
  core::Result<tracking::TrackerOutput> track(FrameSet& set);
  // decode, prepare, detect_morph and detect_diff one after another on the calling thread (the
  // evaluation's sequential runs); the first failure is returned.
  core::Status run_detection(FrameSet& set, const core::FrameMeta& meta);

  // Runs the flare stage and both detectors once per camera on a synthetic frame (sensor-like
  // noise on a sky gradient, all sky, no motion) so that buffer allocation, TBB's worker start-up
  // and OpenCV's lazy initialisation are paid before the first real frame rather than making
  // the first frames miss their deadlines. Results are discarded; no temporal state (flare
  // verification, previous frames, tracker) and no statistics are touched. The real-time
  // daemon calls it before it reports ready.
  core::Status warm_up();

  // Where prepare() takes the horizon for the frame's position from. By default a
  // terrain::HorizonCache recomputed in place when stale (deterministic: the evaluation); the
  // daemon installs one that recomputes off the frame path (pipeline/horizon_refresher.h). Set it
  // before the first prepare().
  using HorizonSource =
      std::function<std::shared_ptr<const terrain::HorizonProfile>(const core::Geodetic&)>;
  void set_horizon_source(HorizonSource source);
  std::shared_ptr<const terrain::Dtm> dtm() const;  // null without one (or an unreadable one)
  // The horizon options the chain uses (the sequence's flat ground height in them), for a
  // HorizonSource computing the same horizon.
  const terrain::HorizonOptions& horizon_options() const;

  // Tunables (the daemon's SIGHUP reload), safe to call while steps run; they take effect from
  // the next prepare() / detect_diff(). The tracker's flare-motion filter keeps the setting the
  // chain was created with.
  void set_lens_flare_filter(bool on);
  void set_differencing(bool on);

  const PipelineRunStats& stats() const;  // counts; valid when no step is running
  const std::string& terrain_description() const;

 private:
  struct Impl;
  explicit FrameChain(std::unique_ptr<Impl> impl);
  static core::Result<std::unique_ptr<FrameChain>> create_chain(const sequence::LoadedSequence& seq,
                                                                const PipelineOptions& options,
                                                                bool live);
  std::unique_ptr<Impl> impl_;
};

}  // namespace aotrack::pipeline
