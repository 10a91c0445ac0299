#include "tracking/tracker.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/angles.h"
#include "core/geodesy.h"
#include "tracking/association.h"
#include "tracking/bearing.h"
#include "tracking/filter_geometry.h"
#include "tracking/flare_filter.h"
#include "tracking/fusion.h"
#include "tracking/ground_filter.h"
#include "tracking/measurement.h"
#include "tracking/measurement_noise.h"
#include "tracking/static_filter.h"
#include "tracking/terrain_query.h"

namespace aotrack::tracking {
namespace {

const TrackingConfig& validated(const TrackingConfig& config) {
  if (const auto errors = config.validate(); !errors.empty()) {
    throw std::invalid_argument("invalid tracking configuration: " + core::join_messages(errors));
  }
  return config;
}

double seconds(core::UtcNs dt) { return static_cast<double>(dt) * 1e-9; }

// The confirmation's consistency test (LifecycleConfig::confirm_max_mean_nis): the mean
// normalised innovation squared of the updates while tentative.
bool fits_one_target(const Track& t, const LifecycleConfig& life) {
  return life.confirm_max_mean_nis <= 0.0 || t.tentative_updates == 0 ||
         t.tentative_nis_sum <= life.confirm_max_mean_nis * t.tentative_updates;
}

// The image-only confirmation's signal test (ImageAttitudeConfig::confirm_min_*).
bool strong_signal(const Track& t, const ImageAttitudeConfig& c) {
  if (c.confirm_min_score <= 0.0 && c.confirm_min_contrast_dn <= 0.0) return true;
  return (c.confirm_min_score > 0.0 && t.score >= c.confirm_min_score) ||
         (c.confirm_min_contrast_dn > 0.0 && t.contrast >= c.confirm_min_contrast_dn);
}

// Rank for the duplicate rule: the larger one is kept.
int keep_rank(const Track& t) {
  if (t.rejected()) return 0;
  return t.ever_confirmed ? 2 : 1;
}

}  // namespace

Tracker::Tracker(const TrackingConfig& config, std::shared_ptr<TerrainQuery> terrain)
    : config_(validated(config)),
      terrain_(std::move(terrain)),
      aiding_(config_.attitude_aiding, attitude_covariance(config_.noise)),
      image_attitude_(config_.image_attitude) {}

int Tracker::camera_slot(const std::string& id, const core::CameraModel& model) {
  for (std::size_t i = 0; i < camera_ids_.size(); ++i) {
    if (camera_ids_[i] == id) {
      camera_models_[i] = model;
      return static_cast<int>(i);
    }
  }
  camera_ids_.push_back(id);
  camera_models_.push_back(model);
  return static_cast<int>(camera_ids_.size() - 1);
}

// What one frame's steps share.
struct Tracker::FrameWork {
  FrameWork(const TrackerInput& f, TrackerFrameStats& s) : frame(f), stats(s) {}
  const TrackerInput& frame;
  TrackerFrameStats& stats;
  std::vector<int> slots;         // registry slot of each of the frame's cameras
  std::vector<int> frame_camera;  // frame camera of each registry slot (-1: not in this frame)
  Eigen::Matrix3d R_BN = Eigen::Matrix3d::Identity();
  AttitudeSource source = AttitudeSource::kNone;
  bool has_attitude() const { return source != AttitudeSource::kNone; }
  std::vector<Measurement> meas;
  std::vector<char> masked, masked_centre;  // measurement in the flare mask (box, centre)
  std::vector<char> gated_by_any;           // some track's gate holds the measurement
  AssociationResult assignment;
  Eigen::Vector3d ownship_ecef{0, 0, 0};
  std::vector<Track> restarted;  // ended by a change of the attitude's frame of reference
};

core::Result<TrackerOutput> Tracker::process(const TrackerInput& frame) {
  if (started_ && frame.utc_ns <= last_utc_) {
    return core::Error{"tracker: frame " + std::to_string(frame.frame_index) + " at utc_ns " +
                       std::to_string(frame.utc_ns) + " is not after the previous frame (" +
                       std::to_string(last_utc_) + ")"};
  }
  TrackerOutput out;
  out.frame_index = frame.frame_index;
  out.utc_ns = frame.utc_ns;
  FrameWork w(frame, out.stats);

  predict(started_ ? seconds(frame.utc_ns - last_utc_) : 0.0);
  fuse(w);
  associate(w);
  update(w);
  spawn(w);
  advance_lifecycle(frame.utc_ns, w.source == AttitudeSource::kImage);
  delete_duplicates();
  const bool true_attitude =
      w.source == AttitudeSource::kImu || w.source == AttitudeSource::kImuImage;
  for (Track& t : tracks_) {
    if (t.status != TrackStatus::kDeleted && t.associated_this_frame && !t.rejected()) {
      run_filters(t, frame.frame_index, true_attitude);
    }
  }

  for (const Track& t : w.restarted) {
    out.tracks.push_back(report(t, frame, std::nullopt, w.source));
    ++out.stats.deleted_tracks;
  }
  for (const Track& t : tracks_) {
    out.tracks.push_back(
        report(t, frame, w.has_attitude() ? std::optional<Eigen::Matrix3d>(w.R_BN) : std::nullopt,
               w.source));
    if (t.status == TrackStatus::kDeleted) ++out.stats.deleted_tracks;
  }
  std::erase_if(tracks_, [](const Track& t) { return t.status == TrackStatus::kDeleted; });
  started_ = true;
  last_utc_ = frame.utc_ns;
  return out;
}

void Tracker::predict(double dt) {
  const double accel = core::deg2rad(config_.noise.accel_sigma_dps2);
  const double q = accel * accel;  // density over 1 s
  for (Track& t : tracks_) {
    t.filter.predict(dt, q);
    ++t.age_frames;
    t.hit_bits <<= 1;
    t.hit_this_frame = false;
    t.associated_this_frame = false;
  }
}

void Tracker::fuse(FrameWork& w) {
  const TrackerInput& frame = w.frame;
  TrackerFrameStats& st = w.stats;
  for (const CameraDetections& c : frame.cameras) {
    w.slots.push_back(camera_slot(c.camera_id, c.camera));
    st.detections += static_cast<int>(c.detections.size());
  }
  w.frame_camera.assign(camera_ids_.size(), -1);
  for (std::size_t c = 0; c < w.slots.size(); ++c) {
    w.frame_camera[static_cast<std::size_t>(w.slots[c])] = static_cast<int>(c);
  }
  st.attitude_valid = frame.meta.attitude_valid;
  if (frame.meta.attitude_valid) {
    const AidedAttitude att = aiding_.update(
        frame.frame_index, frame.meta.q_BN.normalized().toRotationMatrix(), frame.cameras);
    w.R_BN = att.R_BN;
    st.attitude_aided = att.aided;
    st.attitude_gate_failed = att.gate_failed;
    st.attitude_sigma_deg = core::rad2deg(std::sqrt(std::max(att.cov.diagonal().maxCoeff(), 0.0)));
    w.source = att.aided ? AttitudeSource::kImuImage : AttitudeSource::kImu;
    image_attitude_.reset();
    w.meas = measurements(frame, w.R_BN, att.cov);
  } else if (config_.image_attitude.enabled) {
    aiding_.reset();
    const ImageAttitudeEstimate att = image_attitude_.update(frame.frame_index, frame.cameras);
    w.R_BN = att.R_BS;
    w.source = AttitudeSource::kImage;
    st.attitude_sigma_deg = core::rad2deg(std::sqrt(std::max(att.cov.diagonal().maxCoeff(), 0.0)));
    w.meas = measurements(frame, w.R_BN, att.cov);
  } else {
    aiding_.reset();
  }
  st.attitude_source = w.source;
  if (w.has_attitude()) {
    const bool image_only = w.source == AttitudeSource::kImage;
    if (last_image_only_ && *last_image_only_ != image_only) {
      // The bearings of the tracks are in the other frame of reference: they end here (and are
      // reported deleted in this frame).
      for (Track& t : tracks_) {
        t.status = TrackStatus::kDeleted;
        w.restarted.push_back(std::move(t));
      }
      tracks_.clear();
    }
    last_image_only_ = image_only;
  }
  st.measurements = static_cast<int>(w.meas.size());
  const bool lff = config_.flare_filter.enabled;
  w.masked.assign(w.meas.size(), 0);
  w.masked_centre.assign(w.meas.size(), 0);
  for (std::size_t j = 0; j < w.meas.size(); ++j) {
    w.masked[j] = lff && w.meas[j].in_flare_mask();
    w.masked_centre[j] = lff && w.meas[j].centre_in_flare_mask();
    st.masked_measurements += w.masked[j];
  }
  w.ownship_ecef = core::ecef_from_geodetic(frame.meta.position);
}

std::vector<Measurement> Tracker::measurements(const TrackerInput& frame,
                                               const Eigen::Matrix3d& R_BN,
                                               const Eigen::Matrix3d& attitude_cov) const {
  return frame.objects
             ? measurements_from_objects(*frame.objects, frame.cameras, R_BN, config_.fusion,
                                         attitude_cov)
             : fuse_detections(frame.cameras, R_BN, config_.fusion, config_.noise, attitude_cov);
}

GateEntry Tracker::gate(const Track& t, const Measurement& m,
                        const std::optional<ArtifactPrediction>& art) const {
  GateEntry g;
  if (art) {
    // Gate in the image against the artifact's own motion model.
    const double art_gate = config_.gating.artifact_gate_px;
    for (const MeasurementView& v : m.views) {
      if (v.camera != art->frame_camera) continue;
      const double dist = (v.pixel - art->pixel).norm();
      if (dist <= art_gate) {
        g.feasible = true;
        g.mahalanobis2 = config_.gating.gate_chi2 * (dist / art_gate) * (dist / art_gate);
      }
    }
    return g;
  }
  const Innovation in = t.filter.innovation(m.ray_ned, m.cov_ned);
  g.mahalanobis2 = in.mahalanobis2;
  g.feasible = in.mahalanobis2 <= config_.gating.gate_chi2 &&
               in.residual.norm() <= core::deg2rad(config_.gating.max_residual_deg);
  if (m.polarity != t.polarity) g.mahalanobis2 += config_.gating.polarity_change_cost;
  return g;
}

void Tracker::associate(FrameWork& w) {
  const int nt = static_cast<int>(tracks_.size());
  const int nm = static_cast<int>(w.meas.size());
  std::vector<GateEntry> gates(static_cast<std::size_t>(nt * nm));
  w.gated_by_any.assign(w.meas.size(), 0);
  for (int i = 0; i < nt; ++i) {
    const Track& t = tracks_[static_cast<std::size_t>(i)];
    const std::optional<ArtifactPrediction> art =
        w.has_attitude() ? predict_artifact(t, w.frame, w.frame_camera, w.R_BN) : std::nullopt;
    for (int j = 0; j < nm; ++j) {
      GateEntry& g = gates[static_cast<std::size_t>(i * nm + j)];
      g = gate(t, w.meas[static_cast<std::size_t>(j)], art);
      if (g.feasible) w.gated_by_any[static_cast<std::size_t>(j)] = 1;
    }
  }
  w.assignment = global_nearest_neighbour(gates, nt, nm, config_.gating.gate_chi2);
}

HitRecord Tracker::make_record(const FrameWork& w, const Measurement& m, bool masked,
                               bool masked_centre) const {
  const TrackerInput& frame = w.frame;
  HitRecord r;
  r.frame_index = frame.frame_index;
  r.utc_ns = frame.utc_ns;
  const MeasurementView& v = m.primary();
  const CameraDetections& cam = frame.cameras[static_cast<std::size_t>(v.camera)];
  r.camera_slot = w.slots[static_cast<std::size_t>(v.camera)];
  r.pixel = v.pixel;
  r.ray_ned = m.ray_ned;
  r.R_CN = cam.camera.R_CB() * w.R_BN;
  r.masked = masked;
  r.masked_centre = masked_centre;
  // The ground test needs the ray in true NED: not with the images' stabilised frame.
  r.nav_valid = frame.meta.nav_valid && w.source != AttitudeSource::kImage;
  r.ownship = frame.meta.position;
  r.ownship_ecef = w.ownship_ecef;
  if (cam.flare) {
    const FlareLineGeometry g = flare_line_geometry(*cam.flare, cam.camera);
    r.has_flare = true;
    r.flare_c = g.c;
    r.flare_s = g.s;
    r.flare_alpha_rad = g.alpha_rad;
  }
  return r;
}

void Tracker::remember(Track& t, HitRecord r) const {
  t.history.push_back(std::move(r));
  while (static_cast<int>(t.history.size()) > config_.history_hits) t.history.pop_front();
}

void Tracker::take_attributes(Track& t, const Measurement& m, int slot) {
  t.last_camera_slot = slot;
  t.last_pixel = m.primary().pixel;
  t.score = t.hits <= 1 ? m.score : 0.7 * t.score + 0.3 * m.score;
  t.size_px = m.size_px;
  t.contrast = m.contrast;
  (m.polarity == core::Polarity::kDark ? t.dark_hits : t.bright_hits) += 1;
  t.polarity = t.dark_hits >= t.bright_hits ? core::Polarity::kDark : core::Polarity::kBright;
  t.detectors |= m.detectors;
}

void Tracker::add_size_sample(Track& t, const Measurement& m, int slot, core::UtcNs utc) const {
  const double f = camera_models_[static_cast<std::size_t>(slot)].intrinsics().fx;
  if (!(f > 0) || !(m.extent_px > 0)) return;  // not measured: no sample rather than a mixed one
  t.sizes.push_back({utc, m.extent_px / f, config_.range.size_noise_px / f});
  prune_size_samples(t.sizes, config_.range);
}

void Tracker::update(FrameWork& w) {
  const int nt = static_cast<int>(tracks_.size());
  for (int i = 0; i < nt; ++i) {
    Track& t = tracks_[static_cast<std::size_t>(i)];
    const int j = w.assignment.measurement_of_track[static_cast<std::size_t>(i)];
    if (j < 0) {
      ++t.consecutive_misses;
      continue;
    }
    const auto jj = static_cast<std::size_t>(j);
    const Measurement& m = w.meas[jj];
    ++w.stats.associated;
    t.associated_this_frame = true;
    HitRecord rec = make_record(w, m, w.masked[jj] != 0, w.masked_centre[jj] != 0);
    if (rec.masked) {
      ++t.masked;
      ++t.consecutive_misses;
    } else {
      if (t.artifact.kind != RejectReason::kNone) {
        // The artifact's model gates it; the bearing filter only reports the last measurement.
        t.filter = BearingFilter(m.ray_ned, m.cov_ned,
                                 core::deg2rad(config_.noise.initial_rate_sigma_dps));
      } else {
        t.last_mahalanobis2 = t.filter.update(m.ray_ned, m.cov_ned).mahalanobis2;
        if (t.status == TrackStatus::kTentative) {
          t.tentative_nis_sum += t.last_mahalanobis2;
          ++t.tentative_updates;
        }
      }
      ++t.hits;
      t.hit_bits |= 1u;
      t.hit_this_frame = true;
      t.consecutive_misses = 0;
      t.last_hit_utc = w.frame.utc_ns;
      take_attributes(t, m, rec.camera_slot);
      add_size_sample(t, m, rec.camera_slot, w.frame.utc_ns);
    }
    remember(t, std::move(rec));
  }
}

void Tracker::spawn(FrameWork& w) {
  for (std::size_t j = 0; j < w.meas.size(); ++j) {
    if (w.assignment.track_of_measurement[j] >= 0) continue;
    if (w.masked[j] || w.gated_by_any[j]) continue;
    const Measurement& m = w.meas[j];
    Track t;
    t.id = next_id_++;
    t.filter =
        BearingFilter(m.ray_ned, m.cov_ned, core::deg2rad(config_.noise.initial_rate_sigma_dps));
    t.first_frame = w.frame.frame_index;
    t.first_utc = w.frame.utc_ns;
    t.last_hit_utc = w.frame.utc_ns;
    t.age_frames = 1;
    t.hits = 1;
    t.hit_bits = 1u;
    t.hit_this_frame = true;
    t.associated_this_frame = true;
    HitRecord rec = make_record(w, m, false, false);
    take_attributes(t, m, rec.camera_slot);
    add_size_sample(t, m, rec.camera_slot, w.frame.utc_ns);
    remember(t, std::move(rec));
    tracks_.push_back(std::move(t));
    ++w.stats.new_tracks;
  }
}

void Tracker::advance_lifecycle(core::UtcNs utc_ns, bool image_only) {
  const LifecycleConfig& life = config_.lifecycle;
  const std::uint64_t window =
      life.confirm_n >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << life.confirm_n) - 1);
  const double max_sigma = core::deg2rad(life.max_bearing_sigma_deg);
  for (Track& t : tracks_) {
    if (t.status == TrackStatus::kDeleted) continue;
    if (t.status == TrackStatus::kTentative) {
      const bool enough = std::popcount(t.hit_bits & window) >= life.confirm_m;
      if (enough && fits_one_target(t, life) &&
          (!image_only || strong_signal(t, config_.image_attitude))) {
        t.status = TrackStatus::kConfirmed;
        t.ever_confirmed = true;
      } else if (t.consecutive_misses >= life.tentative_max_misses ||
                 t.age_frames >= life.confirm_n) {
        t.status = TrackStatus::kDeleted;
      }
    } else if (t.hit_this_frame) {
      t.status = TrackStatus::kConfirmed;
    } else {
      t.status = TrackStatus::kCoasting;
      if (seconds(utc_ns - t.last_hit_utc) > life.coast_max_s) t.status = TrackStatus::kDeleted;
    }
    if (t.status != TrackStatus::kDeleted && t.artifact.kind == RejectReason::kNone &&
        t.filter.bearing_sigma_max_rad() > max_sigma) {
      t.status = TrackStatus::kDeleted;
    }
  }
}

