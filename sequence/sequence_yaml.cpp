#include "sequence/sequence_yaml.h"

#include <fstream>
#include <set>
#include <sstream>

#include "config/camera_yaml.h"
#include "config/yaml_reader.h"
#include "core/csv.h"

namespace aotrack::sequence {

using core::Error;
using core::Result;

namespace {

namespace fs = std::filesystem;

core::Result<core::FramesSpec> parse_frames(const YAML::Node& node, const std::string& file,
                                            const std::string& key) {
  config::YamlMap m(node, file, key);
  AOTRACK_CHECK(m.require_map());
  m.allow({"type", "path", "timestamps", "pattern"});
  core::FramesSpec f;
  AOTRACK_TRY(type, m.choice("type", {"images", "video"}));
  f.kind = type == "images" ? core::FramesKind::kImages : core::FramesKind::kVideo;
  AOTRACK_TRY(path, m.text("path"));
  if (path.empty()) return m.error("path", "expected a non-empty path");
  f.path = path;
  AOTRACK_TRY(ts, m.opt_text("timestamps"));
  if (ts) f.timestamps = *ts;
  AOTRACK_TRY(pattern, m.opt_text("pattern"));
  if (pattern) {
    if (f.kind != core::FramesKind::kImages) {
      return m.error("pattern", "only for type: images");
    }
    if (!sequence::valid_frame_pattern(*pattern)) {
      return m.error("pattern",
                     "expected a file name with one {index} or {index:0N} (N 1..12), "
                     "got '" +
                         *pattern + "'");
    }
    f.pattern = *pattern;
  }
  AOTRACK_CHECK(m.finish());
  return f;
}

core::Result<core::CameraSpec> parse_camera_entry(const YAML::Node& node, const std::string& file,
                                                  const std::string& key,
                                                  const fs::path& base_dir) {
  config::YamlMap m(node, file, key);
  AOTRACK_CHECK(m.require_map());
  m.allow({"id", "description", "file", "intrinsics", "mount_deg", "frames"});
  core::CameraSpec c;
  AOTRACK_TRY(id, m.text("id"));
  if (!core::valid_camera_id(id)) {
    return m.error("id", "expected [A-Za-z0-9_-]+ (at most 64), got '" + id + "'");
  }
  const bool has_file = m.has("file");
  const bool has_intrinsics = m.has("intrinsics");
  if (has_file == has_intrinsics) {
    return m.error("", "give either 'file' (a camera file) or 'intrinsics' and 'mount_deg'");
  }
  if (has_file) {
    AOTRACK_TRY(cam_file, m.text("file"));
    const fs::path p = sequence::resolve_path(base_dir, cam_file);
    auto loaded = config::load_camera_yaml(p);
    if (!loaded) {
      return config::yaml_error(file, m.get("file"), m.path("file"),
                                "camera file failed to load: " + loaded.error().message);
    }
    c = *loaded;
    c.source_file = cam_file;
  } else {
    AOTRACK_TRY(k,
                    config::parse_intrinsics_node(m.get("intrinsics"), file, m.path("intrinsics")));
    c.intrinsics = k;
    if (!m.has("mount_deg")) {
      return m.error("mount_deg",
                     "missing, expected {roll, pitch, yaw} (required with inline "
                     "intrinsics)");
    }
  }
  c.id = id;
  if (m.has("mount_deg")) {
    AOTRACK_TRY(mount, config::parse_mount_node(m.get("mount_deg"), file, m.path("mount_deg")));
    c.mount = mount;
  }
  AOTRACK_TRY(desc, m.opt_text("description"));
  if (desc) c.description = *desc;
  if (!m.has("frames")) return m.error("frames", "missing, expected {type, path}");
  AOTRACK_TRY(frames, parse_frames(m.get("frames"), file, m.path("frames")));
  c.frames = frames;
  AOTRACK_CHECK(m.finish());
  return c;
}

core::Result<sequence::SequenceDescription> sequence_from_root(const YAML::Node& root,
                                                               const std::string& file,
                                                               const fs::path& base_dir) {
  config::YamlMap m(root, file, "");
  AOTRACK_CHECK(m.require_map());
  m.allow({"format_version", "name", "description", "start_utc", "cameras", "nav", "attitude",
           "dtm", "flat_ground_height_m", "truth"});
  sequence::SequenceDescription d;
  AOTRACK_TRY(version, m.integer("format_version", sequence::kSequenceFormatVersion,
                                     sequence::kSequenceFormatVersion));
  d.format_version = static_cast<int>(version);
  AOTRACK_TRY(name, m.text("name"));
  if (name.empty()) return m.error("name", "expected a non-empty name");
  d.name = name;
  AOTRACK_TRY(desc, m.opt_text("description"));
  d.description = desc.value_or("");
  AOTRACK_TRY(start, m.text("start_utc"));
  auto t = core::parse_utc(start);
  if (!t) {
    return m.error("start_utc",
                   "expected an ISO-8601 time with zone, e.g. "
                   "2022-08-25T14:27:28Z: " +
                       t.error().message);
  }
  d.start_utc = *t;

  if (m.has("cameras")) {
    const YAML::Node cams = m.get("cameras");
    if (!cams.IsSequence()) return m.error("cameras", "expected a list of cameras");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const std::string key = "cameras[" + std::to_string(i) + "]";
      AOTRACK_TRY(cam, parse_camera_entry(cams[i], file, key, base_dir));
      if (!ids.insert(cam.id).second) {
        return config::yaml_error(file, cams[i], key + ".id",
                                  "camera id '" + cam.id + "' appears twice");
      }
      d.cameras.push_back(std::move(cam));
    }
  }

