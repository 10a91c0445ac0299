#include "pipeline/frame_chain.h"

#include <oneapi/tbb/enumerable_thread_specific.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>

#include "core/angles.h"
#include "core/csv.h"
#include "detectors/differencing_detector.h"
#include "detectors/horizon_estimate.h"
#include "detectors/infinite_homography.h"
#include "detectors/morphological_detector.h"
#include "detectors/target_extent.h"
#include "flare/flare_detector.h"
#include "flare/sun_for_frame.h"
#include "pipeline/dtm_terrain_query.h"
#include "sequence/frame_reader.h"
#include "terrain/horizon.h"
#include "terrain/sky_mask.h"
#include "tracking/fusion.h"
#include "tracking/tracker.h"

namespace aotrack::pipeline {
namespace {

using SteadyClock = std::chrono::steady_clock;

// Everything one camera keeps from frame to frame.
struct Lane {
  const core::CameraSpec* spec = nullptr;
  const std::vector<core::FrameTimestamp>* table = nullptr;
  core::CameraModel model;
  std::map<std::int64_t, std::size_t> row_of_index;
  std::optional<terrain::SkyMasker> masker;
  std::optional<flare::FlareDetector> flare;
  std::unique_ptr<flare::FlareVerifier> verifier;
  detectors::MorphologicalState morph_state;
  detectors::DifferencingState diff_state;
  cv::Mat sky_raw;
  // The previous frame, handed to the next set by prepare().
  cv::Mat prev_image, prev_flare;
  std::optional<Eigen::Matrix3d> prev_R_BN;
  std::int64_t prev_index = -1;
  // Without an attitude: the last rotation the images measured (previous -> current camera
  // axes) and the frame it ended at, the next registration's prior (a constant rate).
  std::optional<Eigen::Matrix3d> last_image_rotation;
  std::int64_t last_image_rotation_index = -1;
};

}  // namespace

struct FrameChain::Impl {
  const sequence::LoadedSequence* seq = nullptr;
  PipelineOptions opt;
  tracking::TrackingConfig tcfg;
  std::shared_ptr<const terrain::Dtm> dtm;
  terrain::HorizonOptions horizon_options;
  std::optional<terrain::HorizonCache> horizon;
  FrameChain::HorizonSource horizon_source;  // replaces `horizon` when set
  std::shared_ptr<tracking::TerrainQuery> terrain_query;
  std::optional<detectors::MorphologicalDetector> morph;
  std::optional<detectors::DifferencingDetector> diff;
  std::optional<tracking::Tracker> tracker;
  std::vector<Lane> lanes;
  // Tunables switched at run time (SIGHUP); read by prepare() and detect_diff().
  std::atomic<bool> lens_flare_filter{true};
  std::atomic<bool> differencing{true};
  PipelineRunStats st;
  runtime::StageTimes times;  // recorded from concurrent steps
  // Frame readers are not thread-safe: one set per thread, opened on first use.
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<sequence::FrameReader>>> readers;

