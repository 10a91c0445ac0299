#include "config/daemon_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "config/camera_yaml.h"
#include "config/net_address.h"
#include "config/yaml_reader.h"

namespace aotrack::config {

core::Result<SourceConfig> parse_source(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string kind = colon == std::string::npos ? text : text.substr(0, colon);
  const std::string where = colon == std::string::npos ? "" : text.substr(colon + 1);
  SourceConfig s;
  if (kind == "replay") {
    s.kind = SourceKind::kReplay;
  } else if (kind == "v4l2") {
    s.kind = SourceKind::kV4l2;
  } else if (kind == "aravis") {
    s.kind = SourceKind::kAravis;
  } else {
    return core::Error{"source '" + text +
                       "': expected replay:DIR, v4l2:/dev/videoN or aravis:NAME"};
  }
  if (where.empty()) return core::Error{"source '" + text + "': missing the part after ':'"};
  s.location = where;
  return s;
}

core::Result<double> parse_speed(const std::string& text) {
  if (text == "realtime") return 1.0;
  if (text == "max") return 0.0;
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v) && v > 0 && v <= 1000) return v;
  } catch (const std::exception&) {
  }
  return core::Error{"speed '" + text + "': expected realtime, max or a factor in (0, 1000]"};
}

core::Result<DaemonConfig> parse_daemon_config(const std::string& text, const std::string& name,
                                               const std::filesystem::path& base_dir) {
  AOTRACK_TRY(doc, parse_yaml_text(text, name));
  YamlMap root(doc, name, "");
  AOTRACK_CHECK(root.require_map());
  DaemonConfig c;
  c.file = name;

  // cameras: [{id, file}]
  const YAML::Node cams = root.get("cameras");
  if (!cams || !cams.IsSequence() || cams.size() == 0) {
    return yaml_error(name, cams ? cams : doc, "cameras", "expected a non-empty list of cameras");
  }
  for (std::size_t i = 0; i < cams.size(); ++i) {
    YamlMap m(cams[i], name, "cameras[" + std::to_string(i) + "]");
    AOTRACK_CHECK(m.require_map());
    DaemonCamera cam;
    AOTRACK_TRY(id, m.text("id"));
    AOTRACK_TRY(file, m.text("file"));
    AOTRACK_CHECK(m.finish());
    cam.id = id;
    cam.file =
        std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : base_dir / file;
    auto spec = load_camera_yaml(cam.file);
    if (!spec) return yaml_error(name, m.get("file"), m.path("file"), spec.error().message);
    cam.spec = *spec;
    cam.spec.id = id;
    for (const auto& other : c.cameras) {
      if (other.id == id) return m.error("id", "duplicate camera id '" + id + "'");
    }
    c.cameras.push_back(std::move(cam));
  }

  AOTRACK_TRY(source, root.opt_text("source"));
  if (source) {
    auto s = parse_source(*source);
    if (!s) return root.error("source", s.error().message);
    c.source = *s;
  }
  AOTRACK_TRY(speed, root.opt_text("speed"));
  if (speed) {
    auto v = parse_speed(*speed);
    if (!v) return root.error("speed", v.error().message);
    if (!c.source) c.source = SourceConfig{};
    c.source->speed = *v;
  }

  if (root.has("camera_source")) {
    YamlMap m(root.get("camera_source"), name, "camera_source");
    AOTRACK_CHECK(m.require_map());
    LiveCameraConfig& lc = c.camera_source;
    AOTRACK_TRY(width, m.opt_integer("width", 0, 65535));
    AOTRACK_TRY(height, m.opt_integer("height", 0, 65535));
    AOTRACK_TRY(roi_x, m.opt_integer("roi_x", 0, 65535));
    AOTRACK_TRY(roi_y, m.opt_integer("roi_y", 0, 65535));
    AOTRACK_TRY(format, m.opt_choice("pixel_format",
                                     {"auto", "GREY", "Y16", "YUYV", "MJPG", "Mono8", "Mono16"}));
    AOTRACK_TRY(rate, m.opt_number("frame_rate_hz", 0.1, 1000));
    AOTRACK_TRY(exposure, m.opt_number("exposure_us", 0, 10e6));
    AOTRACK_TRY(gain, m.opt_number("gain_db", -100, 100));
    AOTRACK_TRY(buffers, m.opt_integer("buffers", 2, 32));
    AOTRACK_TRY(reconnect, m.opt_integer("reconnect_ms", 10, 600000));
    AOTRACK_TRY(packet, m.opt_integer("packet_size", 0, 9000));
    if (m.has("fake_interface")) {
      AOTRACK_TRY(fake, m.boolean("fake_interface"));
      lc.fake_interface = fake;
    }
    AOTRACK_CHECK(m.finish());
    if (width) lc.width = static_cast<int>(*width);
    if (height) lc.height = static_cast<int>(*height);
    if (roi_x) lc.roi_x = static_cast<int>(*roi_x);
    if (roi_y) lc.roi_y = static_cast<int>(*roi_y);
    if (format) lc.pixel_format = *format;
    if (rate) lc.frame_rate_hz = *rate;
    if (exposure) lc.exposure_us = *exposure;
    if (gain) lc.gain_db = *gain;
    if (buffers) lc.buffers = static_cast<int>(*buffers);
    if (reconnect) lc.reconnect_ms = static_cast<int>(*reconnect);
    if (packet) lc.packet_size = static_cast<int>(*packet);
    if (packet && lc.packet_size != 0 && lc.packet_size < 576) {
      return m.error("packet_size", "must be 0 (negotiate) or in [576, 9000]");
    }
  }

  if (root.has("pipeline")) {
    YamlMap p(root.get("pipeline"), name, "pipeline");
    AOTRACK_CHECK(p.require_map());
    runtime::PipelineConfig& pc = c.pipeline;
    AOTRACK_TRY(threads, p.opt_integer("threads", 1, 256));
    AOTRACK_TRY(in_flight, p.opt_integer("max_in_flight", 1, 64));
    AOTRACK_TRY(queue, p.opt_integer("input_queue_capacity", 1, 1024));
    AOTRACK_TRY(deadline, p.opt_number("deadline_ms", 1, 60000));
    AOTRACK_TRY(slack, p.opt_number("degrade_slack_ms", 0, 60000));
    AOTRACK_TRY(policy, p.opt_choice("drop_policy", {"drop_oldest", "drop_newest"}));
    AOTRACK_CHECK(p.finish());
    if (threads) pc.threads = static_cast<int>(*threads);
    if (in_flight) pc.max_in_flight = static_cast<int>(*in_flight);
    if (queue) pc.input_queue_capacity = static_cast<int>(*queue);
    if (deadline) pc.deadline_ns = static_cast<std::int64_t>(*deadline * 1e6);
    if (slack) pc.degrade_slack_ns = static_cast<std::int64_t>(*slack * 1e6);
    if (policy) {
      pc.drop_policy = *policy == "drop_newest" ? runtime::DropPolicy::kDropNewest
                                                : runtime::DropPolicy::kDropOldest;
    }
    if (pc.degrade_slack_ns > pc.deadline_ns) {
      return p.error("degrade_slack_ms", "must not exceed deadline_ms");
    }
  }

  if (root.has("meta")) {
    YamlMap m(root.get("meta"), name, "meta");
    AOTRACK_CHECK(m.require_map());
    AOTRACK_TRY(bind, m.opt_text("bind_address"));
    AOTRACK_TRY(nmea, m.opt_integer("nmea_udp_port", 1, 65535));
    AOTRACK_TRY(att, m.opt_integer("attitude_udp_port", 1, 65535));
    AOTRACK_TRY(age, m.opt_number("max_age_s", 0.01, 60));
    AOTRACK_TRY(offset, m.opt_number("max_time_offset_s", 0.01, 86400));
    AOTRACK_CHECK(m.finish());
    if (bind) {
      if (const std::string e = check_ipv4_literal(*bind); !e.empty()) {
        return m.error("bind_address", e);
      }
      c.meta.bind_address = *bind;
    }
    if (nmea) c.meta.nmea_port = static_cast<int>(*nmea);
    if (att) c.meta.attitude_port = static_cast<int>(*att);
    if (age) c.meta.max_age_s = *age;
    if (offset) c.meta.max_time_offset_s = *offset;
  }

  AOTRACK_TRY(dtm, root.opt_text("dtm"));
  if (dtm) {
    c.dtm =
        std::filesystem::path(*dtm).is_absolute() ? std::filesystem::path(*dtm) : base_dir / *dtm;
  }
  if (root.has("lens_flare_filter")) {
    AOTRACK_TRY(lff, root.boolean("lens_flare_filter"));
    c.lens_flare_filter = lff;
  }
  if (root.has("differencing")) {
    AOTRACK_TRY(d, root.boolean("differencing"));
    c.differencing = d;
  }

  if (root.has("outputs")) {
    YamlMap o(root.get("outputs"), name, "outputs");
    AOTRACK_CHECK(o.require_map());
    AOTRACK_TRY(tracks, o.opt_text("tracks_file"));
    AOTRACK_TRY(udp, o.opt_text("tracks_udp"));
    AOTRACK_TRY(preview, o.opt_text("preview_dir"));
    AOTRACK_TRY(every, o.opt_integer("preview_every_n", 1, 100000));
    AOTRACK_CHECK(o.finish());
    if (tracks) c.outputs.tracks_file = *tracks;
    if (udp) {
      if (auto hp = parse_host_port(*udp); !hp) return o.error("tracks_udp", hp.error().message);
      c.outputs.udp_address = *udp;
    }
    if (preview) c.outputs.preview_dir = *preview;
    if (every) c.outputs.preview_every_n = static_cast<int>(*every);
  }

  if (root.has("status")) {
    YamlMap s(root.get("status"), name, "status");
    AOTRACK_CHECK(s.require_map());
    if (s.has("enabled")) {
      AOTRACK_TRY(en, s.boolean("enabled"));
      c.status.enabled = en;
    }
    AOTRACK_TRY(bind, s.opt_text("bind_address"));
    AOTRACK_TRY(port, s.opt_integer("port", 0, 65535));
    AOTRACK_TRY(fps, s.opt_number("preview_fps", 0.0, 30.0));
    AOTRACK_TRY(width, s.opt_integer("preview_width", 160, 4096));
    AOTRACK_TRY(quality, s.opt_integer("preview_jpeg_quality", 10, 100));
    AOTRACK_CHECK(s.finish());
    if (fps) c.status.preview_fps = *fps;
    if (width) c.status.preview_width = static_cast<int>(*width);
    if (quality) c.status.preview_jpeg_quality = static_cast<int>(*quality);
    if (bind) {
      if (const std::string e = check_ip_literal(*bind); !e.empty()) {
        return s.error("bind_address", e);
      }
      c.status.bind_address = *bind;
    }
    if (port) c.status.port = static_cast<int>(*port);
  }
  AOTRACK_TRY(level, root.opt_choice("log_level", {"trace", "debug", "info", "warn", "error"}));
  if (level) c.log_level = *level;
  AOTRACK_CHECK(read_algorithm_sections(root, c.algorithms));
  AOTRACK_CHECK(root.finish());
  if (const std::string e = c.pipeline.validate(); !e.empty()) {
    return core::Error{name + ": pipeline: " + e};
  }
  return c;
}

