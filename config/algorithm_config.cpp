#include "config/algorithm_config.h"

#include <climits>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <type_traits>

#include "config/daemon_config.h"
#include "core/csv.h"
#include "detectors/detector_params_fields.h"
#include "flare/flare_config_fields.h"
#include "tracking/tracking_config_fields.h"

namespace aotrack::config {
namespace {

template <class T>
concept FieldStruct = std::is_class_v<T>;

std::string shown_scalar(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsMap() ? "a mapping" : n.IsSequence() ? "a list" : "nothing";
}

std::optional<double> scalar_number(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  auto v = core::parse_csv_double(n.Scalar(), "");
  return v ? std::optional<double>(*v) : std::nullopt;
}

std::optional<std::int64_t> scalar_integer(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  auto v = core::parse_csv_int64(n.Scalar(), "");
  return v ? std::optional<std::int64_t>(*v) : std::nullopt;
}

template <class E>
std::vector<std::string> choice_names(E e) {
  std::vector<std::string> names;
  for (const auto& [value, name] : field_choices(e)) names.emplace_back(name);
  return names;
}

// Reads the keys a YAML mapping has into the fields of one struct. The first error stops it.
// Remembers the node of every key it read (by dotted path) so that validate()'s messages can
// name the line.
class FieldReader {
 public:
  FieldReader(const YamlMap& map, std::map<std::string, YAML::Node>& nodes,
              std::optional<core::Error>& error)
      : map_(map), nodes_(nodes), error_(error) {}

  template <class T>
  void operator()(const char* key, T& field) {
    map_.allow({key});
    if (error_) return;
    const YAML::Node n = map_.get(key);
    const std::string path = map_.path(key);
    if (!n.IsDefined()) return;  // left out: the default
    if (n.IsNull()) {  // named at its key: an empty value's mark is where the next token is
      YAML::Node at = n;
      for (const auto& kv : map_.node()) {
        if (kv.first.IsScalar() && kv.first.Scalar() == key) at = kv.first;
      }
      return fail(
          yaml_error(map_.file(), at, path, "no value (leave the key out for its default)"));
    }
    nodes_[path] = n;
    if constexpr (std::is_same_v<T, bool>) {
      auto b = map_.boolean(key);
      if (!b) return fail(b.error());
      field = *b;
    } else if constexpr (std::is_same_v<T, double>) {
      auto v = scalar_number(n);
      if (!v)
        return fail(yaml_error(map_.file(), n, path, "expected a number, got " + shown_scalar(n)));
      field = *v;
    } else if constexpr (std::is_same_v<T, int>) {
      auto v = scalar_integer(n);
      if (!v) {
        return fail(
            yaml_error(map_.file(), n, path, "expected an integer, got " + shown_scalar(n)));
      }
      if (*v < INT_MIN || *v > INT_MAX) {
        return fail(
            yaml_error(map_.file(), n, path,
                       "expected an integer in [-2147483648, 2147483647], got " + shown_scalar(n)));
      }
      field = static_cast<int>(*v);
    } else if constexpr (std::is_enum_v<T>) {
      auto name = map_.choice(key, choice_names(field));
      if (!name) return fail(name.error());
      for (const auto& [value, text] : field_choices(field)) {
        if (*name == text) field = value;
      }
    } else {
      static_assert(FieldStruct<T>, "a field is a bool, double, int, enum or struct");
      YamlMap sub(n, map_.file(), path);
      if (auto s = sub.require_map(); !s) return fail(s.error());
      visit_fields(field, FieldReader(sub, nodes_, error_));
      if (error_) return;
      if (auto s = sub.finish(); !s) fail(s.error());
    }
  }

 private:
  void fail(core::Error e) { error_ = std::move(e); }

  const YamlMap& map_;
  std::map<std::string, YAML::Node>& nodes_;
  std::optional<core::Error>& error_;
};

// Writes the fields of one struct as entries of the emitter's open map.
class FieldEmitter {
 public:
  explicit FieldEmitter(YAML::Emitter& e) : e_(e) {}

  template <class T>
  void operator()(const char* key, const T& field) {
    e_ << YAML::Key << key << YAML::Value;
    if constexpr (std::is_same_v<T, bool>) {
      e_ << field;
    } else if constexpr (std::is_same_v<T, double>) {
      e_ << core::format_csv_double(field);
    } else if constexpr (std::is_same_v<T, int>) {
      e_ << field;
    } else if constexpr (std::is_enum_v<T>) {
      e_ << enum_name(field);
    } else {
      e_ << YAML::BeginMap;
      visit_fields(field, FieldEmitter(e_));
      e_ << YAML::EndMap;
    }
  }

  template <class E>
  static std::string enum_name(E e) {
    for (const auto& [value, name] : field_choices(e)) {
      if (value == e) return name;
    }
    return "?";
  }