  void add_time(const char* stage, SteadyClock::time_point t0) { times.record_since(stage, t0); }
};

FrameChain::FrameChain(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FrameChain::~FrameChain() = default;

core::Result<std::unique_ptr<FrameChain>> FrameChain::create(const sequence::LoadedSequence& seq,
                                                             const PipelineOptions& opt) {
  return create_chain(seq, opt, false);
}

core::Result<std::unique_ptr<FrameChain>> FrameChain::create_live(
    const sequence::LoadedSequence& seq, const PipelineOptions& opt) {
  return create_chain(seq, opt, true);
}

core::Result<std::unique_ptr<FrameChain>> FrameChain::create_chain(
    const sequence::LoadedSequence& seq, const PipelineOptions& opt, bool live) {
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.seq = &seq;
  m.opt = opt;
  m.lens_flare_filter = opt.lens_flare_filter;
  m.differencing = opt.differencing;
  m.tcfg = opt.algorithms.tracking;
  m.tcfg.flare_filter.enabled = m.tcfg.flare_filter.enabled && opt.lens_flare_filter;
  if (auto e = m.tcfg.validate(); !e.empty())
    return core::Error{"tracking: " + core::join_messages(e)};
  if (auto e = opt.algorithms.detectors.morphological.validate(); !e.empty()) {
    return core::Error{"morphological detector: " + core::join_messages(e)};
  }
  if (auto e = opt.algorithms.detectors.differencing.validate(); !e.empty()) {
    return core::Error{"differencing detector: " + core::join_messages(e)};
  }
  const sequence::SequenceDescription& desc = seq.description;
  if (desc.cameras.empty()) return core::Error{seq.dir.string() + ": the sequence has no camera"};

  // Terrain: the sequence's DTM (heights corrected to the ellipsoid when the EGM96 grid is
  // there, as the simulator does), else the ellipsoid, raised by the sequence's flat ground
  // height when it gives one.
  const double ground_m = desc.flat_ground_height_m.value_or(0.0);
  const std::string surface =
      desc.flat_ground_height_m
          ? "flat ground " + core::format_csv_double(ground_m) + " m above the WGS84 ellipsoid"
          : std::string("WGS84 ellipsoid");
  if (opt.use_dtm && !desc.dtm.empty()) {
    std::string path = seq.resolve(desc.dtm).string();
    std::string where;
    if (!std::filesystem::exists(path) && desc.dtm.is_relative() &&
        std::filesystem::exists(desc.dtm)) {
      // sequence.yaml should hold it relative to the sequence directory; some writers put it
      // relative to where they ran. Say so rather than fail or silently use the ellipsoid.
      path = desc.dtm.string();
      where = " (resolved against the working directory, not the sequence directory)";
    }
    terrain::DtmOptions dopt;
    dopt.vertical = terrain::VerticalDatum::kEllipsoidEgm96;
    auto d = terrain::Dtm::open(path, dopt);
    if (!d) {
      dopt.vertical = terrain::VerticalDatum::kAsStored;
      d = terrain::Dtm::open(path, dopt);
    }
    if (d) {
      m.dtm = *d;
      m.st.terrain = "DTM " + path + where;
    } else if (opt.continue_without_unreadable_dtm) {
      m.st.terrain = surface + ": DTM " + path + " unreadable: " + d.error().message;
    } else {
      return core::Error{"DTM " + path + ": " + d.error().message};
    }
  } else {
    m.st.terrain = surface + " (no DTM)";
  }
  // The flat ground's height is also the horizon's floor beyond a DTM.
  m.horizon_options.surface_height_m = ground_m;
  m.horizon.emplace(m.dtm, m.horizon_options);
  m.terrain_query = m.dtm ? std::make_shared<DtmTerrainQuery>(m.dtm, terrain::RayOptions{})
                          : std::make_shared<DtmTerrainQuery>(ground_m, terrain::RayOptions{});

  auto flare_det = flare::FlareDetector::create(opt.algorithms.flare);
  if (!flare_det) return core::Error{"flare: " + flare_det.error().message};
  m.morph.emplace(opt.algorithms.detectors.morphological);
  m.diff.emplace(opt.algorithms.detectors.differencing);
  m.tracker.emplace(m.tcfg, m.terrain_query);

  m.lanes.resize(desc.cameras.size());
  for (std::size_t c = 0; c < desc.cameras.size(); ++c) {
    Lane& lane = m.lanes[c];
    lane.spec = &desc.cameras[c];
    lane.model = lane.spec->model();
    if (!live) {
      const auto ts = seq.timestamps.find(lane.spec->id);
      if (ts == seq.timestamps.end()) {
        return core::Error{seq.dir.string() + ": camera '" + lane.spec->id +
                           "' has no frame table"};
      }
      lane.table = &ts->second;
      for (std::size_t r = 0; r < ts->second.size(); ++r) {
        lane.row_of_index[ts->second[r].frame_index] = r;
      }
      // Fail early on an unreadable frame folder or video.
      auto probe =
          sequence::FrameReader::open(seq.dir, *lane.spec, ts->second, sequence::FrameDepth::k8);
      if (!probe) return probe.error();
    }
    auto masker = terrain::SkyMasker::create(lane.model);
    if (!masker) {
      return core::Error{"sky mask, camera " + lane.spec->id + ": " + masker.error().message};
    }
    lane.masker = std::move(*masker);
    lane.flare = *flare_det;
    lane.verifier =
        std::make_unique<flare::FlareVerifier>(opt.algorithms.flare, lane.model.intrinsics().width);
  }
  m.st.cameras = static_cast<int>(m.lanes.size());
  return std::unique_ptr<FrameChain>(new FrameChain(std::move(impl)));
}

std::size_t FrameChain::size() const {
  if (impl_->lanes[0].table == nullptr) return 0;  // live
  std::size_t n = impl_->lanes[0].table->size();
  if (impl_->opt.max_frames)
    n = std::min<std::size_t>(n, static_cast<std::size_t>(*impl_->opt.max_frames));
  return n;
}

FrameSet FrameChain::make_set(std::size_t row) const {
  const core::FrameTimestamp& ft = impl_->lanes[0].table->at(row);
  FrameSet s;
  s.frame_index = ft.frame_index;
  s.utc_ns = ft.utc_ns;
  s.cameras.resize(impl_->lanes.size());
  for (std::size_t c = 0; c < impl_->lanes.size(); ++c) {
    const auto it = impl_->lanes[c].row_of_index.find(ft.frame_index);
    if (it == impl_->lanes[c].row_of_index.end()) continue;
    s.cameras[c].present = true;
    s.cameras[c].row = it->second;
  }
  return s;
}

FrameSet FrameChain::make_live_set(std::int64_t frame_index, core::UtcNs utc_ns,
                                   std::vector<cv::Mat> images) const {
  FrameSet s;
  s.frame_index = frame_index;
  s.utc_ns = utc_ns;
  s.cameras.resize(impl_->lanes.size());
  for (std::size_t c = 0; c < impl_->lanes.size() && c < images.size(); ++c) {
    if (images[c].empty()) continue;
    s.cameras[c].present = true;
    s.cameras[c].image = std::move(images[c]);
  }
  return s;
}

core::Status FrameChain::decode(FrameSet& set) const {
  Impl& m = *impl_;
  const auto t0 = SteadyClock::now();
  auto& readers = m.readers.local();
  if (readers.empty()) readers.resize(m.lanes.size());
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    CameraFrame& cf = set.cameras[c];
    if (!cf.present) continue;
    if (m.lanes[c].table == nullptr) {  // live: the source decoded it
      if (cf.image.type() != CV_8UC1) {
        return core::Error{"camera " + m.lanes[c].spec->id + ": live frame is not 8-bit mono"};
      }
      continue;
    }
    if (!readers[c]) {
      auto r = sequence::FrameReader::open(m.seq->dir, *m.lanes[c].spec, *m.lanes[c].table,
                                           sequence::FrameDepth::k8);
      if (!r) return r.error();
      readers[c] = std::move(*r);
    }
    auto img = readers[c]->read(cf.row);
    if (!img) return img.error();
    cf.image = std::move(*img);
  }
  m.add_time("read", t0);
  return core::ok_status();
}

core::Status FrameChain::prepare(FrameSet& set, const core::FrameMeta& meta) {
  Impl& m = *impl_;
  set.meta = meta;
  if (!meta.valid()) ++m.st.frames_without_meta;
  const Eigen::Matrix3d R_BN = meta.q_BN.normalized().toRotationMatrix();
  const terrain::HorizonProfile* profile = nullptr;
  std::shared_ptr<const terrain::HorizonProfile> held;  // keeps a source's profile alive
  auto t0 = SteadyClock::now();
  if (meta.nav_valid && m.horizon_source) {
    held = m.horizon_source(meta.position);
    profile = held.get();
  } else if (meta.nav_valid) {
    auto p = m.horizon->at(meta.position);
    if (p) profile = *p;
  }
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    Lane& lane = m.lanes[c];
    CameraFrame& cf = set.cameras[c];
    if (!cf.present) continue;
    // Sky region (255 only: the margin band around the horizon is not searched).
    if (profile && meta.attitude_valid) {
      lane.masker->compute(*profile, R_BN, lane.sky_raw);
      cv::compare(lane.sky_raw, terrain::kMaskSky, cf.sky, cv::CMP_EQ);
    } else {
      // No pose to place the horizon: the image's own horizon keeps the ground out.
      detectors::estimate_sky_mask(cf.image, cf.sky);
      ++m.st.frames_image_sky;
    }
  }
  m.add_time("sky", t0);
  t0 = SteadyClock::now();
  const bool lff = m.lens_flare_filter.load(std::memory_order_relaxed);
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    Lane& lane = m.lanes[c];
    CameraFrame& cf = set.cameras[c];
    if (!cf.present) continue;
    if (lff) {
      std::optional<flare::SunInCamera> sun;
      if (meta.valid()) {
        const flare::SunObserver obs{core::rad2deg(meta.position.lat_rad),
                                     core::rad2deg(meta.position.lon_rad), meta.position.alt_m};
        sun = flare::sun_for_frame(set.utc_ns, obs, R_BN, lane.model);
      }
      auto fr = lane.flare->detect(cf.image, lane.model, sun, lane.verifier.get());
      if (!fr) return core::Error{"flare, camera " + lane.spec->id + ": " + fr.error().message};
      if (!fr->flares.empty()) ++m.st.frames_with_flares;
      flare::render_flare_mask(fr->mask, cf.flare_mask);
      cf.flare = std::make_shared<const flare::FlareResult>(std::move(*fr));
    }
    // Hand the previous frame to this set and remember this one for the next.
    cf.prev_image = lane.prev_image;
    cf.prev_flare = lane.prev_flare;
    cf.prev_R_BN = lane.prev_R_BN;
    cf.prev_index = lane.prev_index;
    lane.prev_image = cf.image;
    lane.prev_flare = cf.flare_mask;
    lane.prev_R_BN = meta.attitude_valid ? std::optional<Eigen::Matrix3d>(R_BN) : std::nullopt;
    lane.prev_index = set.frame_index;
  }
  if (lff) m.add_time("flare", t0);
  return core::ok_status();
}

