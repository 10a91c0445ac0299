#pragma once
// Camera files (config/cameras/*.yaml): one camera's model and mount, usable on its own by the
// daemon and the tools, and referenced from sequence.yaml (`file:`). Layout in
// docs/sequence-format.md ("Camera description").
//
// Errors name the file, line (1-based, from the YAML parser), key, and what was expected
// ("nose.yaml:7: key 'intrinsics.fx': expected a number > 0, got 'abc'"). Unknown keys are
// errors. Thread-safe.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "core/camera_spec.h"
#include "core/result.h"
#include "core/status.h"

namespace aotrack::config {

// A camera file. frames must not be present (a camera file is not tied to a recording).
core::Result<core::CameraSpec> load_camera_yaml(const std::filesystem::path& file);
core::Result<core::CameraSpec> parse_camera_yaml(const std::string& text, const std::string& name);

// Writes id, description, intrinsics and mount_deg (not frames).
core::Status save_camera_yaml(const core::CameraSpec& camera, const std::filesystem::path& file);
std::string camera_yaml_string(const core::CameraSpec& camera);

// The YAML node parsers shared with sequence_yaml.cpp. `file` is used in messages, `key` is
// the dotted path of the node ("cameras[1].intrinsics").
core::Result<core::Intrinsics> parse_intrinsics_node(const YAML::Node& node,
                                                     const std::string& file,
                                                     const std::string& key);
core::Result<core::EulerZYX> parse_mount_node(const YAML::Node& node, const std::string& file,
                                              const std::string& key);
void emit_intrinsics(YAML::Emitter& out, const core::Intrinsics& k);
void emit_mount(YAML::Emitter& out, const core::EulerZYX& mount);

}  // namespace aotrack::config
