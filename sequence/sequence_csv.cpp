#include "sequence/sequence_csv.h"

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include "core/angles.h"
#include "core/csv.h"
#include "sequence/sequence_csv_rows.h"

namespace aotrack::sequence {

namespace {

// One data row with its header: typed field access by column name. Errors name the column; the
// table reader prefixes file and line.
class RowView {
 public:
  RowView(const core::CsvHeader& h, const core::CsvRow& r) : h_(h), r_(r) {}
  int line() const { return r_.line; }

  bool has_column(std::string_view c) const { return h_.find(c).has_value(); }
  std::string_view raw(std::string_view c) const {
    const auto i = h_.find(c);
    if (!i || *i >= r_.fields.size()) return {};
    return r_.fields[*i];
  }
  bool present(std::string_view c) const { return !raw(c).empty(); }

  core::Result<double> num(std::string_view c, double lo, double hi) const {
    auto v = core::parse_csv_double(raw(c), c);
    if (!v) return v.error();
    if (*v < lo || *v > hi) {
      return core::Error{"column '" + std::string(c) + "': " + core::format_csv_double(*v) +
                         " outside [" + core::format_csv_double(lo) + ", " +
                         core::format_csv_double(hi) + "]"};
    }
    return *v;
  }
  core::Result<std::optional<double>> opt_num(std::string_view c, double lo, double hi) const {
    if (!present(c)) return std::optional<double>{};
    auto v = num(c, lo, hi);
    if (!v) return v.error();
    return std::optional<double>{*v};
  }
  core::Result<std::int64_t> i64(std::string_view c, std::int64_t lo, std::int64_t hi) const {
    auto v = core::parse_csv_int64(raw(c), c);
    if (!v) return v.error();
    if (*v < lo || *v > hi) {
      return core::Error{"column '" + std::string(c) + "': " + std::to_string(*v) + " outside [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]"};
    }
    return *v;
  }
  core::Result<std::optional<std::int64_t>> opt_i64(std::string_view c, std::int64_t lo,
                                                    std::int64_t hi) const {
    if (!present(c)) return std::optional<std::int64_t>{};
    auto v = i64(c, lo, hi);
    if (!v) return v.error();
    return std::optional<std::int64_t>{*v};
  }
  core::Result<std::string> text(std::string_view c) const {
    std::string_view s = raw(c);
    if (s.empty()) return core::Error{"column '" + std::string(c) + "': empty, expected text"};
    return std::string(s);
  }
  core::Result<bool> boolean(std::string_view c) const {
    const std::string_view s = raw(c);
    if (s == "1" || s == "true" || s == "TRUE" || s == "True") return true;
    if (s == "0" || s == "false" || s == "FALSE" || s == "False") return false;
    return core::Error{"column '" + std::string(c) + "': expected 0 or 1, got '" +
                       std::string(s.substr(0, 20)) + "'"};
  }
  core::Result<std::optional<bool>> opt_boolean(std::string_view c) const {
    if (!present(c)) return std::optional<bool>{};
    auto v = boolean(c);
    if (!v) return v.error();
    return std::optional<bool>{*v};
  }
  // Three columns that are all present or all empty.
  core::Result<std::optional<Eigen::Vector3d>> opt_vec3(std::array<const char*, 3> cols, double lim,
                                                        double scale = 1.0) const {
    int n = 0;
    for (const char* c : cols) n += present(c) ? 1 : 0;
    if (n == 0) return std::optional<Eigen::Vector3d>{};
    if (n != 3) {
      return core::Error{"columns '" + std::string(cols[0]) + "', '" + cols[1] + "', '" + cols[2] +
                         "': give all three or none"};
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      auto x = num(cols[static_cast<std::size_t>(i)], -lim, lim);
      if (!x) return x.error();
      v[i] = *x * scale;
    }
    return std::optional<Eigen::Vector3d>{v};
  }

