// The sequence tables' writers: each table's header and rows (sequence_csv_rows.h, shared with
// the streaming SequenceWriter) and whole files.
#include <cmath>
#include <optional>
#include <vector>

#include "core/angles.h"
#include "core/csv.h"
#include "sequence/sequence_csv.h"
#include "sequence/sequence_csv_rows.h"

namespace aotrack::sequence {

// Resolution written per quantity (documented in docs/sequence-format.md): far below any sensor's
// noise, so that files stay readable; readers get the values back to within half of it.

namespace {

constexpr int kDegPosDecimals = 9;  // lat/lon: 1e-9 deg = 0.1 mm
constexpr int kMetreDecimals = 4;   // altitude, range, wingspan: 0.1 mm
constexpr int kAngleDecimals = 9;   // attitude, alpha: 1e-9 deg
constexpr int kRateDecimals = 6;    // velocities [m/s], body rates [deg/s]
constexpr int kPixelDecimals = 6;   // pixel positions and radii
constexpr int kFineDecimals = 9;    // magnification, intensity, apparent wingspan

void vec3_fields(core::CsvWriter& w, const std::optional<Eigen::Vector3d>& v, double scale = 1.0) {
  for (int i = 0; i < 3; ++i) {
    if (v)
      w.field((*v)[i] * scale, kRateDecimals);
    else
      w.empty_field();
  }
}

void opt_fine(core::CsvWriter& w, const std::optional<double>& v) {
  if (v)
    w.field(*v, kFineDecimals);
  else
    w.empty_field();
}

template <typename Row, typename Pred>
bool any_of(const std::vector<Row>& rows, Pred p) {
  for (const auto& r : rows) {
    if (p(r)) return true;
  }
  return false;
}

}  // namespace

void write_timestamps_header(core::CsvWriter& w, bool with_file) {
  w.field(std::string_view("frame_index"));
  w.field(std::string_view("utc_ns"));
  if (with_file) w.field(std::string_view("file"));
  w.end_row();
}
void write_timestamps_row(core::CsvWriter& w, const core::FrameTimestamp& r, bool with_file) {
  w.field(r.frame_index);
  w.field(r.utc_ns);
  if (with_file) w.field(std::string_view(r.file));
  w.end_row();
}

void write_nav_header(core::CsvWriter& w, bool vel, bool fix) {
  for (auto c : {"utc_ns", "lat_deg", "lon_deg", "alt_m"}) w.field(std::string_view(c));
  if (vel)
    for (auto c : {"vn_mps", "ve_mps", "vd_mps"}) w.field(std::string_view(c));
  if (fix) w.field(std::string_view("fix"));
  w.end_row();
}
void write_nav_row(core::CsvWriter& w, const core::NavSample& s, bool vel, bool fix) {
  w.field(s.utc_ns);
  w.field(core::rad2deg(s.position.lat_rad), kDegPosDecimals);
  w.field(core::rad2deg(s.position.lon_rad), kDegPosDecimals);
  w.field(s.position.alt_m, kMetreDecimals);
  if (vel) vec3_fields(w, s.vel_ned_mps);
  if (fix) {
    if (s.fix)
      w.field(static_cast<std::int64_t>(*s.fix));
    else
      w.empty_field();
  }
  w.end_row();
}

void write_attitude_header(core::CsvWriter& w, bool rates) {
  for (auto c : {"utc_ns", "roll_deg", "pitch_deg", "yaw_deg"}) w.field(std::string_view(c));
  if (rates)
    for (auto c : {"p_dps", "q_dps", "r_dps"}) w.field(std::string_view(c));
  w.end_row();
}
void write_attitude_row(core::CsvWriter& w, const core::AttitudeSample& s, bool rates) {
  const core::EulerZYX e = s.euler();
  w.field(s.utc_ns);
  w.field(core::rad2deg(e.roll), kAngleDecimals);
  w.field(core::rad2deg(e.pitch), kAngleDecimals);
  w.field(core::rad2deg(e.yaw), kAngleDecimals);
  if (rates) vec3_fields(w, s.body_rates_rps, core::rad2deg(1.0));
  w.end_row();
}

void write_ownship_header(core::CsvWriter& w, bool vel) {
  for (auto c : {"utc_ns", "lat_deg", "lon_deg", "alt_m", "roll_deg", "pitch_deg", "yaw_deg"}) {
    w.field(std::string_view(c));
  }
  if (vel)
    for (auto c : {"vn_mps", "ve_mps", "vd_mps"}) w.field(std::string_view(c));
  w.end_row();
}
void write_ownship_row(core::CsvWriter& w, const OwnshipTruthRow& r, bool vel) {
  w.field(r.utc_ns);
  w.field(core::rad2deg(r.position.lat_rad), kDegPosDecimals);
  w.field(core::rad2deg(r.position.lon_rad), kDegPosDecimals);
  w.field(r.position.alt_m, kMetreDecimals);
  w.field(core::rad2deg(r.attitude.roll), kAngleDecimals);
  w.field(core::rad2deg(r.attitude.pitch), kAngleDecimals);
  w.field(core::rad2deg(r.attitude.yaw), kAngleDecimals);
  if (vel) vec3_fields(w, r.vel_ned_mps);
  w.end_row();
}

void write_intruders_header(core::CsvWriter& w, bool vel) {
  for (auto c : {"utc_ns", "id", "lat_deg", "lon_deg", "alt_m", "wingspan_m"}) {
    w.field(std::string_view(c));
  }
  if (vel)
    for (auto c : {"vn_mps", "ve_mps", "vd_mps"}) w.field(std::string_view(c));
  w.end_row();
}
void write_intruders_row(core::CsvWriter& w, const IntruderTruthRow& r, bool vel) {
  w.field(r.utc_ns);
  w.field(std::string_view(r.id));
  w.field(core::rad2deg(r.position.lat_rad), kDegPosDecimals);
  w.field(core::rad2deg(r.position.lon_rad), kDegPosDecimals);
  w.field(r.position.alt_m, kMetreDecimals);
  w.field(r.wingspan_m, kMetreDecimals);
  if (vel) vec3_fields(w, r.vel_ned_mps);
  w.end_row();
}

void write_flare_header(core::CsvWriter& w) {
  for (auto c : {"frame_index", "camera", "utc_ns", "alpha_true_deg", "sun_off_axis_deg",
                 "sun_in_image", "sun_u_px", "sun_v_px", "ghost_count", "sun_visible"}) {
    w.field(std::string_view(c));
  }
  w.end_row();
}
void write_flare_row(core::CsvWriter& w, const FlareTruthRow& r) {
  w.field(r.frame_index);
  w.field(std::string_view(r.camera));
  w.field(r.utc_ns);
  w.field(core::rad2deg(core::wrap_line_angle(r.alpha_true_rad)), kAngleDecimals);
  w.field(core::rad2deg(r.sun_off_axis_rad), kAngleDecimals);
  w.field(r.sun_in_image ? 1 : 0);
  if (r.sun_px) {
    w.field(r.sun_px->x(), kPixelDecimals);
    w.field(r.sun_px->y(), kPixelDecimals);
  } else {
    w.empty_field();
    w.empty_field();
  }
  w.field(r.ghost_count);
  opt_fine(w, r.sun_visible);
  w.end_row();
}

void write_ghosts_header(core::CsvWriter& w, bool mag, bool inten) {
  for (auto c : {"frame_index", "camera", "ghost", "u_px", "v_px", "radius_px"}) {
    w.field(std::string_view(c));
  }
  if (mag) w.field(std::string_view("magnification"));
  if (inten) w.field(std::string_view("intensity"));
  w.end_row();
}
void write_ghosts_row(core::CsvWriter& w, const FlareGhostTruthRow& r, bool mag, bool inten) {
  w.field(r.frame_index);
  w.field(std::string_view(r.camera));
  w.field(r.ghost);
  w.field(r.centre_px.x(), kPixelDecimals);
  w.field(r.centre_px.y(), kPixelDecimals);
  w.field(r.radius_px, kPixelDecimals);
  if (mag) opt_fine(w, r.magnification);
  if (inten) opt_fine(w, r.intensity);
  w.end_row();
}

void write_visibility_header(core::CsvWriter& w, bool occ, bool span) {
  for (auto c :
       {"frame_index", "camera", "utc_ns", "intruder_id", "u_px", "v_px", "in_view", "range_m"}) {
    w.field(std::string_view(c));
  }
  if (occ) w.field(std::string_view("occluded"));
  if (span) w.field(std::string_view("wingspan_px"));
  w.end_row();
}
void write_visibility_row(core::CsvWriter& w, const VisibilityTruthRow& r, bool occ, bool span) {
  w.field(r.frame_index);
  w.field(std::string_view(r.camera));
  w.field(r.utc_ns);
  w.field(std::string_view(r.intruder_id));
  w.field(r.pixel.x(), kPixelDecimals);
  w.field(r.pixel.y(), kPixelDecimals);
  w.field(r.in_view ? 1 : 0);
  w.field(r.range_m, kMetreDecimals);
  if (occ) {
    if (r.occluded)
      w.field(*r.occluded ? 1 : 0);
    else
      w.empty_field();
  }
  if (span) opt_fine(w, r.wingspan_px);
  w.end_row();
}

core::Status write_timestamps_csv(const std::filesystem::path& file,
                                  const std::vector<core::FrameTimestamp>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool with_file = any_of(rows, [](const auto& r) { return !r.file.empty(); });
  write_timestamps_header(*w, with_file);
  for (const auto& r : rows) write_timestamps_row(*w, r, with_file);
  return w->close();
}

core::Status write_nav_csv(const std::filesystem::path& file,
                           const std::vector<core::NavSample>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool vel = any_of(rows, [](const auto& r) { return r.vel_ned_mps.has_value(); });
  const bool fix = any_of(rows, [](const auto& r) { return r.fix.has_value(); });
  write_nav_header(*w, vel, fix);
  for (const auto& r : rows) write_nav_row(*w, r, vel, fix);
  return w->close();
}

core::Status write_attitude_csv(const std::filesystem::path& file,
                                const std::vector<core::AttitudeSample>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool rates = any_of(rows, [](const auto& r) { return r.body_rates_rps.has_value(); });
  write_attitude_header(*w, rates);
  for (const auto& r : rows) write_attitude_row(*w, r, rates);
  return w->close();
}

core::Status write_ownship_truth_csv(const std::filesystem::path& file,
                                     const std::vector<OwnshipTruthRow>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool vel = any_of(rows, [](const auto& r) { return r.vel_ned_mps.has_value(); });
  write_ownship_header(*w, vel);
  for (const auto& r : rows) write_ownship_row(*w, r, vel);
  return w->close();
}

core::Status write_intruders_truth_csv(const std::filesystem::path& file,
                                       const std::vector<IntruderTruthRow>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool vel = any_of(rows, [](const auto& r) { return r.vel_ned_mps.has_value(); });
  write_intruders_header(*w, vel);
  for (const auto& r : rows) write_intruders_row(*w, r, vel);
  return w->close();
}

core::Status write_flare_truth_csv(const std::filesystem::path& file,
                                   const std::vector<FlareTruthRow>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  write_flare_header(*w);
  for (const auto& r : rows) write_flare_row(*w, r);
  return w->close();
}

core::Status write_flare_ghosts_truth_csv(const std::filesystem::path& file,
                                          const std::vector<FlareGhostTruthRow>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool mag = any_of(rows, [](const auto& r) { return r.magnification.has_value(); });
  const bool inten = any_of(rows, [](const auto& r) { return r.intensity.has_value(); });
  write_ghosts_header(*w, mag, inten);
  for (const auto& r : rows) write_ghosts_row(*w, r, mag, inten);
  return w->close();
}

core::Status write_visibility_truth_csv(const std::filesystem::path& file,
                                        const std::vector<VisibilityTruthRow>& rows) {
  auto w = core::CsvWriter::create(file);
  if (!w) return w.error();
  const bool occ = any_of(rows, [](const auto& r) { return r.occluded.has_value(); });
  const bool span = any_of(rows, [](const auto& r) { return r.wingspan_px.has_value(); });
  write_visibility_header(*w, occ, span);
  for (const auto& r : rows) write_visibility_row(*w, r, occ, span);
  return w->close();
}

}  // namespace aotrack::sequence
