#pragma once
// Every algorithm parameter as YAML: the `flare:`, `detectors: {morphological:, differencing:}`,
// `fusion:` and `tracking:` sections of a configuration file (the daemon's, or a file given to
// `aotrack detect --config` and `aotrack eval suite --config`). A section or key left out keeps
// its compiled-in default; unknown keys, values of the wrong type and values out of range
// (each struct's validate()) are errors naming the file, the line and the dotted key.
//
// The keys are the structs' own fields (visit_fields in flare/flare_config_fields.h,
// detectors/detector_params_fields.h, tracking/tracking_config_fields.h), so the loader, the
// effective configuration and the reference page (docs/configuration.md) cannot disagree.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "core/result.h"
#include "core/status.h"
#include "detectors/detector_params.h"
#include "flare/flare_config.h"
#include "tracking/tracking_config.h"

namespace aotrack::config {

struct DetectorsConfig {
  detectors::MorphologicalParams morphological;
  detectors::DifferencingParams differencing;
};

struct AlgorithmConfig {
  flare::FlareConfig flare;
  DetectorsConfig detectors;
  // Its `fusion` member is the file's top-level `fusion:` section (the fusion stage), the rest
  // the `tracking:` section.
  tracking::TrackingConfig tracking;
};

// The top-level keys this module reads.
inline constexpr const char* kAlgorithmSections[] = {"flare", "detectors", "fusion", "tracking"};

// Reads the algorithm sections present in `root` (a document's top-level mapping) into `out`,
// which keeps its values for whatever the file leaves out, then validates the result. Marks the
// sections as known to `root`; the caller calls root.finish().
core::Status read_algorithm_sections(const YamlMap& root, AlgorithmConfig& out);

// A file with only algorithm sections, or a daemon configuration (its other top-level keys are
// accepted and ignored here): `aotrack detect --config` and `aotrack eval suite --config`.
core::Result<AlgorithmConfig> load_algorithm_config(const std::filesystem::path& file);
core::Result<AlgorithmConfig> parse_algorithm_config(const std::string& text,
                                                     const std::string& name);

// The sections as YAML map entries of an open map (the effective configuration).
void emit_algorithm_sections(YAML::Emitter& e, const AlgorithmConfig& c);

// One row of the reference page: dotted key, type and default value.
struct ParameterRow {
  std::string key;
  std::string type;
  std::string default_value;
};
std::vector<ParameterRow> algorithm_parameter_rows();
// docs/configuration.md: the reference page, its tables generated from the defaults.
std::string configuration_reference_markdown();

}  // namespace aotrack::config
