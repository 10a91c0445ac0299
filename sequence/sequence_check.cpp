#include "sequence/sequence_check.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/angles.h"
#include "core/meta_feed.h"
#include "sequence/frame_reader.h"
#include "sequence/image_header.h"
#include "sequence/sequence_csv.h"
#include "sequence/sequence_yaml.h"
#include "sequence/truth_boxes.h"

namespace aotrack::sequence {

namespace fs = std::filesystem;

std::int64_t SequenceCheck::error_count() const {
  return std::count_if(problems.begin(), problems.end(),
                       [](const auto& d) { return d.severity == core::Severity::kError; });
}
std::int64_t SequenceCheck::warning_count() const {
  return static_cast<std::int64_t>(problems.size()) - error_count();
}

StreamTiming stream_timing(const std::vector<core::UtcNs>& t_in, double max_gap_s) {
  StreamTiming s;
  s.count = static_cast<std::int64_t>(t_in.size());
  if (t_in.empty()) return s;
  std::vector<core::UtcNs> t = t_in;
  std::sort(t.begin(), t.end());
  s.first = t.front();
  s.last = t.back();
  s.duration_s = static_cast<double>(s.last - s.first) * 1e-9;
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = static_cast<double>(t[i] - t[i - 1]) * 1e-9;
    d.push_back(dt);
    s.max_interval_s = std::max(s.max_interval_s, dt);
    if (max_gap_s > 0 && dt > max_gap_s) ++s.gaps_over_limit;
  }
  if (!d.empty()) {
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    const double med = d[d.size() / 2];
    s.median_rate_hz = med > 0 ? 1.0 / med : 0.0;
  }
  return s;
}

namespace {

void add(SequenceCheck& c, core::Severity sev, const std::string& file, int line,
         const std::string& msg) {
  c.problems.push_back({sev, file, line, msg});
}

// Reader errors are "file:line: message" already; keep them as one error.
void add_error_text(SequenceCheck& c, const std::string& text) {
  c.problems.push_back({core::Severity::kError, {}, 0, text});
}

void add_warnings(SequenceCheck& c, const core::Diagnostics& w, int max_listed) {
  std::map<std::string, int> per_file;
  std::map<std::string, int> dropped;
  for (const auto& d : w) {
    if (++per_file[d.file] <= max_listed) {
      c.problems.push_back(d);
    } else {
      ++dropped[d.file];
    }
  }
  for (const auto& [f, n] : dropped) {
    add(c, core::Severity::kWarning, f, 0, std::to_string(n) + " more warnings not listed");
  }
}

// Frame intervals longer than gap_frame_periods median periods (and the largest).
void warn_frame_gaps(SequenceCheck& c, CameraCheck& cc, const CsvTable<core::FrameTimestamp>& table,
                     const std::string& file, const CheckOptions& opt) {
  if (table.rows.size() < 3 || cc.frames.median_rate_hz <= 0) return;
  const double period_s = 1.0 / cc.frames.median_rate_hz;
  const double limit_s = opt.gap_frame_periods * period_s;
  int listed = 0;
  for (std::size_t i = 1; i < table.rows.size(); ++i) {
    const double dt = static_cast<double>(table.rows[i].utc_ns - table.rows[i - 1].utc_ns) * 1e-9;
    if (dt <= limit_s) continue;
    ++cc.frame_gaps;
    if (++listed <= opt.max_listed_per_file) {
      std::ostringstream m;
      m << "gap of " << std::fixed << std::setprecision(3) << dt << " s (" << std::setprecision(0)
        << dt / period_s << " frame periods) before frame_index " << table.rows[i].frame_index
        << ": a real-time replay waits it out";
      add(c, core::Severity::kWarning, file, table.rows[i].line, m.str());
    }
  }
  if (cc.frame_gaps > opt.max_listed_per_file) {
    add(c, core::Severity::kWarning, file, 0, std::to_string(cc.frame_gaps) + " frame gaps in all");
  }
}

// Every image file's header (fast: no decoding): readable, complete, the camera's size. Returns
// the rows whose file is bad.
std::vector<bool> check_frame_headers(SequenceCheck& c, CameraCheck& cc, const FrameReader& reader,
                                      const CsvTable<core::FrameTimestamp>& table,
                                      const std::string& file, const CheckOptions& opt) {
  const core::Intrinsics& k = cc.spec.intrinsics;
  int listed = 0;
  std::error_code ec;
  std::vector<bool> bad(reader.size(), false);
  for (std::size_t i = 0; i < reader.size(); ++i) {
    const fs::path f = reader.file_of(i);
    if (!fs::is_regular_file(f, ec)) continue;  // reported as missing
    std::string problem;
    auto h = read_image_header(f);
    if (!h) {
      problem = h.error().message;
    } else if (!*h) {
      problem = f.string() + ": not a PNG, PGM/PPM, TIFF or JPEG file (unknown first bytes)";
    } else if ((*h)->width != k.width || (*h)->height != k.height) {
      problem = f.string() + ": frame is " + std::to_string((*h)->width) + "x" +
                std::to_string((*h)->height) + " (its header), camera '" + cc.id + "' is " +
                std::to_string(k.width) + "x" + std::to_string(k.height);
    } else if (auto s = check_image_complete(f, **h); !s) {
      problem = s.error().message;
    }
    if (problem.empty()) continue;
    bad[i] = true;
    ++cc.bad_frames;
    if (++listed <= opt.max_listed_per_file) {
      add(c, core::Severity::kError, file, table.rows[i].line,
          "frame_index " + std::to_string(table.rows[i].frame_index) + ": " + problem);
    }
  }
  if (cc.bad_frames > opt.max_listed_per_file) {
    add(c, core::Severity::kError, file, 0,
        std::to_string(cc.bad_frames) + " bad frame files in all");
  }
  return bad;
}

std::string type_text(const cv::Mat& m) {
  std::ostringstream s;
  s << (m.depth() == CV_16U ? "16-bit" : "8-bit") << " mono " << m.cols << "x" << m.rows;
  return s.str();
}

}  // namespace