void Tracker::delete_duplicates() {
  const LifecycleConfig& life = config_.lifecycle;
  if (life.duplicate_radius_mrad <= 0) return;
  const double radius = life.duplicate_radius_mrad * 1e-3;
  std::vector<char> near(tracks_.size(), 0);
  for (std::size_t a = 0; a < tracks_.size(); ++a) {
    if (tracks_[a].status == TrackStatus::kDeleted) continue;
    for (std::size_t b = a + 1; b < tracks_.size(); ++b) {
      if (tracks_[b].status == TrackStatus::kDeleted) continue;
      if (angle_between(tracks_[a].filter.bearing(), tracks_[b].filter.bearing()) > radius) {
        continue;
      }
      // tracks_ is in creation order: a is older. Keep the better, then the older.
      const std::size_t worse = keep_rank(tracks_[b]) <= keep_rank(tracks_[a]) ? b : a;
      near[worse] = 1;
    }
  }
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track& t = tracks_[k];
    t.duplicate_frames = near[k] ? t.duplicate_frames + 1 : 0;
    if (t.status != TrackStatus::kDeleted && t.duplicate_frames >= life.duplicate_frames) {
      t.status = TrackStatus::kDeleted;
    }
  }
}

void Tracker::run_filters(Track& t, std::int64_t frame_index, bool true_attitude) {
  // The camera with the most recent records carries the image-space tests.
  std::vector<int> count(camera_ids_.size(), 0);
  for (const HitRecord& h : t.history) ++count[static_cast<std::size_t>(h.camera_slot)];
  const int slot = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<const HitRecord*> in_camera, with_flare;
  for (const HitRecord& h : t.history) {
    if (h.camera_slot != slot) continue;
    in_camera.push_back(&h);
    if (h.has_flare) with_flare.push_back(&h);
  }
  const core::CameraModel& camera = camera_models_[static_cast<std::size_t>(slot)];
  auto reject = [&](RejectReason reason, std::string detail) {
    t.rejection.reason = reason;
    t.rejection.frame_index = frame_index;
    t.rejection.detail = std::move(detail);
  };
  // The artifact models a rejected track follows from now on.
  auto flare_model = [&]() {
    std::vector<Eigen::Vector2d> px;
    for (const HitRecord* h : with_flare) px.push_back(h->pixel);
    const auto fit = fit_flare_line(with_flare, px);
    if (!fit || fit->residual_px > config_.gating.artifact_gate_px) return false;
    t.artifact.kind = RejectReason::kFlareMotion;
    t.artifact.camera_slot = slot;
    t.artifact.flare_m = fit->m;
    t.artifact.flare_offset_px = fit->offset_px;
    return true;
  };
  auto static_model = [&]() {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const HitRecord* h : in_camera) mean += h->pixel;
    t.artifact.kind = RejectReason::kStatic;
    t.artifact.camera_slot = slot;
    t.artifact.pixel = mean / static_cast<double>(in_camera.size());
  };

  const FlareFilterConfig& ff = config_.flare_filter;
  if (ff.enabled) {
    int n_masked = 0, n_recent = 0;
    for (auto it = t.history.rbegin(); it != t.history.rend() && n_recent < ff.mask_window;
         ++it, ++n_recent) {
      n_masked += it->masked_centre;
    }
    const double fraction = static_cast<double>(n_masked) / static_cast<double>(n_recent);
    if (n_masked >= ff.mask_min_hits && fraction >= ff.mask_min_fraction) {
      char buf[120];
      std::snprintf(buf, sizeof buf, "%d of its last %d measurements in the flare mask", n_masked,
                    n_recent);
      reject(RejectReason::kFlareMask, buf);
      if (!flare_model() &&
          static_filter(in_camera, camera, config_.static_filter).artifact_residual <=
              config_.gating.artifact_gate_px) {
        static_model();
      }
      return;
    }
    const FilterVerdict v = flare_filter(with_flare, camera, ff);
    if (v.decision == Decision::kReject) {
      reject(RejectReason::kFlareMotion, v.detail);
      flare_model();
      return;
    }
  }
  // Without a true attitude a target that a pan/tilt head or the pilot keeps centred is fixed
  // in the image while the scene moves, exactly as dirt on the lens is: the static test would
  // reject the aircraft, so it runs only with an attitude source.
  if (config_.static_filter.enabled && true_attitude) {
    const FilterVerdict v = static_filter(in_camera, camera, config_.static_filter);
    if (v.decision == Decision::kReject) {
      reject(RejectReason::kStatic, v.detail);
      static_model();
      return;
    }
  }
  if (config_.ground_filter.enabled && terrain_) {
    std::vector<HitRecord*> all;
    for (HitRecord& h : t.history) all.push_back(&h);
    const FilterVerdict v = ground_filter(all, *terrain_, config_.ground_filter);
    if (v.decision == Decision::kReject) {
      reject(RejectReason::kGround, v.detail);
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      int n = 0;
      for (const HitRecord* h : all) {
        if (h->ground == HitRecord::Ground::kHit) {
          g += h->ground_ecef;
          ++n;
        }
      }
      t.artifact.kind = RejectReason::kGround;
      t.artifact.camera_slot = slot;
      t.artifact.ground_ecef = g / std::max(n, 1);
      return;
    }
  }
}