core::Status FrameChain::warm_up() {
  Impl& m = *impl_;
  for (Lane& lane : m.lanes) {
    const int w = lane.model.intrinsics().width;
    const int h = lane.model.intrinsics().height;
    cv::Mat image(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y) image.row(y).setTo(cv::Scalar(150 - 60 * y / std::max(1, h)));
    cv::Mat noise(h, w, CV_8UC1);
    cv::RNG rng(0x5eed);  // fixed: the warm-up is deterministic
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    cv::add(image, noise, image);
    const cv::Mat sky(h, w, CV_8UC1, cv::Scalar(255));
    const cv::Mat no_flare = cv::Mat::zeros(h, w, CV_8UC1);
    if (lane.flare) {
      auto fr = lane.flare->detect(image, lane.model, std::nullopt, nullptr);
      if (!fr)
        return core::Error{"warm-up, flare, camera " + lane.spec->id + ": " + fr.error().message};
    }
    std::vector<core::Detection> out;
    auto mr = m.morph->detect(image, sky, no_flare, lane.model, lane.morph_state, out);
    if (!mr)
      return core::Error{"warm-up, morphological, camera " + lane.spec->id + ": " +
                         mr.error().message};
    const detectors::DiffFrame cur{image, no_flare, sky, -1};
    const detectors::DiffFrame prev{image, no_flare, cv::Mat(), -1};
    auto dr =
        m.diff->detect(cur, prev, lane.model, Eigen::Matrix3d::Identity(), lane.diff_state, out);
    if (!dr)
      return core::Error{"warm-up, differencing, camera " + lane.spec->id + ": " +
                         dr.error().message};
  }
  return core::ok_status();
}