 private:
  const core::CsvHeader& h_;
  const core::CsvRow& r_;
};

constexpr double kMaxSpeedMps = 1.0e4;
constexpr double kMaxRateDps = 1.0e5;
constexpr double kMinAltM = -2000.0;
constexpr double kMaxAltM = 1.0e6;
constexpr std::int64_t kMaxIndex = std::int64_t{1} << 50;
constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();

// Checks a row against the previous one: a warning or an error (without location), or nothing.
template <typename Row>
using OrderFn =
    std::function<std::optional<core::Diagnostic>(const Row& prev, int prev_line, const Row& cur)>;

// Time must not go backwards or repeat; both are warnings (the meta feed sorts them out).
template <typename Row>
std::optional<core::Diagnostic> warn_time_order(const Row& prev, int prev_line, const Row& cur) {
  if (cur.utc_ns < prev.utc_ns) {
    return core::Diagnostic{core::Severity::kWarning,
                            {},
                            0,
                            "column 'utc_ns': time goes backwards (" + std::to_string(cur.utc_ns) +
                                " < " + std::to_string(prev.utc_ns) + " on line " +
                                std::to_string(prev_line) + ")"};
  }
  if (cur.utc_ns == prev.utc_ns) {
    return core::Diagnostic{core::Severity::kWarning,
                            {},
                            0,
                            "column 'utc_ns': same time as line " + std::to_string(prev_line) +
                                " (" + std::to_string(cur.utc_ns) + ")"};
  }
  return std::nullopt;
}

// Reads the header and every row; row_fn parses one row into Row or fails with a message
// (without the location). Handles: missing required columns, unknown columns (one warning), a
// cut-short last row (warning, skipped), short rows elsewhere (error), too many non-empty fields
// (error), and whatever `order` reports between consecutive rows.
template <typename Row>
core::Result<CsvTable<Row>> read_table(
    core::CsvReader& reader, std::initializer_list<const char*> required,
    std::initializer_list<const char*> optional,
    const std::function<core::Result<Row>(const RowView&)>& row_fn, const OrderFn<Row>& order) {
  CsvTable<Row> table;
  const std::string& file = reader.name();
  auto header_row = reader.next();
  if (!header_row) return core::Error{core::located(file, 0, "empty file, expected a header row")};
  const core::CsvHeader header(*header_row);
  {
    std::set<std::string> seen;
    for (const auto& n : header.names()) {
      if (n.empty()) continue;
      if (!seen.insert(n).second) {
        return core::Error{
            core::located(file, header.line(), "column '" + n + "' appears twice in the header")};
      }
    }
  }
  for (const char* c : required) {
    if (!header.find(c)) {
      std::string names;
      for (const char* r : required) names += std::string(names.empty() ? "" : ",") + r;
      return core::Error{core::located(
          file, header.line(),
          "missing required column '" + std::string(c) + "' (required: " + names + ")")};
    }
  }
  {
    std::string unknown;
    for (const auto& n : header.names()) {
      bool known = n.empty();
      for (const char* c : required) known |= n == c;
      for (const char* c : optional) known |= n == c;
      if (!known) unknown += (unknown.empty() ? "'" : ", '") + n + "'";
    }
    if (!unknown.empty()) {
      table.warnings.push_back(
          {core::Severity::kWarning, file, header.line(), "unknown columns ignored: " + unknown});
    }
  }
  int prev_line = 0;
  while (auto row = reader.next()) {
    const bool last = reader.at_end();
    if (row->fields.size() < header.size()) {
      if (last) {
        table.warnings.push_back({core::Severity::kWarning, file, row->line,
                                  "last row cut short (" + std::to_string(row->fields.size()) +
                                      " of " + std::to_string(header.size()) +
                                      " fields), skipped"});
        break;
      }
      return core::Error{core::located(file, row->line,
                                       "row has " + std::to_string(row->fields.size()) +
                                           " fields, header has " + std::to_string(header.size()))};
    }
    for (std::size_t i = header.size(); i < row->fields.size(); ++i) {
      if (!row->fields[i].empty()) {
        return core::Error{core::located(file, row->line,
                                         "row has " + std::to_string(row->fields.size()) +
                                             " fields, header has " +
                                             std::to_string(header.size()))};
      }
    }
    const RowView view(header, *row);
    auto parsed = row_fn(view);
    if (!parsed) {
      if (last && row->unterminated) {
        table.warnings.push_back({core::Severity::kWarning, file, row->line,
                                  "last row cut short (" + parsed.error().message + "), skipped"});
        break;
      }
      return core::Error{core::located(file, row->line, parsed.error().message)};
    }
    if (order && !table.rows.empty()) {
      if (auto d = order(table.rows.back(), prev_line, *parsed)) {
        if (d->severity == core::Severity::kError)
          return core::Error{core::located(file, row->line, d->message)};
        d->file = file;
        d->line = row->line;
        table.warnings.push_back(std::move(*d));
      }
    }
    prev_line = row->line;
    table.rows.push_back(std::move(*parsed));
  }
  return table;
}

// Parsers of one row each.

core::Result<core::FrameTimestamp> timestamp_row(const RowView& v) {
  core::FrameTimestamp t;
  AOTRACK_TRY(idx, v.i64("frame_index", 0, kMaxIndex));
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  t.frame_index = idx;
  t.utc_ns = utc;
  t.line = v.line();
  if (v.has_column("file")) {
    const std::string_view f = v.raw("file");
    if (f.find("..") != std::string_view::npos || (!f.empty() && f.front() == '/')) {
      return core::Error{"column 'file': must be a name inside the frames folder, got '" +
                         std::string(f.substr(0, 40)) + "'"};
    }
    t.file = std::string(f);
  }
  return t;
}

}  // namespace

std::string nav_sample_problem(const core::NavSample& s) {
  std::ostringstream e;
  const double lat = core::rad2deg(s.position.lat_rad), lon = core::rad2deg(s.position.lon_rad);
  if (!(std::abs(lat) <= 90.0))
    e << "lat_deg " << lat << " outside [-90, 90]";
  else if (!(std::abs(lon) <= 180.0))
    e << "lon_deg " << lon << " outside [-180, 180]";
  else if (!(s.position.alt_m >= kMinAltM && s.position.alt_m <= kMaxAltM)) {
    e << "alt_m " << s.position.alt_m << " outside [" << kMinAltM << ", " << kMaxAltM << "]";
  } else if (s.vel_ned_mps && !(s.vel_ned_mps->cwiseAbs().maxCoeff() <= kMaxSpeedMps)) {
    e << "velocity component beyond " << kMaxSpeedMps << " m/s";
  }
  return e.str();
}

std::string attitude_sample_problem(const core::AttitudeSample& s) {
  std::ostringstream e;
  if (!s.q_BN.coeffs().allFinite() || s.q_BN.norm() < 1e-6) {
    e << "attitude is not a finite rotation";
  } else if (s.body_rates_rps &&
             !(core::rad2deg(s.body_rates_rps->cwiseAbs().maxCoeff()) <= kMaxRateDps)) {
    e << "body rate beyond " << kMaxRateDps << " deg/s";
  }
  return e.str();
}

namespace {

core::Result<core::NavSample> nav_row(const RowView& v) {
  core::NavSample s;
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(lat, v.num("lat_deg", -90.0, 90.0));
  AOTRACK_TRY(lon, v.num("lon_deg", -180.0, 180.0));
  AOTRACK_TRY(alt, v.num("alt_m", kMinAltM, kMaxAltM));
  AOTRACK_TRY(vel, v.opt_vec3({"vn_mps", "ve_mps", "vd_mps"}, kMaxSpeedMps));
  AOTRACK_TRY(fix, v.opt_i64("fix", 0, 255));
  s.utc_ns = utc;
  s.position = core::Geodetic::from_deg(lat, lon, alt);
  s.vel_ned_mps = vel;
  if (fix) s.fix = static_cast<core::FixType>(*fix);
  return s;
}

core::Result<core::AttitudeSample> attitude_row(const RowView& v) {
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(roll, v.num("roll_deg", -180.0, 180.0));
  AOTRACK_TRY(pitch, v.num("pitch_deg", -90.0, 90.0));
  AOTRACK_TRY(yaw, v.num("yaw_deg", -1.0e6, 1.0e6));
  AOTRACK_TRY(rates, v.opt_vec3({"p_dps", "q_dps", "r_dps"}, kMaxRateDps, core::deg2rad(1.0)));
  core::AttitudeSample s = core::AttitudeSample::from_euler(
      utc, core::EulerZYX::from_deg(roll, pitch, core::wrap_180(yaw)));
  s.body_rates_rps = rates;
  return s;
}

core::Result<OwnshipTruthRow> ownship_row(const RowView& v) {
  OwnshipTruthRow r;
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(lat, v.num("lat_deg", -90.0, 90.0));
  AOTRACK_TRY(lon, v.num("lon_deg", -180.0, 180.0));
  AOTRACK_TRY(alt, v.num("alt_m", kMinAltM, kMaxAltM));
  AOTRACK_TRY(roll, v.num("roll_deg", -180.0, 180.0));
  AOTRACK_TRY(pitch, v.num("pitch_deg", -90.0, 90.0));
  AOTRACK_TRY(yaw, v.num("yaw_deg", -1.0e6, 1.0e6));
  AOTRACK_TRY(vel, v.opt_vec3({"vn_mps", "ve_mps", "vd_mps"}, kMaxSpeedMps));
  r.utc_ns = utc;
  r.position = core::Geodetic::from_deg(lat, lon, alt);
  r.attitude = core::EulerZYX::from_deg(roll, pitch, core::wrap_180(yaw));
  r.vel_ned_mps = vel;
  return r;
}

core::Result<IntruderTruthRow> intruder_row(const RowView& v) {
  IntruderTruthRow r;
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(id, v.text("id"));
  AOTRACK_TRY(lat, v.num("lat_deg", -90.0, 90.0));
  AOTRACK_TRY(lon, v.num("lon_deg", -180.0, 180.0));
  AOTRACK_TRY(alt, v.num("alt_m", kMinAltM, kMaxAltM));
  AOTRACK_TRY(span, v.num("wingspan_m", 0.0, 1000.0));
  AOTRACK_TRY(vel, v.opt_vec3({"vn_mps", "ve_mps", "vd_mps"}, kMaxSpeedMps));
  r.utc_ns = utc;
  r.id = id;
  r.position = core::Geodetic::from_deg(lat, lon, alt);
  r.wingspan_m = span;
  r.vel_ned_mps = vel;
  return r;
}

constexpr double kMaxPx = 1.0e7;

core::Result<FlareTruthRow> flare_row(const RowView& v) {
  FlareTruthRow r;
  AOTRACK_TRY(idx, v.i64("frame_index", 0, kMaxIndex));
  AOTRACK_TRY(cam, v.text("camera"));
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(alpha, v.num("alpha_true_deg", 0.0, 180.0));
  AOTRACK_TRY(off, v.num("sun_off_axis_deg", 0.0, 180.0));
  AOTRACK_TRY(in_image, v.boolean("sun_in_image"));
  AOTRACK_TRY(su, v.opt_num("sun_u_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(sv, v.opt_num("sun_v_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(n, v.i64("ghost_count", 0, 100000));
  AOTRACK_TRY(vis, v.opt_num("sun_visible", 0.0, 1.0));
  if (su.has_value() != sv.has_value()) {
    return core::Error{"columns 'sun_u_px', 'sun_v_px': give both or neither"};
  }
  r.frame_index = idx;
  r.camera = cam;
  r.utc_ns = utc;
  r.alpha_true_rad = core::wrap_line_angle(core::deg2rad(alpha));
  r.sun_off_axis_rad = core::deg2rad(off);
  r.sun_in_image = in_image;
  if (su) r.sun_px = Eigen::Vector2d(*su, *sv);
  r.ghost_count = static_cast<int>(n);
  r.sun_visible = vis;
  return r;
}

core::Result<FlareGhostTruthRow> ghost_row(const RowView& v) {
  FlareGhostTruthRow r;
  AOTRACK_TRY(idx, v.i64("frame_index", 0, kMaxIndex));
  AOTRACK_TRY(cam, v.text("camera"));
  AOTRACK_TRY(g, v.i64("ghost", 0, 100000));
  AOTRACK_TRY(u, v.num("u_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(vv, v.num("v_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(rad, v.num("radius_px", 0.0, kMaxPx));
  AOTRACK_TRY(m, v.opt_num("magnification", -1.0e3, 1.0e3));
  AOTRACK_TRY(inten, v.opt_num("intensity", 0.0, 1.0e3));
  r.frame_index = idx;
  r.camera = cam;
  r.ghost = static_cast<int>(g);
  r.centre_px = {u, vv};
  r.radius_px = rad;
  r.magnification = m;
  r.intensity = inten;
  return r;
}

core::Result<VisibilityTruthRow> visibility_row(const RowView& v) {
  VisibilityTruthRow r;
  AOTRACK_TRY(idx, v.i64("frame_index", 0, kMaxIndex));
  AOTRACK_TRY(cam, v.text("camera"));
  AOTRACK_TRY(utc, v.i64("utc_ns", kI64Min, kI64Max));
  AOTRACK_TRY(id, v.text("intruder_id"));
  AOTRACK_TRY(u, v.num("u_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(vv, v.num("v_px", -kMaxPx, kMaxPx));
  AOTRACK_TRY(in_view, v.boolean("in_view"));
  AOTRACK_TRY(range, v.num("range_m", 0.0, 1.0e8));
  AOTRACK_TRY(occ, v.opt_boolean("occluded"));
  AOTRACK_TRY(span, v.opt_num("wingspan_px", 0.0, kMaxPx));
  r.frame_index = idx;
  r.camera = cam;
  r.utc_ns = utc;
  r.intruder_id = id;
  r.pixel = {u, vv};
  r.in_view = in_view;
  r.range_m = range;
  r.occluded = occ;
  r.wingspan_px = span;
  return r;
}

std::optional<core::Diagnostic> strictly_increasing_frames(const core::FrameTimestamp& a,
                                                           int prev_line,
                                                           const core::FrameTimestamp& b) {
  if (b.frame_index <= a.frame_index) {
    return core::Diagnostic{core::Severity::kError,
                            {},
                            0,
                            "column 'frame_index': " + std::to_string(b.frame_index) +
                                " not greater than " + std::to_string(a.frame_index) + " on line " +
                                std::to_string(prev_line)};
  }
  if (b.utc_ns <= a.utc_ns) {
    return core::Diagnostic{core::Severity::kError,
                            {},
                            0,
                            "column 'utc_ns': time not increasing (" + std::to_string(b.utc_ns) +
                                " after " + std::to_string(a.utc_ns) + " on line " +
                                std::to_string(prev_line) + ")"};
  }
  return std::nullopt;
}

}  // namespace

// ---- parse_* (text) ----

core::Result<CsvTable<core::FrameTimestamp>> parse_timestamps_csv(std::string text,
                                                                  std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<core::FrameTimestamp>(reader, {"frame_index", "utc_ns"}, {"file"},
                                          timestamp_row, strictly_increasing_frames);
}

core::Result<CsvTable<core::NavSample>> parse_nav_csv(std::string text, std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<core::NavSample>(reader, {"utc_ns", "lat_deg", "lon_deg", "alt_m"},
                                     {"vn_mps", "ve_mps", "vd_mps", "fix"}, nav_row,
                                     warn_time_order<core::NavSample>);
}

core::Result<CsvTable<core::AttitudeSample>> parse_attitude_csv(std::string text,
                                                                std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<core::AttitudeSample>(reader, {"utc_ns", "roll_deg", "pitch_deg", "yaw_deg"},
                                          {"p_dps", "q_dps", "r_dps"}, attitude_row,
                                          warn_time_order<core::AttitudeSample>);
}

core::Result<CsvTable<OwnshipTruthRow>> parse_ownship_truth_csv(std::string text,
                                                                std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<OwnshipTruthRow>(
      reader, {"utc_ns", "lat_deg", "lon_deg", "alt_m", "roll_deg", "pitch_deg", "yaw_deg"},
      {"vn_mps", "ve_mps", "vd_mps"}, ownship_row, warn_time_order<OwnshipTruthRow>);
}

core::Result<CsvTable<IntruderTruthRow>> parse_intruders_truth_csv(std::string text,
                                                                   std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<IntruderTruthRow>(
      reader, {"utc_ns", "id", "lat_deg", "lon_deg", "alt_m", "wingspan_m"},
      {"vn_mps", "ve_mps", "vd_mps"}, intruder_row, OrderFn<IntruderTruthRow>{});
}

core::Result<CsvTable<FlareTruthRow>> parse_flare_truth_csv(std::string text, std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<FlareTruthRow>(
      reader,
      {"frame_index", "camera", "utc_ns", "alpha_true_deg", "sun_off_axis_deg", "sun_in_image",
       "sun_u_px", "sun_v_px", "ghost_count"},
      {"sun_visible"}, flare_row, OrderFn<FlareTruthRow>{});
}

core::Result<CsvTable<FlareGhostTruthRow>> parse_flare_ghosts_truth_csv(std::string text,
                                                                        std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<FlareGhostTruthRow>(
      reader, {"frame_index", "camera", "ghost", "u_px", "v_px", "radius_px"},
      {"magnification", "intensity"}, ghost_row, OrderFn<FlareGhostTruthRow>{});
}

core::Result<CsvTable<VisibilityTruthRow>> parse_visibility_truth_csv(std::string text,
                                                                      std::string name) {
  auto reader = core::CsvReader::from_string(std::move(text), std::move(name));
  return read_table<VisibilityTruthRow>(
      reader,
      {"frame_index", "camera", "utc_ns", "intruder_id", "u_px", "v_px", "in_view", "range_m"},
      {"occluded", "wingspan_px"}, visibility_row, OrderFn<VisibilityTruthRow>{});
}

// ---- read_* (files) ----

namespace {
template <typename Row>
core::Result<CsvTable<Row>> read_via(const std::filesystem::path& file,
                                     core::Result<CsvTable<Row>> (*parse)(std::string,
                                                                          std::string)) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return core::Error{file.string() + ": cannot open for reading"};
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return core::Error{file.string() + ": read error"};
  return parse(std::move(text), file.string());
}
}  // namespace

core::Result<CsvTable<core::FrameTimestamp>> read_timestamps_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_timestamps_csv);
}
core::Result<CsvTable<core::NavSample>> read_nav_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_nav_csv);
}
core::Result<CsvTable<core::AttitudeSample>> read_attitude_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_attitude_csv);
}
core::Result<CsvTable<OwnshipTruthRow>> read_ownship_truth_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_ownship_truth_csv);
}
core::Result<CsvTable<IntruderTruthRow>> read_intruders_truth_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_intruders_truth_csv);
}
core::Result<CsvTable<FlareTruthRow>> read_flare_truth_csv(const std::filesystem::path& f) {
  return read_via(f, &parse_flare_truth_csv);
}
core::Result<CsvTable<FlareGhostTruthRow>> read_flare_ghosts_truth_csv(
    const std::filesystem::path& f) {
  return read_via(f, &parse_flare_ghosts_truth_csv);
}
core::Result<CsvTable<VisibilityTruthRow>> read_visibility_truth_csv(
    const std::filesystem::path& f) {
  return read_via(f, &parse_visibility_truth_csv);
}

}  // namespace aotrack::sequence
