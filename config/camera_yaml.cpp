#include "config/camera_yaml.h"

#include <cmath>
#include <fstream>

#include "config/yaml_reader.h"
#include "core/angles.h"
#include "core/csv.h"

namespace aotrack::config {

using core::Error;
using core::Result;

Result<core::Intrinsics> parse_intrinsics_node(const YAML::Node& node, const std::string& file,
                                               const std::string& key) {
  YamlMap m(node, file, key);
  AOTRACK_CHECK(m.require_map());
  m.allow({"width", "height", "fx", "fy", "hfov_deg", "cx", "cy", "distortion"});
  core::Intrinsics k;
  AOTRACK_TRY(w, m.integer("width", 1, 65536));
  AOTRACK_TRY(h, m.integer("height", 1, 65536));
  k.width = static_cast<int>(w);
  k.height = static_cast<int>(h);
  AOTRACK_TRY(hfov, m.opt_number("hfov_deg", 1e-3, 179.0));
  if (hfov) {
    if (m.has("fx") || m.has("fy")) {
      return m.error("hfov_deg", "give either hfov_deg or fx/fy, not both");
    }
    k.fx = k.fy = (k.width / 2.0) / std::tan(core::deg2rad(*hfov) / 2.0);
  } else {
    AOTRACK_TRY(fx, m.number("fx", 1e-3, 1e7));
    AOTRACK_TRY(fy, m.opt_number("fy", 1e-3, 1e7));
    k.fx = fx;
    k.fy = fy.value_or(fx);
  }
  AOTRACK_TRY(cx, m.opt_number("cx", -0.5 * k.width, 1.5 * k.width));
  AOTRACK_TRY(cy, m.opt_number("cy", -0.5 * k.height, 1.5 * k.height));
  k.cx = cx.value_or((k.width - 1) / 2.0);
  k.cy = cy.value_or((k.height - 1) / 2.0);
  if (m.has("distortion")) {
    YamlMap d(m.get("distortion"), file, m.path("distortion"));
    AOTRACK_CHECK(d.require_map());
    d.allow({"k1", "k2", "p1", "p2", "k3"});
    AOTRACK_TRY(k1, d.opt_number("k1", -1e3, 1e3));
    AOTRACK_TRY(k2, d.opt_number("k2", -1e3, 1e3));
    AOTRACK_TRY(p1, d.opt_number("p1", -1e3, 1e3));
    AOTRACK_TRY(p2, d.opt_number("p2", -1e3, 1e3));
    AOTRACK_TRY(k3, d.opt_number("k3", -1e3, 1e3));
    k.distortion = {k1.value_or(0), k2.value_or(0), p1.value_or(0), p2.value_or(0), k3.value_or(0)};
    AOTRACK_CHECK(d.finish());
  }
  AOTRACK_CHECK(m.finish());
  const std::string problems = k.validate();
  if (!problems.empty()) return yaml_error(file, node, key, problems);
  return k;
}

Result<core::EulerZYX> parse_mount_node(const YAML::Node& node, const std::string& file,
                                        const std::string& key) {
  YamlMap m(node, file, key);
  AOTRACK_CHECK(m.require_map());
  m.allow({"roll", "pitch", "yaw"});
  AOTRACK_TRY(roll, m.opt_number("roll", -180.0, 180.0));
  AOTRACK_TRY(pitch, m.opt_number("pitch", -90.0, 90.0));
  AOTRACK_TRY(yaw, m.opt_number("yaw", -180.0, 180.0));
  AOTRACK_CHECK(m.finish());
  return core::EulerZYX::from_deg(roll.value_or(0), pitch.value_or(0), yaw.value_or(0));
}

namespace {

Result<core::CameraSpec> camera_from_root(const YAML::Node& root, const std::string& name) {
  YamlMap m(root, name, "");
  AOTRACK_CHECK(m.require_map());
  m.allow({"id", "description", "intrinsics", "mount_deg"});
  if (m.node()["frames"].IsDefined()) {
    return m.error("frames", "not allowed in a camera file (frames belong to a sequence)");
  }
  core::CameraSpec c;
  AOTRACK_TRY(id, m.opt_text("id"));
  if (id) {
    if (!core::valid_camera_id(*id)) {
      return m.error("id", "expected [A-Za-z0-9_-]+ (at most 64), got '" + *id + "'");
    }
    c.id = *id;
  }
  AOTRACK_TRY(desc, m.opt_text("description"));
  c.description = desc.value_or("");
  if (!m.has("intrinsics")) return m.error("intrinsics", "missing, expected a mapping");
  AOTRACK_TRY(k, parse_intrinsics_node(m.get("intrinsics"), name, "intrinsics"));
  c.intrinsics = k;
  if (!m.has("mount_deg")) return m.error("mount_deg", "missing, expected {roll, pitch, yaw}");
  AOTRACK_TRY(mount, parse_mount_node(m.get("mount_deg"), name, "mount_deg"));
  c.mount = mount;
  AOTRACK_CHECK(m.finish());
  return c;
}

}  // namespace

Result<core::CameraSpec> parse_camera_yaml(const std::string& text, const std::string& name) {
  AOTRACK_TRY(root, parse_yaml_text(text, name));
  try {
    return camera_from_root(root, name);
  } catch (const YAML::Exception& e) {
    return Error{name + ": YAML error: " + e.msg};
  }
}

Result<core::CameraSpec> load_camera_yaml(const std::filesystem::path& file) {
  AOTRACK_TRY(root, load_yaml_file(file.string()));
  try {
    auto c = camera_from_root(root, file.string());
    if (c) c->source_file = file;
    return c;
  } catch (const YAML::Exception& e) {
    return Error{file.string() + ": YAML error: " + e.msg};
  }
}

namespace {
std::string num(double v) { return core::format_csv_double(v); }
}  // namespace

void emit_intrinsics(YAML::Emitter& out, const core::Intrinsics& k) {
  out << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << k.width;
  out << YAML::Key << "height" << YAML::Value << k.height;
  out << YAML::Key << "fx" << YAML::Value << num(k.fx);
  out << YAML::Key << "fy" << YAML::Value << num(k.fy);
  out << YAML::Key << "cx" << YAML::Value << num(k.cx);
  out << YAML::Key << "cy" << YAML::Value << num(k.cy);
  out << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "k1" << YAML::Value << num(k.distortion.k1);
  out << YAML::Key << "k2" << YAML::Value << num(k.distortion.k2);
  out << YAML::Key << "p1" << YAML::Value << num(k.distortion.p1);
  out << YAML::Key << "p2" << YAML::Value << num(k.distortion.p2);
  out << YAML::Key << "k3" << YAML::Value << num(k.distortion.k3);
  out << YAML::EndMap;
  out << YAML::EndMap;
}

void emit_mount(YAML::Emitter& out, const core::EulerZYX& mount) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "roll" << YAML::Value << num(core::rad2deg(mount.roll));
  out << YAML::Key << "pitch" << YAML::Value << num(core::rad2deg(mount.pitch));
  out << YAML::Key << "yaw" << YAML::Value << num(core::rad2deg(mount.yaw));
  out << YAML::EndMap;
}

std::string camera_yaml_string(const core::CameraSpec& camera) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  if (!camera.id.empty()) out << YAML::Key << "id" << YAML::Value << camera.id;
  if (!camera.description.empty()) {
    out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << camera.description;
  }
  out << YAML::Key << "intrinsics" << YAML::Value;
  emit_intrinsics(out, camera.intrinsics);
  out << YAML::Key << "mount_deg" << YAML::Value;
  emit_mount(out, camera.mount);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

core::Status save_camera_yaml(const core::CameraSpec& camera, const std::filesystem::path& file) {
  const std::string problems = camera.intrinsics.validate();
  if (!problems.empty()) return Error{file.string() + ": camera not saved: " + problems};
  std::ofstream out(file, std::ios::binary);
  if (!out) return Error{file.string() + ": cannot open for writing"};
  out << camera_yaml_string(camera);
  out.close();
  if (!out) return Error{file.string() + ": write error"};
  return core::ok_status();
}

}  // namespace aotrack::config
