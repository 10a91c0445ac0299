#pragma once
// Checked reading of YAML mappings into typed values, with errors that name the file, the line
// (from yaml-cpp's Mark, 1-based), the dotted key and what was expected:
//   "seq.yaml:12: key 'cameras[0].intrinsics.fx': expected a number > 0, got 'wide'".
// Unknown keys are errors (finish()). Any module's YAML loader may use it. Not thread-safe per
// object; distinct objects are independent.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/status.h"

namespace aotrack::config {

// 1-based line of a node, 0 when unknown (a null node has no mark).
int yaml_line(const YAML::Node& node);
// "file:line: key 'key': message".
core::Error yaml_error(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& message);

// Parses YAML text; a syntax error names the file and line. An empty document is a null node.
core::Result<YAML::Node> parse_yaml_text(const std::string& text, const std::string& name);
core::Result<YAML::Node> load_yaml_file(const std::string& file);

class YamlMap {
 public:
  // `key` is the dotted path of this node ("" for the document root).
  YamlMap(YAML::Node node, std::string file, std::string key);

  // Declares keys as allowed here even if never read (so finish() accepts and lists them).
  void allow(std::initializer_list<const char*> keys) const;
  // The node must be a mapping (an error otherwise).
  core::Status require_map() const;
  bool has(const std::string& k) const;
  YAML::Node get(const std::string& k) const;    // marks k as known
  std::string path(const std::string& k) const;  // dotted path of a child key

  // Typed values. Missing required keys are errors; missing optional keys give nullopt.
  core::Result<double> number(const std::string& k, double lo, double hi) const;
  core::Result<std::optional<double>> opt_number(const std::string& k, double lo, double hi) const;
  core::Result<std::int64_t> integer(const std::string& k, std::int64_t lo, std::int64_t hi) const;
  core::Result<std::optional<std::int64_t>> opt_integer(const std::string& k, std::int64_t lo,
                                                        std::int64_t hi) const;
  core::Result<std::string> text(const std::string& k) const;
  core::Result<std::optional<std::string>> opt_text(const std::string& k) const;
  core::Result<bool> boolean(const std::string& k) const;
  // One of `allowed` (listed in the message).
  core::Result<std::string> choice(const std::string& k,
                                   const std::vector<std::string>& allowed) const;
  core::Result<std::optional<std::string>> opt_choice(
      const std::string& k, const std::vector<std::string>& allowed) const;

  // Errors for keys never asked for (unknown keys), listing the allowed ones.
  core::Status finish() const;

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  core::Error error(const std::string& k, const std::string& message) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string key_;
  mutable std::set<std::string> known_;
};

}  // namespace aotrack::config
