#include "tracking/fusion.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tracking/bearing.h"
#include "tracking/measurement_noise.h"

namespace aotrack::tracking {

bool Measurement::in_flare_mask() const {
  return std::any_of(views.begin(), views.end(),
                     [](const MeasurementView& v) { return v.in_flare_mask; });
}

bool Measurement::centre_in_flare_mask() const {
  return std::any_of(views.begin(), views.end(),
                     [](const MeasurementView& v) { return v.centre_in_flare_mask; });
}

namespace {

// Union-find over indices.
class Groups {
 public:
  explicit Groups(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

double combined_score(const std::vector<const core::Detection*>& members) {
  double best[2] = {0.0, 0.0};
  for (const core::Detection* d : members) {
    const int k = static_cast<int>(d->detector) & 1;
    best[k] = std::max(best[k], d->score);
  }
  return std::hypot(best[0], best[1]);
}

}  // namespace

std::vector<CameraObject> cluster_detections(const std::vector<CameraDetections>& cameras,
                                             const FusionConfig& fusion, const NoiseConfig& noise,
                                             FusionStats* stats) {
  FusionStats local;
  FusionStats& st = stats ? *stats : local;
  st = {};
  std::vector<CameraObject> objects;
  for (std::size_t ci = 0; ci < cameras.size(); ++ci) {
    const CameraDetections& cam = cameras[ci];
    const auto& dets = cam.detections;
    st.detections += static_cast<int>(dets.size());
    Groups groups(dets.size());
    const double r2 = fusion.cluster_radius_px * fusion.cluster_radius_px;
    for (std::size_t i = 0; i < dets.size(); ++i) {
      for (std::size_t j = i + 1; j < dets.size(); ++j) {
        if ((dets[i].centroid_px - dets[j].centroid_px).squaredNorm() <= r2) groups.unite(i, j);
      }
    }
    std::vector<std::vector<const core::Detection*>> members(dets.size());
    for (std::size_t i = 0; i < dets.size(); ++i) members[groups.find(i)].push_back(&dets[i]);
    for (const auto& group : members) {
      if (group.empty()) continue;
      CameraObject o;
      o.camera = static_cast<int>(ci);
      double wsum = 0.0;
      Eigen::Vector2d px = Eigen::Vector2d::Zero();
      Eigen::Vector3d ray = Eigen::Vector3d::Zero();
      const core::Detection* strongest = group.front();
      for (const core::Detection* d : group) {
        const double w = std::max(d->score, 1e-3);
        wsum += w;
        px += w * d->centroid_px;
        ray += w * d->ray_cam.normalized();
        o.m.size_px = std::max(o.m.size_px, d->size_px);
        o.m.extent_px = std::max(o.m.extent_px, d->extent_px);
        o.m.contrast = std::max(o.m.contrast, d->contrast);
        o.m.detectors |= detector_bit(d->detector);
        if (d->score > strongest->score) strongest = d;
      }
      o.pixel = px / wsum;
      o.ray_cam = ray.normalized();
      o.m.polarity = strongest->polarity;
      o.m.score = combined_score(group);
      o.m.detection_count = static_cast<int>(group.size());
      const auto cov_cam = pixel_ray_covariance(cam.camera, o.pixel, noise.pixel_sigma_px);
      if (!cov_cam || !o.ray_cam.allFinite()) {
        st.rejected_rays += o.m.detection_count;
        continue;
      }
      o.cov_cam = *cov_cam;
      objects.push_back(std::move(o));
    }
  }
  st.camera_objects = static_cast<int>(objects.size());
  return objects;
}

std::vector<Measurement> measurements_from_objects(std::vector<CameraObject> objects,
                                                   const std::vector<CameraDetections>& cameras,
                                                   const Eigen::Matrix3d& R_BN,
                                                   const FusionConfig& fusion,
                                                   const Eigen::Matrix3d& attitude_cov,
                                                   FusionStats* stats) {
  FusionStats local;
  FusionStats& st = stats ? *stats : local;
  st.cross_camera_merges = 0;
  for (CameraObject& o : objects) {
    const core::CameraModel& camera = cameras[static_cast<std::size_t>(o.camera)].camera;
    const Eigen::Matrix3d R_NC = R_BN.transpose() * camera.R_CB().transpose();
    o.m.ray_ned = (R_NC * o.ray_cam).normalized();
    o.m.cov_ned = bearing_covariance_ned(o.cov_cam, o.ray_cam, camera, R_BN, attitude_cov);
  }

  // Cross-camera merge: only between objects of different cameras.
  Groups groups(objects.size());
  const double max_angle = fusion.cross_camera_radius_mrad * 1e-3;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t j = i + 1; j < objects.size(); ++j) {
      if (objects[i].camera == objects[j].camera) continue;
      if (angle_between(objects[i].m.ray_ned, objects[j].m.ray_ned) <= max_angle) {
        groups.unite(i, j);
      }
    }
  }
  std::vector<std::vector<std::size_t>> members(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) members[groups.find(i)].push_back(i);
  std::vector<Measurement> out;
  for (const auto& group : members) {
    if (group.empty()) continue;
    std::size_t best = group.front();
    for (std::size_t k : group) {
      if (objects[k].m.score > objects[best].m.score) best = k;
    }
    Measurement m = objects[best].m;
    auto view_of = [&](const CameraObject& o) {
      MeasurementView v;
      v.camera = o.camera;
      v.pixel = o.pixel;
      const auto& flare = cameras[static_cast<std::size_t>(o.camera)].flare;
      v.in_flare_mask = flare && flare->mask.touches(o.pixel, 0.5 * o.m.size_px);
      v.centre_in_flare_mask = flare && flare->mask.contains(o.pixel);
      return v;
    };
    m.views.push_back(view_of(objects[best]));
    for (std::size_t k : group) {
      if (k == best) continue;
      const Measurement& other = objects[k].m;
      m.views.push_back(view_of(objects[k]));
      m.size_px = std::max(m.size_px, other.size_px);
      m.extent_px = std::max(m.extent_px, other.extent_px);
      m.contrast = std::max(m.contrast, other.contrast);
      m.score = std::max(m.score, other.score);
      m.detectors |= other.detectors;
      m.detection_count += other.detection_count;
      ++st.cross_camera_merges;
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Measurement> fuse_detections(const std::vector<CameraDetections>& cameras,
                                         const Eigen::Matrix3d& R_BN, const FusionConfig& fusion,
                                         const NoiseConfig& noise,
                                         const Eigen::Matrix3d& attitude_cov, FusionStats* stats) {
  return measurements_from_objects(cluster_detections(cameras, fusion, noise, stats), cameras, R_BN,
                                   fusion, attitude_cov, stats);
}

}  // namespace aotrack::tracking