core::Result<DaemonConfig> load_daemon_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return core::Error{file.string() + ": cannot open the configuration file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_daemon_config(ss.str(), file.string(), file.parent_path());
}

std::string daemon_config_yaml(const DaemonConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const auto& cam : c.cameras) {
    e << YAML::BeginMap << YAML::Key << "id" << YAML::Value << cam.id << YAML::Key << "file"
      << YAML::Value << cam.file.string() << YAML::Key << "size" << YAML::Value << YAML::Flow
      << YAML::BeginSeq << cam.spec.intrinsics.width << cam.spec.intrinsics.height << YAML::EndSeq
      << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (c.source) {
    static constexpr const char* kKinds[] = {"replay", "v4l2", "aravis"};
    e << YAML::Key << "source" << YAML::Value
      << std::string(kKinds[static_cast<int>(c.source->kind)]) + ":" + c.source->location;
    e << YAML::Key << "speed" << YAML::Value
      << (c.source->speed == 0 ? std::string("max") : std::to_string(c.source->speed));
  }
  const auto& lc = c.camera_source;
  e << YAML::Key << "camera_source" << YAML::Value << YAML::BeginMap    //
    << YAML::Key << "width" << YAML::Value << lc.width                  //
    << YAML::Key << "height" << YAML::Value << lc.height                //
    << YAML::Key << "roi_x" << YAML::Value << lc.roi_x                  //
    << YAML::Key << "roi_y" << YAML::Value << lc.roi_y                  //
    << YAML::Key << "pixel_format" << YAML::Value << lc.pixel_format    //
    << YAML::Key << "frame_rate_hz" << YAML::Value << lc.frame_rate_hz  //
    << YAML::Key << "exposure_us" << YAML::Value << lc.exposure_us      //
    << YAML::Key << "gain_db" << YAML::Value
    << (lc.gain_db ? std::to_string(*lc.gain_db) : std::string("unchanged"))  //
    << YAML::Key << "buffers" << YAML::Value << lc.buffers                    //
    << YAML::Key << "reconnect_ms" << YAML::Value << lc.reconnect_ms          //
    << YAML::Key << "packet_size" << YAML::Value << lc.packet_size            //
    << YAML::Key << "fake_interface" << YAML::Value << lc.fake_interface << YAML::EndMap;
  const auto& p = c.pipeline;
  e << YAML::Key << "pipeline" << YAML::Value << YAML::BeginMap                      //
    << YAML::Key << "threads" << YAML::Value << p.threads                            //
    << YAML::Key << "max_in_flight" << YAML::Value << p.max_in_flight                //
    << YAML::Key << "input_queue_capacity" << YAML::Value << p.input_queue_capacity  //
    << YAML::Key << "deadline_ms" << YAML::Value << p.deadline_ns / 1e6              //
    << YAML::Key << "degrade_slack_ms" << YAML::Value << p.degrade_slack_ns / 1e6    //
    << YAML::Key << "drop_policy" << YAML::Value
    << (p.drop_policy == runtime::DropPolicy::kDropNewest ? "drop_newest" : "drop_oldest")
    << YAML::EndMap;
  e << YAML::Key << "meta" << YAML::Value << YAML::BeginMap                     //
    << YAML::Key << "bind_address" << YAML::Value << c.meta.bind_address        //
    << YAML::Key << "nmea_udp_port" << YAML::Value << c.meta.nmea_port          //
    << YAML::Key << "attitude_udp_port" << YAML::Value << c.meta.attitude_port  //
    << YAML::Key << "max_age_s" << YAML::Value << c.meta.max_age_s              //
    << YAML::Key << "max_time_offset_s" << YAML::Value << c.meta.max_time_offset_s << YAML::EndMap;
  e << YAML::Key << "dtm" << YAML::Value << (c.dtm ? c.dtm->string() : std::string("none"));
  e << YAML::Key << "lens_flare_filter" << YAML::Value << c.lens_flare_filter;
  e << YAML::Key << "differencing" << YAML::Value << c.differencing;
  e << YAML::Key << "outputs" << YAML::Value << YAML::BeginMap << YAML::Key << "tracks_file"
    << YAML::Value << (c.outputs.tracks_file ? c.outputs.tracks_file->string() : "none")
    << YAML::Key << "tracks_udp" << YAML::Value << c.outputs.udp_address.value_or("none")
    << YAML::Key << "preview_dir" << YAML::Value
    << (c.outputs.preview_dir ? c.outputs.preview_dir->string() : "none") << YAML::Key
    << "preview_every_n" << YAML::Value << c.outputs.preview_every_n << YAML::EndMap;
  e << YAML::Key << "status" << YAML::Value << YAML::BeginMap << YAML::Key << "enabled"
    << YAML::Value << c.status.enabled << YAML::Key << "bind_address" << YAML::Value
    << c.status.bind_address << YAML::Key << "port" << YAML::Value << c.status.port << YAML::Key
    << "preview_fps" << YAML::Value << c.status.preview_fps << YAML::Key << "preview_width"
    << YAML::Value << c.status.preview_width << YAML::Key << "preview_jpeg_quality" << YAML::Value
    << c.status.preview_jpeg_quality << YAML::EndMap;
  e << YAML::Key << "log_level" << YAML::Value << c.log_level;
  emit_algorithm_sections(e, c.algorithms);
  e << YAML::EndMap;
  return e.c_str();
}

}  // namespace aotrack::config
