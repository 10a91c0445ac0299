#include "capture/video_import.h"

#include <cmath>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "core/angles.h"
#include "core/csv.h"
#include "sequence/sequence.h"
#include "sequence/sequence_yaml.h"
#include "sequence/truth_boxes.h"

namespace aotrack::capture {

namespace fs = std::filesystem;

core::Result<VideoImportReport> import_video(const VideoImportOptions& o) {
  const std::string vname = o.video.string();
  cv::VideoCapture cap(vname);
  if (!cap.isOpened()) return core::Error{vname + ": cannot open the video"};
  VideoImportReport rep;
  // Every frame that decodes: the frame table must match what the replay will read.
  cv::Mat frame;
  while (cap.read(frame)) {
    if (rep.frames == 0) {
      rep.width = frame.cols;
      rep.height = frame.rows;
    }
    ++rep.frames;
  }
  if (rep.frames == 0) return core::Error{vname + ": no frame could be decoded"};
  rep.fps = o.fps.value_or(cap.get(cv::CAP_PROP_FPS));
  if (!(rep.fps > 0.0) || !std::isfinite(rep.fps) || rep.fps > 10000.0) {
    return core::Error{vname + ": the video gives no usable frame rate; give --fps"};
  }

  core::CameraSpec cam;
  if (o.camera) {
    cam = *o.camera;
    if (cam.intrinsics.width != rep.width || cam.intrinsics.height != rep.height) {
      return core::Error{vname + ": frames are " + std::to_string(rep.width) + "x" +
                         std::to_string(rep.height) + ", the camera file says " +
                         std::to_string(cam.intrinsics.width) + "x" +
                         std::to_string(cam.intrinsics.height)};
    }
  } else {
    if (!(o.hfov_deg > 1.0 && o.hfov_deg < 179.0)) {
      return core::Error{"hfov_deg must be in (1, 179), is " + std::to_string(o.hfov_deg)};
    }
    cam.intrinsics = core::Intrinsics::from_hfov(rep.width, rep.height, core::deg2rad(o.hfov_deg));
  }
  cam.id = "cam";
  cam.description = "imported from " + o.video.filename().string();
  cam.source_file.clear();

  std::error_code ec;
  if (fs::exists(o.out) && !fs::is_empty(o.out) && !o.overwrite) {
    return core::Error{o.out.string() + ": exists and is not empty (use --overwrite)"};
  }
  fs::create_directories(o.out / "cameras", ec);
  if (ec) return core::Error{o.out.string() + ": cannot create: " + ec.message()};
  const fs::path video_rel = fs::path("cameras") / ("cam" + o.video.extension().string());
  fs::copy_file(o.video, o.out / video_rel, fs::copy_options::overwrite_existing, ec);
  if (ec)
    return core::Error{(o.out / video_rel).string() + ": cannot copy the video: " + ec.message()};
  core::FramesSpec frames;
  frames.kind = core::FramesKind::kVideo;
  frames.path = video_rel;
  cam.frames = frames;

  sequence::SequenceDescription d;
  d.name = o.name.empty() ? o.video.stem().string() : o.name;
  d.description = "video " + o.video.filename().string() + " imported without nav or attitude";
  d.start_utc = o.start_utc;
  d.cameras.push_back(cam);

  auto table = core::CsvWriter::create(o.out / sequence::default_timestamps_path(frames));
  if (!table) return table.error();
  table->field(std::string_view("frame_index"));
  table->field(std::string_view("utc_ns"));
  table->end_row();
  for (int i = 0; i < rep.frames; ++i) {
    table->field(static_cast<std::int64_t>(i));
    table->field(o.start_utc + static_cast<core::UtcNs>(std::llround(i * 1e9 / rep.fps)));
    table->end_row();
  }
  if (auto s = table->close(); !s) return s.error();

  if (o.labels) {
    auto boxes = sequence::read_box_labels(*o.labels);
    if (!boxes) return boxes.error();
    rep.boxes = static_cast<int>(boxes->size());
    for (const auto& b : *boxes) rep.boxes_outside += b.frame_index >= rep.frames;
    fs::create_directories(o.out / "truth", ec);
    if (ec) return core::Error{(o.out / "truth").string() + ": cannot create: " + ec.message()};
    d.truth.boxes = "truth/boxes.csv";
    if (auto s = sequence::write_truth_boxes(o.out / d.truth.boxes, *boxes); !s) return s.error();
  }
  if (auto s = sequence::save_sequence_yaml(d, o.out / "sequence.yaml"); !s) return s.error();
  return rep;
}

}  // namespace aotrack::capture