 private:
  YAML::Emitter& e_;
};

// Collects a row per leaf field: dotted key, type, default.
class RowCollector {
 public:
  RowCollector(std::string prefix, std::vector<ParameterRow>& rows)
      : prefix_(std::move(prefix)), rows_(rows) {}

  template <class T>
  void operator()(const char* key, const T& field) {
    const std::string path = prefix_ + "." + key;
    if constexpr (std::is_same_v<T, bool>) {
      rows_.push_back({path, "bool", field ? "true" : "false"});
    } else if constexpr (std::is_same_v<T, double>) {
      rows_.push_back({path, "number", core::format_csv_double(field)});
    } else if constexpr (std::is_same_v<T, int>) {
      rows_.push_back({path, "integer", std::to_string(field)});
    } else if constexpr (std::is_enum_v<T>) {
      std::string type;
      for (const auto& name : choice_names(field)) type += (type.empty() ? "" : " \\| ") + name;
      rows_.push_back({path, type, FieldEmitter::enum_name(field)});
    } else {
      visit_fields(field, RowCollector(path, rows_));
    }
  }

 private:
  std::string prefix_;
  std::vector<ParameterRow>& rows_;
};

// Reads the section `key` of `root` into `value` (absent: unchanged).
template <class T>
core::Status read_section(const YamlMap& root, const std::string& key, T& value,
                          std::map<std::string, YAML::Node>& nodes) {
  if (!root.has(key)) return core::ok_status();
  YamlMap m(root.get(key), root.file(), root.path(key));
  if (auto s = m.require_map(); !s) return s;
  nodes[m.key()] = m.node();
  std::optional<core::Error> error;
  visit_fields(value, FieldReader(m, nodes, error));
  if (error) return *error;
  return m.finish();
}

// validate()'s messages ("key: 5 outside [0, 1]", "key = 9 must not exceed ...") as errors
// naming the file, the line of the key (of its section when the file does not set it) and the
// dotted key under `section`.
core::Status located(const std::vector<std::string>& problems, const std::string& section,
                     const YamlMap& root, const std::map<std::string, YAML::Node>& nodes) {
  if (problems.empty()) return core::ok_status();
  std::vector<std::string> messages;
  for (const std::string& p : problems) {
    const std::size_t end = p.find_first_of(": ");
    const std::string key = p.substr(0, end);
    std::string text = p;
    if (end != std::string::npos && p.compare(end, 2, ": ") == 0) text = p.substr(end + 2);
    std::string path = section + "." + key;
    // TrackingConfig's fusion member is the file's top-level `fusion:` section.
    if (section == "tracking" && key.rfind("fusion.", 0) == 0) path = key;
    YAML::Node at = root.node();
    for (std::string k = path;;) {  // the key's node, else its nearest section's
      if (auto it = nodes.find(k); it != nodes.end()) {
        at = it->second;
        break;
      }
      const std::size_t dot = k.rfind('.');
      if (dot == std::string::npos) break;
      k.resize(dot);
    }
    messages.push_back(yaml_error(root.file(), at, path, text).message);
  }
  return core::Error{core::join_messages(messages, "\n")};
}

}  // namespace

core::Status read_algorithm_sections(const YamlMap& root, AlgorithmConfig& out) {
  std::map<std::string, YAML::Node> nodes;
  if (auto s = read_section(root, "flare", out.flare, nodes); !s) return s;
  if (root.has("detectors")) {
    YamlMap d(root.get("detectors"), root.file(), "detectors");
    if (auto s = d.require_map(); !s) return s;
    if (auto s = read_section(d, "morphological", out.detectors.morphological, nodes); !s) return s;
    if (auto s = read_section(d, "differencing", out.detectors.differencing, nodes); !s) return s;
    if (auto s = d.finish(); !s) return s;
  }
  if (auto s = read_section(root, "fusion", out.tracking.fusion, nodes); !s) return s;
  if (auto s = read_section(root, "tracking", out.tracking, nodes); !s) return s;
  if (auto s = located(out.flare.validate(), "flare", root, nodes); !s) return s;
  if (auto s =
          located(out.detectors.morphological.validate(), "detectors.morphological", root, nodes);
      !s) {
    return s;
  }
  if (auto s =
          located(out.detectors.differencing.validate(), "detectors.differencing", root, nodes);
      !s) {
    return s;
  }
  return located(out.tracking.validate(), "tracking", root, nodes);
}

core::Result<AlgorithmConfig> parse_algorithm_config(const std::string& text,
                                                     const std::string& name) {
  AOTRACK_TRY(doc, parse_yaml_text(text, name));
  YamlMap root(doc, name, "");
  if (doc.IsNull()) return AlgorithmConfig{};  // an empty file: every default
  AOTRACK_CHECK(root.require_map());
  AlgorithmConfig c;
  AOTRACK_CHECK(read_algorithm_sections(root, c));
  AOTRACK_CHECK(root.finish());
  return c;
}

core::Result<AlgorithmConfig> load_algorithm_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return core::Error{file.string() + ": cannot open the configuration file"};
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // A daemon configuration (it has cameras): loaded and validated whole, its algorithms taken.
  auto doc = parse_yaml_text(text, file.string());
  if (doc && doc->IsMap() && (*doc)["cameras"]) {
    auto daemon = parse_daemon_config(text, file.string(), file.parent_path());
    if (!daemon) return daemon.error();
    return daemon->algorithms;
  }
  return parse_algorithm_config(text, file.string());
}