core::Status FrameChain::detect_morph(FrameSet& set) {
  Impl& m = *impl_;
  const auto t0 = SteadyClock::now();
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    Lane& lane = m.lanes[c];
    CameraFrame& cf = set.cameras[c];
    if (!cf.present) continue;
    auto r =
        m.morph->detect(cf.image, cf.sky, cf.flare_mask, lane.model, lane.morph_state, cf.morph);
    if (!r) return core::Error{"morphological, camera " + lane.spec->id + ": " + r.error().message};
  }
  m.add_time("morph", t0);
  return core::ok_status();
}

core::Status FrameChain::run_detection(FrameSet& set, const core::FrameMeta& meta) {
  if (auto s = decode(set); !s) return s;
  if (auto s = prepare(set, meta); !s) return s;
  if (auto s = detect_morph(set); !s) return s;
  return detect_diff(set);
}

core::Status FrameChain::detect_diff(FrameSet& set) {
  Impl& m = *impl_;
  if (!m.differencing.load(std::memory_order_relaxed)) return core::ok_status();
  const auto t0 = SteadyClock::now();
  const bool attitude = set.meta.attitude_valid;
  const Eigen::Matrix3d R_BN = set.meta.q_BN.normalized().toRotationMatrix();
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    Lane& lane = m.lanes[c];
    CameraFrame& cf = set.cameras[c];
    if (!cf.present || cf.prev_image.empty()) continue;
    // The registration's prior: the attitude's rotation between the two frames; without an
    // attitude at both, the images' last measured rotation when it ended at the previous
    // frame (a constant rate), else none.
    Eigen::Matrix3d R_cp = Eigen::Matrix3d::Identity();
    if (attitude && cf.prev_R_BN) {
      R_cp = detectors::camera_rotation_between(lane.model.R_CB(), *cf.prev_R_BN, R_BN);
    } else if (attitude) {
      continue;  // the attitude just came back: start again from this frame
    } else if (lane.last_image_rotation && lane.last_image_rotation_index == cf.prev_index) {
      R_cp = *lane.last_image_rotation;
    }
    detectors::DiffFrame cur{cf.image, cf.flare_mask, cf.sky, set.frame_index};
    detectors::DiffFrame prev{cf.prev_image, cf.prev_flare, cv::Mat(), cf.prev_index};
    auto r = m.diff->detect(cur, prev, lane.model, R_cp, lane.diff_state, cf.diff);
    if (!r) return core::Error{"differencing, camera " + lane.spec->id + ": " + r.error().message};
    cf.image_rotation.reset();
    lane.last_image_rotation.reset();
    if (r->registration.aligned) {
      if (auto R = detectors::rotation_from_infinite_homography(lane.model, r->registration.H)) {
        cf.image_rotation =
            tracking::ImageRotation{cf.prev_index, *R, r->registration.rotation_cov};
        lane.last_image_rotation = *R;
        lane.last_image_rotation_index = set.frame_index;
      }
    }
  }
  m.add_time("diff", t0);
  return core::ok_status();
}