std::optional<Tracker::ArtifactPrediction> Tracker::predict_artifact(
    const Track& t, const TrackerInput& frame, const std::vector<int>& frame_camera,
    const Eigen::Matrix3d& R_BN) const {
  const ArtifactModel& a = t.artifact;
  if (a.kind == RejectReason::kNone) return std::nullopt;
  const int fc = frame_camera[static_cast<std::size_t>(a.camera_slot)];
  if (fc < 0) return std::nullopt;
  const CameraDetections& cam = frame.cameras[static_cast<std::size_t>(fc)];
  ArtifactPrediction p;
  p.frame_camera = fc;
  switch (a.kind) {
    case RejectReason::kStatic:
      p.pixel = a.pixel;
      return p;
    case RejectReason::kFlareMotion:
    case RejectReason::kFlareMask:
      if (!cam.flare) return std::nullopt;
      p.pixel = flare_model_pixel(flare_line_geometry(*cam.flare, cam.camera), a.flare_m,
                                  a.flare_offset_px);
      return p;
    case RejectReason::kGround: {
      if (!frame.meta.nav_valid) return std::nullopt;
      const core::Geodetic& o = frame.meta.position;
      const Eigen::Vector3d d =
          core::R_NE(o.lat_rad, o.lon_rad) * (a.ground_ecef - core::ecef_from_geodetic(o));
      const auto px = project_ned(cam.camera, cam.camera.R_CB() * R_BN, d.normalized());
      if (!px) return std::nullopt;
      p.pixel = *px;
      return p;
    }
    case RejectReason::kNone:
      break;
  }
  return std::nullopt;
}

