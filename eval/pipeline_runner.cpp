#include "eval/pipeline_runner.h"

#include <chrono>
#include <fstream>
#include <memory>
#include <vector>

#include "capture/frame_reader.h"
#include "config/sequence_loader.h"
#include "core/angles.h"
#include "detectors/differencing_detector.h"
#include "detectors/infinite_homography.h"
#include "detectors/morphological_detector.h"
#include "flare/flare_detector.h"
#include "flare/sun_for_frame.h"
#include "terrain/horizon.h"
#include "terrain/sky_mask.h"
#include "tracking/dtm_terrain_query.h"
#include "tracking/track_json.h"
#include "tracking/tracker.h"

namespace aotrack::eval {
namespace {

using Clock = std::chrono::steady_clock;

class Timer {
 public:
  explicit Timer(StageTime& t) : t_(t), start_(Clock::now()) {}
  ~Timer() {
    t_.total_ms += std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
    ++t_.calls;
  }

 private:
  StageTime& t_;
  Clock::time_point start_;
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + v[i];
  return s;
}

// Everything one camera keeps from frame to frame.
struct CameraLane {
  const core::CameraSpec* spec = nullptr;
  core::CameraModel model;
  std::unique_ptr<capture::FrameReader> reader;
  std::map<std::int64_t, std::size_t> row_of_index;
  std::optional<terrain::SkyMasker> masker;
  std::optional<flare::FlareDetector> flare;
  std::unique_ptr<flare::FlareVerifier> verifier;
  detectors::MorphologicalState morph_state;
  detectors::DifferencingState diff_state;
  cv::Mat sky_raw, sky, flare_mask;
  // The previous frame for differencing.
  cv::Mat prev_image, prev_flare;
  std::optional<Eigen::Matrix3d> prev_R_BN;
  std::int64_t prev_index = -1;
};

}  // namespace

core::Result<PipelineRunStats> run_pipeline(const std::filesystem::path& dir,
                                            const PipelineOptions& opt,
                                            const std::filesystem::path& tracks_file,
                                            const PipelineProgress& progress) {
  tracking::TrackingConfig tcfg = opt.tracking;
  tcfg.flare_filter.enabled = tcfg.flare_filter.enabled && opt.lens_flare_filter;
  if (auto e = tcfg.validate(); !e.empty()) return core::Error{"tracking: " + join(e)};
  if (auto e = opt.morphological.validate(); !e.empty()) {
    return core::Error{"morphological detector: " + join(e)};
  }
  if (auto e = opt.differencing_params.validate(); !e.empty()) {
    return core::Error{"differencing detector: " + join(e)};
  }

  auto seq = config::load_sequence(dir);
  if (!seq) return seq.error();
  const core::SequenceDescription& desc = seq->description;
  if (desc.cameras.empty()) return core::Error{dir.string() + ": the sequence has no camera"};
  const core::MetaFeed feed = seq->make_meta_feed();

  PipelineRunStats st;
  // Terrain: the sequence's DTM (heights corrected to the ellipsoid when the EGM96 grid is
  // there, as the simulator does), else the ellipsoid.
  std::shared_ptr<const terrain::Dtm> dtm;
  if (opt.use_dtm && !desc.dtm.empty()) {
    std::string path = seq->resolve(desc.dtm).string();
    std::string where;
    if (!std::filesystem::exists(path) && desc.dtm.is_relative() &&
        std::filesystem::exists(desc.dtm)) {
      // sequence.yaml should hold it relative to the sequence directory; some writers put it
      // relative to where they ran. Say so rather than silently using the ellipsoid.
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
    if (!d) return core::Error{"DTM " + path + ": " + d.error().message};
    dtm = *d;
    st.terrain = "DTM " + path + where;
  } else {
    st.terrain = "WGS84 ellipsoid (no DTM)";
  }
  terrain::HorizonCache horizon(dtm, terrain::HorizonOptions{});
  std::shared_ptr<tracking::TerrainQuery> terrain_query =
      dtm ? std::make_shared<tracking::DtmTerrainQuery>(dtm, terrain::RayOptions{})
          : std::make_shared<tracking::DtmTerrainQuery>(0.0, terrain::RayOptions{});

  auto flare_det = flare::FlareDetector::create(opt.flare);
  if (!flare_det) return core::Error{"flare: " + flare_det.error().message};
  const detectors::MorphologicalDetector morph(opt.morphological);
  const detectors::DifferencingDetector diff(opt.differencing_params);
  tracking::Tracker tracker(tcfg, terrain_query);

  std::vector<CameraLane> lanes(desc.cameras.size());
  for (std::size_t c = 0; c < desc.cameras.size(); ++c) {
    CameraLane& lane = lanes[c];
    lane.spec = &desc.cameras[c];
    lane.model = lane.spec->model();
    const auto ts = seq->timestamps.find(lane.spec->id);
    if (ts == seq->timestamps.end()) {
      return core::Error{dir.string() + ": camera '" + lane.spec->id + "' has no frame table"};
    }
    auto reader = capture::FrameReader::open(dir, *lane.spec, ts->second, core::FrameDepth::k8);
    if (!reader) return reader.error();
    lane.reader = std::move(*reader);
    for (std::size_t r = 0; r < ts->second.size(); ++r) {
      lane.row_of_index[ts->second[r].frame_index] = r;
    }
    auto masker = terrain::SkyMasker::create(lane.model);
    if (!masker) return core::Error{"sky mask, camera " + lane.spec->id + ": " + masker.error().message};
    lane.masker = std::move(*masker);
    lane.flare = *flare_det;
    lane.verifier = std::make_unique<flare::FlareVerifier>(opt.flare, lane.model.intrinsics().width);
  }
  st.cameras = static_cast<int>(lanes.size());

  std::ofstream out(tracks_file);
  if (!out) return core::Error{tracks_file.string() + ": cannot open for writing"};
  const auto& first_table = seq->timestamps.at(lanes[0].spec->id);
  std::int64_t total = static_cast<std::int64_t>(first_table.size());
  if (opt.max_frames) total = std::min(total, *opt.max_frames);

  for (std::int64_t row = 0; row < total; ++row) {
    const core::FrameTimestamp& ft = first_table[static_cast<std::size_t>(row)];
    const core::FrameMeta meta = feed.at(ft.utc_ns);
    if (!meta.valid()) ++st.frames_without_meta;
    const Eigen::Matrix3d R_BN = meta.q_BN.normalized().toRotationMatrix();
    const terrain::HorizonProfile* profile = nullptr;
    if (meta.nav_valid) {
      Timer t(st.stages["sky"]);
      auto p = horizon.at(meta.position);
      if (p) profile = *p;
    }
    tracking::TrackerInput in;
    in.frame_index = ft.frame_index;
    in.utc_ns = ft.utc_ns;
    in.meta = meta;
    for (CameraLane& lane : lanes) {
      const auto rit = lane.row_of_index.find(ft.frame_index);
      if (rit == lane.row_of_index.end()) continue;
      cv::Mat image;
      {
        Timer t(st.stages["read"]);
        auto img = lane.reader->read(rit->second);
        if (!img) return img.error();
        image = std::move(*img);
      }
      // Sky region (255 only: the margin band around the horizon is not searched).
      cv::Mat sky;
      if (profile && meta.attitude_valid) {
        Timer t(st.stages["sky"]);
        lane.masker->compute(*profile, R_BN, lane.sky_raw);
        cv::compare(lane.sky_raw, terrain::kMaskSky, lane.sky, cv::CMP_EQ);
        sky = lane.sky;
      }
      tracking::CameraDetections cd;
      cd.camera_id = lane.spec->id;
      cd.camera = lane.model;
      cv::Mat flare_mask;
      if (opt.lens_flare_filter) {
        Timer t(st.stages["flare"]);
        std::optional<flare::SunInCamera> sun;
        if (meta.valid()) {
          const flare::SunObserver obs{core::rad2deg(meta.position.lat_rad),
                                       core::rad2deg(meta.position.lon_rad), meta.position.alt_m};
          sun = flare::sun_for_frame(ft.utc_ns, obs, R_BN, lane.model);
        }
        auto fr = lane.flare->detect(image, lane.model, sun, lane.verifier.get());
        if (!fr) return core::Error{"flare, camera " + lane.spec->id + ": " + fr.error().message};
        if (!fr->flares.empty()) ++st.frames_with_flares;
        fr->mask.render(lane.flare_mask);
        flare_mask = lane.flare_mask;
        cd.flare = std::make_shared<const flare::FlareResult>(std::move(*fr));
      }
      std::vector<core::Detection> dets;
      {
        Timer t(st.stages["morph"]);
        auto r = morph.detect(image, sky, flare_mask, lane.model, lane.morph_state, dets);
        if (!r) return core::Error{"morphological, camera " + lane.spec->id + ": " + r.error().message};
      }
      st.morph_detections += static_cast<std::int64_t>(dets.size());
      cd.detections = dets;
      if (opt.differencing && meta.attitude_valid && lane.prev_R_BN && !lane.prev_image.empty()) {
        Timer t(st.stages["diff"]);
        detectors::DiffFrame cur{image, flare_mask, sky, ft.frame_index};
        detectors::DiffFrame prev{lane.prev_image, lane.prev_flare, cv::Mat(), lane.prev_index};
        const Eigen::Matrix3d R_cp =
            detectors::camera_rotation_between(lane.model.R_CB(), *lane.prev_R_BN, R_BN);
        std::vector<core::Detection> ddets;
        auto r = diff.detect(cur, prev, lane.model, R_cp, lane.diff_state, ddets);
        if (!r) return core::Error{"differencing, camera " + lane.spec->id + ": " + r.error().message};
        st.diff_detections += static_cast<std::int64_t>(ddets.size());
        cd.detections.insert(cd.detections.end(), ddets.begin(), ddets.end());
      }
      lane.prev_image = image;
      lane.prev_flare = flare_mask.empty() ? cv::Mat() : flare_mask.clone();
      lane.prev_R_BN = meta.attitude_valid ? std::optional<Eigen::Matrix3d>(R_BN) : std::nullopt;
      lane.prev_index = ft.frame_index;
      in.cameras.push_back(std::move(cd));
    }
    {
      Timer t(st.stages["track"]);
      auto r = tracker.process(in);
      if (!r) return r.error();
      st.measurements += r->stats.measurements;
      st.masked_measurements += r->stats.masked_measurements;
      for (const auto& tr : r->tracks) {
        out << tracking::track_to_json_line(tr) << '\n';
        ++st.track_lines;
      }
    }
    ++st.frames;
    if (progress) progress(row + 1, total);
  }
  out.close();
  if (!out) return core::Error{tracks_file.string() + ": write error"};
  return st;
}

}  // namespace aotrack::eval