core::Status FrameChain::fuse(FrameSet& set) {
  Impl& m = *impl_;
  const auto t0 = SteadyClock::now();
  set.tracker_cameras.clear();
  for (std::size_t c = 0; c < m.lanes.size(); ++c) {
    const CameraFrame& cf = set.cameras[c];
    if (!cf.present) continue;
    tracking::CameraDetections cd;
    cd.camera_id = m.lanes[c].spec->id;
    cd.camera = m.lanes[c].model;
    cd.detections = cf.morph;
    cd.detections.insert(cd.detections.end(), cf.diff.begin(), cf.diff.end());
    detectors::measure_extents(cf.image, cd.detections);  // for the range from the size
    if (cf.flare) {
      cd.flare = std::make_shared<const core::FlareObservation>(cf.flare->observation());
    }
    cd.image_rotation = cf.image_rotation;
    set.tracker_cameras.push_back(std::move(cd));
  }
  set.objects = tracking::cluster_detections(set.tracker_cameras, m.tcfg.fusion, m.tcfg.noise);
  m.add_time("fuse", t0);
  return core::ok_status();
}

core::Result<tracking::TrackerOutput> FrameChain::track(FrameSet& set) {
  Impl& m = *impl_;
  if (!set.objects) {
    if (auto s = fuse(set); !s) return s.error();
  }
  const auto t0 = SteadyClock::now();
  for (const CameraFrame& cf : set.cameras) {
    if (!cf.present) continue;
    m.st.morph_detections += static_cast<std::int64_t>(cf.morph.size());
    m.st.diff_detections += static_cast<std::int64_t>(cf.diff.size());
  }
  tracking::TrackerInput in;
  in.frame_index = set.frame_index;
  in.utc_ns = set.utc_ns;
  in.meta = set.meta;
  in.cameras = std::move(set.tracker_cameras);  // consumed: not copied on the frame path
  in.objects = std::move(set.objects);
  auto r = m.tracker->process(in);
  if (!r) return r.error();
  m.st.measurements += r->stats.measurements;
  m.st.masked_measurements += r->stats.masked_measurements;
  if (r->stats.attitude_source == tracking::AttitudeSource::kImage) ++m.st.frames_image_attitude;
  if (r->stats.attitude_valid) {
    ++m.st.frames_attitude_valid;
    m.st.frames_attitude_aided += r->stats.attitude_aided;
    m.st.frames_attitude_gate_failed += r->stats.attitude_gate_failed;
    m.st.attitude_sigma_sum_deg += r->stats.attitude_sigma_deg;
  }
  m.st.track_lines += static_cast<std::int64_t>(r->tracks.size());
  ++m.st.frames;
  m.add_time("track", t0);
  set.output = *r;
  return r;
}

const PipelineRunStats& FrameChain::stats() const {
  impl_->st.stages = impl_->times.snapshot();
  return impl_->st;
}
const std::string& FrameChain::terrain_description() const { return impl_->st.terrain; }
void FrameChain::set_horizon_source(HorizonSource source) {
  impl_->horizon_source = std::move(source);
}
std::shared_ptr<const terrain::Dtm> FrameChain::dtm() const { return impl_->dtm; }
const terrain::HorizonOptions& FrameChain::horizon_options() const {
  return impl_->horizon_options;
}

void FrameChain::set_lens_flare_filter(bool on) { impl_->lens_flare_filter = on; }
void FrameChain::set_differencing(bool on) { impl_->differencing = on; }

}  // namespace aotrack::pipeline