TrackReport Tracker::report(const Track& t, const TrackerInput& frame,
                            const std::optional<Eigen::Matrix3d>& R_BN,
                            AttitudeSource source) const {
  TrackReport r;
  r.frame_index = frame.frame_index;
  r.utc_ns = frame.utc_ns;
  r.id = t.id;
  r.status = t.status;
  r.valid = t.valid();
  r.bearing_ned = t.filter.bearing();
  r.rate_ned = t.filter.bearing_rate();
  const AzEl ae = azel_from_ned(r.bearing_ned);
  r.azimuth_rad = ae.azimuth_rad;
  r.elevation_rad = ae.elevation_rad;
  const AzElRates rates = azel_rates(r.bearing_ned, r.rate_ned);
  r.azimuth_rate_rps = rates.azimuth_rate_rps;
  r.elevation_rate_rps = rates.elevation_rate_rps;
  r.sigma_rad = t.filter.bearing_sigma_max_rad();
  r.attitude_source = source;
  const std::size_t slot = static_cast<std::size_t>(t.last_camera_slot);
  r.camera_id = camera_ids_[slot];
  if (t.hit_this_frame) {
    r.pixel = t.last_pixel;
    r.pixel_measured = true;
  } else if (R_BN) {
    const Eigen::Matrix3d R_CN = camera_models_[slot].R_CB() * *R_BN;
    r.pixel = project_ned(camera_models_[slot], R_CN, r.bearing_ned);
  }
  r.score = t.score;
  r.size_px = t.size_px;
  r.range = estimate_range(t.sizes, frame.utc_ns, config_.range);
  r.contrast = t.contrast;
  r.polarity = t.polarity;
  r.detectors = t.detectors;
  r.age_frames = t.age_frames;
  r.age_s = seconds(frame.utc_ns - t.first_utc);
  r.hits = t.hits;
  r.masked = t.masked;
  r.consecutive_misses = t.consecutive_misses;
  r.rejection = t.rejection;
  return r;
}

}  // namespace aotrack::tracking
