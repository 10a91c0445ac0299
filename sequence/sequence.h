#pragma once
// The description of a recorded flight (the content of sequence.yaml) as typed structs: the
// cameras with their models, mounts and frame locations, the nav and attitude sources, the DTM
// and the truth files. The on-disk format is specified in docs/sequence-format.md; the YAML side
// (load, validate, save) lives in sequence/sequence_yaml.h, the CSV side in
// sequence/sequence_csv.h.
//
// Paths inside a SequenceDescription are as written in sequence.yaml: relative paths are relative
// to the sequence directory (resolve them with resolve_path()).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_spec.h"
#include "core/meta_feed.h"
#include "core/meta_samples.h"
#include "core/time.h"

namespace aotrack::sequence {

// The current on-disk format version. Readers reject other versions by name.
constexpr int kSequenceFormatVersion = 1;

// A nav (GPS) source: nav.csv.
struct NavSourceSpec {
  std::filesystem::path file = "nav.csv";
  core::AltitudeReference altitude_reference = core::AltitudeReference::kEllipsoid;
  double max_gap_s = 2.0;   // a frame between two samples farther apart than this has no nav
  std::string description;  // free text, e.g. "Garmin G1000 GPS, 1 Hz"
};

// An attitude (IMU/AHRS) source: attitude.csv. Yaw is the true heading.
struct AttitudeSourceSpec {
  std::filesystem::path file = "attitude.csv";
  double max_gap_s = 1.0;  // a frame between two samples farther apart than this has no attitude
  std::string description;
};

// Optional truth files, relative paths; empty = absent.
struct TruthSpec {
  std::filesystem::path ownship;       // truth/ownship.csv
  std::filesystem::path intruders;     // truth/intruders.csv
  std::filesystem::path flare;         // truth/flare.csv
  std::filesystem::path flare_ghosts;  // truth/flare_ghosts.csv
  std::filesystem::path visibility;    // truth/visibility.csv
  // Folder with one subfolder per camera id holding {index:06}.png, 8-bit, 255 = sky, 0 = not.
  std::filesystem::path sky_mask;
  // Labelled boxes of real footage (sequence/truth_boxes.h), e.g. truth/boxes.csv.
  std::filesystem::path boxes;
  bool any() const {
    return !ownship.empty() || !intruders.empty() || !flare.empty() || !flare_ghosts.empty() ||
           !visibility.empty() || !sky_mask.empty() || !boxes.empty();
  }
};

struct SequenceDescription {
  int format_version = kSequenceFormatVersion;
  std::string name;
  std::string description;    // free text
  core::UtcNs start_utc = 0;  // nominal start of the recording
  std::vector<core::CameraSpec>
      cameras;  // may be empty (a meta-only sequence, e.g. an imported log)
  std::optional<NavSourceSpec> nav;
  std::optional<AttitudeSourceSpec> attitude;
  std::filesystem::path dtm;  // optional; a GDAL-readable elevation model
  // Optional: the height above the WGS84 ellipsoid of the ground where no DTM describes it
  // (the simulator's flat ground) [m]. Without a DTM the pipeline intersects rays with, and
  // computes the horizon of, the ellipsoid raised by this height; unset means 0 m.
  std::optional<double> flat_ground_height_m;
  TruthSpec truth;

  const core::CameraSpec* find_camera(const std::string& id) const;
};

// The meta feed's options for a recording's nav and attitude sources (either may be null): their
// gap limits and the nav altitudes' reference.
core::MetaFeedOptions meta_feed_options(const NavSourceSpec* nav,
                                        const AttitudeSourceSpec* attitude);

// The standard truth file names (what the simulator writes), relative to the sequence directory.
TruthSpec standard_truth_paths();

// The frame table path to use when FramesSpec::timestamps is empty.
std::filesystem::path default_timestamps_path(const core::FramesSpec& frames);

// The file name of a frame from a pattern; nullopt when the pattern is malformed (no "{index}"
// or "{index:0N}" token, or N out of range). Negative indices are rejected.
std::optional<std::string> frame_file_name(const std::string& pattern, std::int64_t index);
// True when the pattern is well formed (exactly one index token, no path separators).
bool valid_frame_pattern(const std::string& pattern);

// dir / p when p is relative, p itself when absolute.
std::filesystem::path resolve_path(const std::filesystem::path& dir,
                                   const std::filesystem::path& p);

}  // namespace aotrack::sequence
