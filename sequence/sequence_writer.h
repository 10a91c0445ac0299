#pragma once
// Streaming writer of a sequence directory, for the simulator and the importers: frames and
// their timestamps per camera, nav, attitude and truth rows, appended as they are produced
// (nothing is held in memory but open files). sequence.yaml is written separately by
// sequence::save_sequence_yaml() (core has no YAML), normally after close().
//
// Layout written (see docs/sequence-format.md): <dir>/nav.csv, <dir>/attitude.csv,
// <dir>/<camera frames path>/<pattern file>, <camera timestamps path>, <dir>/truth/*.csv.
// The CSV files are created on first use, with their header; a file never written to is not
// created. Optional columns are fixed when the writer is created (WriterColumns), since rows are
// streamed.
//
// Threading: the writer is not thread-safe; call it from one thread. To encode frames in
// parallel, compute frame_path() (const, safe) and call write_frame_image() concurrently for
// distinct files, then add_frame() in frame order from the writer's thread.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

#include "core/meta_samples.h"
#include "core/result.h"
#include "core/status.h"
#include "sequence/sequence.h"
#include "sequence/truth_rows.h"

namespace aotrack::sequence {

// Which optional columns the streamed CSV files carry.
struct WriterColumns {
  bool timestamps_file = false;  // timestamps.csv `file` column (add_frame with a file name)
  bool nav_velocity = false;     // vn_mps, ve_mps, vd_mps
  bool nav_fix = false;          // fix
  bool attitude_rates = false;   // p_dps, q_dps, r_dps
  bool ownship_velocity = false;
  bool intruder_velocity = false;
  bool ghost_magnification = false;
  bool ghost_intensity = false;
  bool visibility_occluded = false;
  bool visibility_wingspan = false;
};

class SequenceWriter {
 public:
  // Creates dir (and parents) and the cameras' frame folders. Fails when dir exists and is not
  // empty, unless overwrite is true (then files are replaced, nothing else is deleted).
  static core::Result<std::unique_ptr<SequenceWriter>> create(const std::filesystem::path& dir,
                                                              const SequenceDescription& desc,
                                                              const WriterColumns& columns = {},
                                                              bool overwrite = false);
  ~SequenceWriter();
  SequenceWriter(const SequenceWriter&) = delete;
  SequenceWriter& operator=(const SequenceWriter&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  const SequenceDescription& description() const { return desc_; }

  // Writes the image (CV_8UC1, CV_16UC1, CV_8UC3/CV_16UC3 BGR) to frame_path() and appends the
  // timestamps row. Frame indices per camera must increase strictly, utc_ns too.
  core::Status write_frame(const std::string& camera_id, std::int64_t frame_index,
                           core::UtcNs utc_ns, const cv::Mat& image);
  // The absolute path frame frame_index of a camera is written to (from its pattern).
  core::Result<std::filesystem::path> frame_path(const std::string& camera_id,
                                                 std::int64_t frame_index) const;
  // Appends the timestamps row for a frame whose file was written elsewhere (parallel encoding,
  // or a video file): file empty = pattern name.
  core::Status add_frame(const std::string& camera_id, std::int64_t frame_index, core::UtcNs utc_ns,
                         const std::string& file = {});

  core::Status write_nav(const core::NavSample& s);
  core::Status write_attitude(const core::AttitudeSample& s);
  core::Status write_ownship_truth(const OwnshipTruthRow& r);
  core::Status write_intruder_truth(const IntruderTruthRow& r);
  core::Status write_flare_truth(const FlareTruthRow& r);
  core::Status write_flare_ghost_truth(const FlareGhostTruthRow& r);
  core::Status write_visibility_truth(const VisibilityTruthRow& r);
  // truth/sky_mask/<camera>/<index:06>.png, CV_8UC1 with 255 = sky.
  core::Status write_sky_mask(const std::string& camera_id, std::int64_t frame_index,
                              const cv::Mat& mask);

  // The description with the truth paths of the files actually written filled in: what
  // sequence.yaml should say.
  SequenceDescription written_description() const;

  // Flushes and closes every file; reports the first write error. Called by the destructor
  // (errors then lost), so call it explicitly.
  core::Status close();

 private:
  struct Impl;
  SequenceWriter(std::filesystem::path dir, SequenceDescription desc, WriterColumns columns);
  std::filesystem::path dir_;
  SequenceDescription desc_;
  WriterColumns columns_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aotrack::sequence