  if (m.has("nav")) {
    config::YamlMap n(m.get("nav"), file, "nav");
    AOTRACK_CHECK(n.require_map());
    n.allow({"file", "altitude_reference", "max_gap_s", "description"});
    sequence::NavSourceSpec s;
    AOTRACK_TRY(f, n.opt_text("file"));
    if (f) s.file = *f;
    AOTRACK_TRY(ref, n.choice("altitude_reference", {"ellipsoid", "msl"}));
    s.altitude_reference =
        ref == "ellipsoid" ? core::AltitudeReference::kEllipsoid : core::AltitudeReference::kMsl;
    AOTRACK_TRY(gap, n.opt_number("max_gap_s", 1e-6, 3600.0));
    if (gap) s.max_gap_s = *gap;
    AOTRACK_TRY(nd, n.opt_text("description"));
    s.description = nd.value_or("");
    AOTRACK_CHECK(n.finish());
    d.nav = s;
  }
  if (m.has("attitude")) {
    config::YamlMap a(m.get("attitude"), file, "attitude");
    AOTRACK_CHECK(a.require_map());
    a.allow({"file", "max_gap_s", "description"});
    sequence::AttitudeSourceSpec s;
    AOTRACK_TRY(f, a.opt_text("file"));
    if (f) s.file = *f;
    AOTRACK_TRY(gap, a.opt_number("max_gap_s", 1e-6, 3600.0));
    if (gap) s.max_gap_s = *gap;
    AOTRACK_TRY(ad, a.opt_text("description"));
    s.description = ad.value_or("");
    AOTRACK_CHECK(a.finish());
    d.attitude = s;
  }
  AOTRACK_TRY(dtm, m.opt_text("dtm"));
  if (dtm) d.dtm = *dtm;
  AOTRACK_TRY(ground, m.opt_number("flat_ground_height_m", -500.0, 9000.0));
  d.flat_ground_height_m = ground;
  if (m.has("truth")) {
    config::YamlMap tr(m.get("truth"), file, "truth");
    AOTRACK_CHECK(tr.require_map());
    tr.allow({"ownship", "intruders", "flare", "flare_ghosts", "visibility", "sky_mask", "boxes"});
    auto path_of = [&](const char* k, fs::path& out) -> core::Status {
      auto v = tr.opt_text(k);
      if (!v) return v.error();
      if (*v) out = **v;
      return core::ok_status();
    };
    AOTRACK_CHECK(path_of("ownship", d.truth.ownship));
    AOTRACK_CHECK(path_of("intruders", d.truth.intruders));
    AOTRACK_CHECK(path_of("flare", d.truth.flare));
    AOTRACK_CHECK(path_of("flare_ghosts", d.truth.flare_ghosts));
    AOTRACK_CHECK(path_of("visibility", d.truth.visibility));
    AOTRACK_CHECK(path_of("sky_mask", d.truth.sky_mask));
    AOTRACK_CHECK(path_of("boxes", d.truth.boxes));
    AOTRACK_CHECK(tr.finish());
  }
  AOTRACK_CHECK(m.finish());
  return d;
}

std::string num(double v) { return core::format_csv_double(v); }

}  // namespace

core::Result<sequence::SequenceDescription> parse_sequence_yaml(const std::string& text,
                                                                const std::string& name,
                                                                const fs::path& base_dir) {
  AOTRACK_TRY(root, config::parse_yaml_text(text, name));
  try {
    return sequence_from_root(root, name, base_dir);
  } catch (const YAML::Exception& e) {
    return core::Error{name + ": YAML error: " + e.msg};
  }
}