SequenceCheck check_sequence(const fs::path& dir_in, const CheckOptions& opt) {
  SequenceCheck c;
  std::error_code ec;
  fs::path yaml = dir_in;
  if (fs::is_directory(dir_in, ec)) yaml = dir_in / "sequence.yaml";
  c.dir = yaml.parent_path();
  auto desc = sequence::load_sequence_yaml(yaml);
  if (!desc) {
    add_error_text(c, desc.error().message);
    return c;
  }
  c.description = *desc;
  const sequence::SequenceDescription& d = *c.description;
  auto resolve = [&](const fs::path& p) { return sequence::resolve_path(c.dir, p); };

  // Meta streams.
  std::vector<core::NavSample> nav;
  std::vector<core::AttitudeSample> att;
  if (d.nav) {
    auto n = sequence::read_nav_csv(resolve(d.nav->file));
    if (!n) {
      add_error_text(c, n.error().message);
    } else {
      add_warnings(c, n->warnings, opt.max_listed_per_file);
      nav = std::move(n->rows);
      if (nav.empty()) {
        add(c, core::Severity::kWarning, resolve(d.nav->file).string(), 0,
            "no nav samples: no frame has a position (no sun-based flare line, no sky mask)");
      }
      std::vector<core::UtcNs> t;
      for (const auto& s : nav) t.push_back(s.utc_ns);
      c.nav = stream_timing(t, d.nav->max_gap_s);
    }
  }
  if (d.attitude) {
    auto a = sequence::read_attitude_csv(resolve(d.attitude->file));
    if (!a) {
      add_error_text(c, a.error().message);
    } else {
      add_warnings(c, a->warnings, opt.max_listed_per_file);
      att = std::move(a->rows);
      if (att.empty()) {
        add(c, core::Severity::kWarning, resolve(d.attitude->file).string(), 0,
            "no attitude samples: no frame has an attitude (tracking falls back to the images' "
            "own rotation)");
      }
      std::vector<core::UtcNs> t;
      for (const auto& s : att) t.push_back(s.utc_ns);
      c.attitude = stream_timing(t, d.attitude->max_gap_s);
    }
  }
  core::MetaFeed feed(
      sequence::meta_feed_options(d.nav ? &*d.nav : nullptr, d.attitude ? &*d.attitude : nullptr));
  for (const auto& s : nav) feed.push_nav(s);
  for (const auto& s : att) feed.push_attitude(s);

  // Cameras.
  for (const auto& cam : d.cameras) {
    CameraCheck cc;
    cc.id = cam.id;
    cc.spec = cam;
    const fs::path ts_file = resolve(sequence::default_timestamps_path(*cam.frames));
    auto table = sequence::read_timestamps_csv(ts_file);
    if (!table) {
      add_error_text(c, "camera '" + cam.id + "': " + table.error().message);
      c.cameras.push_back(std::move(cc));
      continue;
    }
    add_warnings(c, table->warnings, opt.max_listed_per_file);
    std::vector<core::UtcNs> t;
    for (const auto& r : table->rows) t.push_back(r.utc_ns);
    cc.frames = stream_timing(t);
    if (table->rows.empty()) {
      add(c, core::Severity::kWarning, ts_file.string(), 0, "no frames listed");
    }
    warn_frame_gaps(c, cc, *table, ts_file.string(), opt);
    for (const auto& r : table->rows) {
      const core::FrameMeta m = feed.at(r.utc_ns);
      if (m.valid()) ++cc.frames_meta_valid;
      if (!m.nav_valid) ++cc.frames_nav_invalid;
      if (!m.attitude_valid) ++cc.frames_attitude_invalid;
      for (std::uint32_t bit = 1; bit <= core::kNoAttitude; bit <<= 1) {
        if (m.flags & bit) ++cc.meta_flag_counts[core::meta_flags_to_string(bit)];
      }
    }
    auto reader = FrameReader::open(c.dir, cam, table->rows);
    if (!reader) {
      add_error_text(c, reader.error().message);
      c.cameras.push_back(std::move(cc));
      continue;
    }
    std::vector<bool> bad_rows;
    if (cam.frames->kind == core::FramesKind::kImages) {
      int listed = 0;
      for (std::size_t i = 0; i < (*reader)->size(); ++i) {
        const fs::path f = (*reader)->file_of(i);
        if (!fs::is_regular_file(f, ec)) {
          ++cc.missing_files;
          if (++listed <= opt.max_listed_per_file) {
            add(c, core::Severity::kError, ts_file.string(), table->rows[i].line,
                "frame_index " + std::to_string(table->rows[i].frame_index) + ": frame file " +
                    f.string() + " missing");
          }
        }
      }
      if (cc.missing_files > opt.max_listed_per_file) {
        add(c, core::Severity::kError, ts_file.string(), 0,
            std::to_string(cc.missing_files) + " frame files missing in all");
      }
      bad_rows = check_frame_headers(c, cc, **reader, *table, ts_file.string(), opt);
    } else {
      cv::VideoCapture cap(resolve(cam.frames->path).string());
      const double n = cap.get(cv::CAP_PROP_FRAME_COUNT);
      if (!table->rows.empty() && n > 0 &&
          table->rows.back().frame_index >= static_cast<std::int64_t>(n)) {
        add(c, core::Severity::kError, ts_file.string(), table->rows.back().line,
            "frame_index " + std::to_string(table->rows.back().frame_index) +
                " beyond the video's " + std::to_string(static_cast<std::int64_t>(n)) + " frames");
      }
    }
    // Decode the first frame (or all).
    int decode_errors = 0;
    for (std::size_t i = 0; i < (*reader)->size(); ++i) {
      if (cam.frames->kind == core::FramesKind::kImages &&
          (!fs::is_regular_file((*reader)->file_of(i), ec) || bad_rows.at(i))) {
        continue;  // already reported
      }
      auto img = (*reader)->read(i);
      if (!img) {
        if (++decode_errors <= opt.max_listed_per_file) {
          add(c, core::Severity::kError, ts_file.string(), table->rows[i].line,
              img.error().message);
        }
      } else if (cc.first_frame_type.empty()) {
        cc.first_frame_type = type_text(*img);
      }
      if (!opt.decode_all_frames && !cc.first_frame_type.empty()) break;
      if (!opt.decode_all_frames && decode_errors > 0) break;
    }
    c.cameras.push_back(std::move(cc));
  }

  // Truth files.
  auto truth = [&](const char* what, const fs::path& p, auto reader_fn) {
    if (p.empty()) return;
    auto r = reader_fn(resolve(p));
    if (!r) {
      add_error_text(c, r.error().message);
      return;
    }
    add_warnings(c, r->warnings, opt.max_listed_per_file);
    c.truth_rows[what] = static_cast<std::int64_t>(r->rows.size());
  };
  truth("ownship", d.truth.ownship, &sequence::read_ownship_truth_csv);
  truth("intruders", d.truth.intruders, &sequence::read_intruders_truth_csv);
  truth("flare", d.truth.flare, &sequence::read_flare_truth_csv);
  truth("flare_ghosts", d.truth.flare_ghosts, &sequence::read_flare_ghosts_truth_csv);
  truth("visibility", d.truth.visibility, &sequence::read_visibility_truth_csv);
  if (!d.truth.sky_mask.empty()) {
    const fs::path p = resolve(d.truth.sky_mask);
    if (!fs::is_directory(p, ec)) {
      add(c, core::Severity::kError, (c.dir / "sequence.yaml").string(), 0,
          "truth.sky_mask folder " + p.string() + " missing");
    } else {
      std::int64_t n = 0;
      for (const auto& e : fs::recursive_directory_iterator(p, ec)) {
        if (e.is_regular_file()) ++n;
      }
      c.truth_rows["sky_mask"] = n;
    }
  }
  if (!d.truth.boxes.empty()) {
    auto boxes = read_box_labels(resolve(d.truth.boxes));
    if (!boxes) {
      add_error_text(c, boxes.error().message);
    } else {
      c.truth_rows["boxes"] = static_cast<std::int64_t>(boxes->size());
    }
  }
  if (!d.dtm.empty() && !fs::exists(resolve(d.dtm), ec)) {
    add(c, core::Severity::kError, (c.dir / "sequence.yaml").string(), 0,
        "dtm " + resolve(d.dtm).string() + " missing");
  }
  return c;
}