void emit_algorithm_sections(YAML::Emitter& e, const AlgorithmConfig& c) {
  FieldEmitter fields(e);
  fields("flare", c.flare);
  e << YAML::Key << "detectors" << YAML::Value << YAML::BeginMap;
  fields("morphological", c.detectors.morphological);
  fields("differencing", c.detectors.differencing);
  e << YAML::EndMap;
  fields("fusion", c.tracking.fusion);
  fields("tracking", c.tracking);
}

std::vector<ParameterRow> algorithm_parameter_rows() {
  const AlgorithmConfig c;
  std::vector<ParameterRow> rows;
  visit_fields(c.flare, RowCollector("flare", rows));
  visit_fields(c.detectors.morphological, RowCollector("detectors.morphological", rows));
  visit_fields(c.detectors.differencing, RowCollector("detectors.differencing", rows));
  visit_fields(c.tracking.fusion, RowCollector("fusion", rows));
  visit_fields(c.tracking, RowCollector("tracking", rows));
  return rows;
}

std::string configuration_reference_markdown() {
  struct Section {
    const char* prefix;
    const char* title;
    const char* header;
  };
  static constexpr Section kSections[] = {
      {"flare.", "flare", "flare/flare_config.h"},
      {"detectors.morphological.", "detectors.morphological", "detectors/detector_params.h"},
      {"detectors.differencing.", "detectors.differencing", "detectors/detector_params.h"},
      {"fusion.", "fusion", "tracking/tracking_config.h (FusionConfig)"},
      {"tracking.", "tracking", "tracking/tracking_config.h"},
  };
  const std::vector<ParameterRow> rows = algorithm_parameter_rows();
  std::ostringstream md;
  md << "# Configuration reference\n\n"
        "<!-- Generated by `aotrack config reference > docs/configuration.md`; a test fails when "
        "this file and the code differ. -->\n\n"
        "One YAML file configures the daemon (`aotrack run --config FILE`). Its operational "
        "sections (`cameras`, `source`, `speed`, `camera_source`, `pipeline`, `meta`, `dtm`, "
        "`lens_flare_filter`, `differencing`, `outputs`, `status`, `log_level`) are documented "
        "where they are shipped, in `config/aotrack.yaml`.\n\n"
        "## Algorithm sections\n\n"
        "`flare:`, `detectors: {morphological:, differencing:}`, `fusion:` and `tracking:` set "
        "every parameter of the lens flare stage, the two detectors, the fusion stage and the "
        "tracker. The daemon's file, and a file given to `aotrack detect --config` or "
        "`aotrack eval suite --config` (one with only these sections, or a whole daemon "
        "configuration), take the same sections. A key left out keeps the default below; an "
        "unknown key, a value of the wrong type or out of range is an error naming the file, "
        "the line and the key. `aotrack config check FILE` validates a file and prints the "
        "effective values; `aotrack run` prints them at start-up. They need a restart: SIGHUP "
        "reloads only the keys `config/aotrack.yaml` marks tunable.\n\n"
        "Sizes in px are pixels of the frame the stage runs on, except the flare stage's `*_px` "
        "values, given at `flare.reference_width_px` and scaled with the image width (areas with "
        "its square). Nested keys are written as nested mappings:\n\n"
        "```yaml\n"
        "detectors:\n"
        "  morphological:\n"
        "    close_element: {shape: line_pair, width_px: 21, height_px: 21}\n"
        "tracking:\n"
        "  lifecycle: {confirm_m: 4, confirm_n: 6}\n"
        "```\n";
  for (const Section& s : kSections) {
    md << "\n### `" << s.title << ":`\n\nWhat each key means and its allowed range: `" << s.header
       << "`.\n\n| key | type | default |\n|---|---|---|\n";
    for (const ParameterRow& r : rows) {
      if (r.key.rfind(s.prefix, 0) != 0) continue;
      md << "| `" << r.key << "` | " << r.type << " | " << r.default_value << " |\n";
    }
  }
  return md.str();
}

}  // namespace aotrack::config