core::Result<sequence::SequenceDescription> load_sequence_yaml(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return core::Error{file.string() + ": cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_sequence_yaml(ss.str(), file.string(), file.parent_path());
}

std::string validate_sequence_description(const sequence::SequenceDescription& d) {
  std::ostringstream e;
  if (d.format_version != sequence::kSequenceFormatVersion) {
    e << "format_version " << d.format_version << " is not " << sequence::kSequenceFormatVersion
      << "\n";
  }
  if (d.name.empty()) e << "name is empty\n";
  std::set<std::string> ids;
  for (const auto& c : d.cameras) {
    if (!core::valid_camera_id(c.id)) e << "camera id '" << c.id << "' is not [A-Za-z0-9_-]+\n";
    if (!ids.insert(c.id).second) e << "camera id '" << c.id << "' appears twice\n";
    const std::string k = c.intrinsics.validate();
    if (!k.empty()) e << "camera '" << c.id << "': " << k << "\n";
    if (!c.frames) {
      e << "camera '" << c.id << "': no frames location\n";
    } else {
      if (c.frames->path.empty()) e << "camera '" << c.id << "': empty frames path\n";
      if (c.frames->kind == core::FramesKind::kImages &&
          !sequence::valid_frame_pattern(c.frames->pattern)) {
        e << "camera '" << c.id << "': bad frame pattern '" << c.frames->pattern << "'\n";
      }
    }
  }
  if (d.nav && !(d.nav->max_gap_s > 0 && d.nav->max_gap_s <= 3600)) {
    e << "nav.max_gap_s outside (0, 3600]\n";
  }
  if (d.attitude && !(d.attitude->max_gap_s > 0 && d.attitude->max_gap_s <= 3600)) {
    e << "attitude.max_gap_s outside (0, 3600]\n";
  }
  std::string s = e.str();
  if (!s.empty()) s.pop_back();
  return s;
}

std::string sequence_yaml_string(const sequence::SequenceDescription& d) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << d.format_version;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << d.name;
  if (!d.description.empty()) {
    out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << d.description;
  }
  out << YAML::Key << "start_utc" << YAML::Value << YAML::DoubleQuoted
      << core::format_utc(d.start_utc);
  if (!d.cameras.empty()) {
    out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : d.cameras) {
      out << YAML::BeginMap;
      out << YAML::Key << "id" << YAML::Value << c.id;
      if (!c.description.empty()) {
        out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << c.description;
      }
      out << YAML::Key << "intrinsics" << YAML::Value;
      config::emit_intrinsics(out, c.intrinsics);
      out << YAML::Key << "mount_deg" << YAML::Value;
      config::emit_mount(out, c.mount);
      if (c.frames) {
        out << YAML::Key << "frames" << YAML::Value << YAML::BeginMap;
        out << YAML::Key << "type" << YAML::Value << core::to_string(c.frames->kind);
        out << YAML::Key << "path" << YAML::Value << YAML::DoubleQuoted
            << c.frames->path.generic_string();
        if (!c.frames->timestamps.empty()) {
          out << YAML::Key << "timestamps" << YAML::Value << YAML::DoubleQuoted
              << c.frames->timestamps.generic_string();
        }
        if (c.frames->kind == core::FramesKind::kImages) {
          out << YAML::Key << "pattern" << YAML::Value << YAML::DoubleQuoted << c.frames->pattern;
        }
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (d.nav) {
    out << YAML::Key << "nav" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << d.nav->file.generic_string();
    out << YAML::Key << "altitude_reference" << YAML::Value
        << core::to_string(d.nav->altitude_reference);
    out << YAML::Key << "max_gap_s" << YAML::Value << num(d.nav->max_gap_s);
    if (!d.nav->description.empty()) {
      out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << d.nav->description;
    }
    out << YAML::EndMap;
  }
  if (d.attitude) {
    out << YAML::Key << "attitude" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted
        << d.attitude->file.generic_string();
    out << YAML::Key << "max_gap_s" << YAML::Value << num(d.attitude->max_gap_s);
    if (!d.attitude->description.empty()) {
      out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted
          << d.attitude->description;
    }
    out << YAML::EndMap;
  }
  if (!d.dtm.empty()) {
    out << YAML::Key << "dtm" << YAML::Value << YAML::DoubleQuoted << d.dtm.generic_string();
  }
  if (d.flat_ground_height_m) {
    out << YAML::Key << "flat_ground_height_m" << YAML::Value << num(*d.flat_ground_height_m);
  }
  if (d.truth.any()) {
    out << YAML::Key << "truth" << YAML::Value << YAML::BeginMap;
    auto put = [&](const char* k, const fs::path& p) {
      if (!p.empty())
        out << YAML::Key << k << YAML::Value << YAML::DoubleQuoted << p.generic_string();
    };
    put("ownship", d.truth.ownship);
    put("intruders", d.truth.intruders);
    put("flare", d.truth.flare);
    put("flare_ghosts", d.truth.flare_ghosts);
    put("visibility", d.truth.visibility);
    put("sky_mask", d.truth.sky_mask);
    put("boxes", d.truth.boxes);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return "# aotrack sequence, format in docs/sequence-format.md\n" + std::string(out.c_str()) +
         "\n";
}

core::Status save_sequence_yaml(const sequence::SequenceDescription& desc, const fs::path& file) {
  const std::string problems = validate_sequence_description(desc);
  if (!problems.empty()) return core::Error{file.string() + ": sequence not saved: " + problems};
  std::ofstream out(file, std::ios::binary);
  if (!out) return core::Error{file.string() + ": cannot open for writing"};
  out << sequence_yaml_string(desc);
  out.close();
  if (!out) return core::Error{file.string() + ": write error"};
  return core::ok_status();
}

}  // namespace aotrack::sequence