namespace {

std::string fmt(double v, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

void timing_line(std::ostringstream& o, const StreamTiming& t, bool gaps) {
  o << t.count << " samples";
  if (t.count > 0) {
    o << ", " << core::format_utc(t.first) << " .. " << core::format_utc(t.last) << " ("
      << fmt(t.duration_s, 1) << " s)";
  }
  if (t.count > 1) {
    o << ", " << fmt(t.median_rate_hz, 2) << " Hz median, max interval " << fmt(t.max_interval_s, 3)
      << " s";
  }
  if (gaps) o << ", " << t.gaps_over_limit << " gaps over max_gap_s";
  o << "\n";
}

}  // namespace

std::string format_sequence_check(const SequenceCheck& c) {
  std::ostringstream o;
  if (c.description) {
    const auto& d = *c.description;
    o << "sequence " << d.name << " (format " << d.format_version << ") in " << c.dir.string()
      << "\n";
    if (!d.description.empty()) o << "  " << d.description << "\n";
    o << "start_utc " << core::format_utc(d.start_utc) << "\n";
    o << "cameras: " << c.cameras.size() << "\n";
    for (const auto& cam : c.cameras) {
      const auto& k = cam.spec.intrinsics;
      const double hfov = core::rad2deg(2.0 * std::atan((k.width / 2.0) / k.fx));
      o << "  " << cam.id << ": " << k.width << "x" << k.height << ", HFOV " << fmt(hfov, 1)
        << " deg, mount roll/pitch/yaw " << fmt(core::rad2deg(cam.spec.mount.roll), 1) << "/"
        << fmt(core::rad2deg(cam.spec.mount.pitch), 1) << "/"
        << fmt(core::rad2deg(cam.spec.mount.yaw), 1) << " deg, "
        << core::to_string(cam.spec.frames->kind) << " " << cam.spec.frames->path.string() << "\n";
      o << "    frames: ";
      timing_line(o, cam.frames, false);
      if (!cam.first_frame_type.empty()) o << "    first frame: " << cam.first_frame_type << "\n";
      if (cam.missing_files > 0) o << "    missing frame files: " << cam.missing_files << "\n";
      if (cam.bad_frames > 0) o << "    bad frame files: " << cam.bad_frames << "\n";
      if (cam.frame_gaps > 0) o << "    frame gaps: " << cam.frame_gaps << "\n";
      if (cam.frames.count > 0) {
        o << "    meta at frame time: " << cam.frames_meta_valid << " of " << cam.frames.count
          << " frames valid (" << fmt(100.0 * cam.frames_meta_valid / cam.frames.count, 1)
          << " %), nav invalid " << cam.frames_nav_invalid << ", attitude invalid "
          << cam.frames_attitude_invalid;
        for (const auto& [f, n] : cam.meta_flag_counts) o << ", " << f << " " << n;
        o << "\n";
      }
    }
    if (d.nav) {
      o << "nav (" << d.nav->file.string() << ", altitude "
        << core::to_string(d.nav->altitude_reference) << ", max_gap_s " << fmt(d.nav->max_gap_s, 3)
        << "): ";
      if (c.nav)
        timing_line(o, *c.nav, true);
      else
        o << "unreadable\n";
    } else {
      o << "nav: none\n";
    }
    if (d.attitude) {
      o << "attitude (" << d.attitude->file.string() << ", max_gap_s "
        << fmt(d.attitude->max_gap_s, 3) << "): ";
      if (c.attitude)
        timing_line(o, *c.attitude, true);
      else
        o << "unreadable\n";
    } else {
      o << "attitude: none\n";
    }
    if (!d.dtm.empty()) o << "dtm: " << d.dtm.string() << "\n";
    o << "truth:";
    if (c.truth_rows.empty()) o << " none";
    for (const auto& [k, n] : c.truth_rows) o << " " << k << " (" << n << ")";
    o << "\n";
  }
  o << "problems: " << c.error_count() << " errors, " << c.warning_count() << " warnings\n";
  for (const auto& p : c.problems) {
    o << "  "
      << (p.file.empty() && p.line == 0
              ? std::string(p.severity == core::Severity::kError ? "error: " : "warning: ") +
                    p.message
              : p.to_string())
      << "\n";
  }
  return o.str();
}

}  // namespace aotrack::sequence
