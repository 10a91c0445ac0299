#include "config/yaml_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/csv.h"

namespace aotrack::config {

using core::Error;
using core::Result;

int yaml_line(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

Error yaml_error(const std::string& file, const YAML::Node& node, const std::string& key,
                 const std::string& message) {
  std::string s = file;
  const int line = yaml_line(node);
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
  }
  s += ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  s += message;
  return Error{s};
}

namespace {

// yaml-cpp keeps both entries of a repeated key and answers lookups with the first, so a second
// `dtm:` further down a file would be ignored in silence: an error naming both lines instead.
std::optional<Error> find_duplicate_key(const YAML::Node& node, const std::string& name,
                                        const std::string& path, int depth) {
  if (depth > 64) return std::nullopt;  // deeper nesting is not ours to check
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (auto e =
              find_duplicate_key(node[i], name, path + "[" + std::to_string(i) + "]", depth + 1)) {
        return e;
      }
    }
  } else if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;
      const std::string key = kv.first.Scalar();
      const std::string dotted = path.empty() ? key : path + "." + key;
      const int line = yaml_line(kv.first);
      const auto [it, fresh] = first_line.emplace(key, line);
      if (!fresh) {
        return yaml_error(name, kv.first, dotted,
                          "duplicate key (first at line " + std::to_string(it->second) + ")");
      }
      if (auto e = find_duplicate_key(kv.second, name, dotted, depth + 1)) return e;
    }
  }
  return std::nullopt;
}

}  // namespace

Result<YAML::Node> parse_yaml_text(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (auto e = find_duplicate_key(root, name, "", 0)) return *e;
    return root;
  } catch (const YAML::Exception& e) {
    std::string s = name;
    if (e.mark.line >= 0) s += ":" + std::to_string(e.mark.line + 1);
    return Error{s + ": YAML syntax error: " + e.msg};
  }
}

Result<YAML::Node> load_yaml_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file + ": cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_yaml_text(ss.str(), file);
}

namespace {

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "'" + s + "'";
  }
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string range_text(double lo, double hi) {
  std::string s(1, '[');
  s += core::format_csv_double(lo);
  s += ", ";
  s += core::format_csv_double(hi);
  s += ']';
  return s;
}

// YAML scalars that are numbers. yaml-cpp's as<double> accepts ".nan", ".inf": reject them.
std::optional<double> scalar_double(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  if (s.empty()) return std::nullopt;
  auto v = core::parse_csv_double(s, "");
  if (!v) return std::nullopt;
  return *v;
}

}  // namespace

YamlMap::YamlMap(YAML::Node node, std::string file, std::string key)
    : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)) {}

Error YamlMap::error(const std::string& k, const std::string& message) const {
  YAML::Node at = node_;
  if (!k.empty() && node_.IsMap()) {
    YAML::Node child = node_[k];
    if (child.IsDefined()) at = child;
  }
  return yaml_error(file_, at, k.empty() ? key_ : path(k), message);
}

std::string YamlMap::path(const std::string& k) const { return key_.empty() ? k : key_ + "." + k; }

void YamlMap::allow(std::initializer_list<const char*> keys) const {
  for (const char* k : keys) known_.insert(k);
}

core::Status YamlMap::require_map() const {
  if (!node_.IsMap()) {
    return yaml_error(file_, node_, key_, "expected a mapping, got " + shown(node_));
  }
  return core::ok_status();
}

bool YamlMap::has(const std::string& k) const {
  known_.insert(k);
  if (!node_.IsMap()) return false;
  const YAML::Node c = node_[k];
  return c.IsDefined() && !c.IsNull();
}

YAML::Node YamlMap::get(const std::string& k) const {
  known_.insert(k);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[k];
}

Result<double> YamlMap::number(const std::string& k, double lo, double hi) const {
  if (!has(k))
    return yaml_error(file_, node_, path(k), "missing, expected a number in " + range_text(lo, hi));
  const YAML::Node n = get(k);
  auto v = scalar_double(n);
  if (!v) {
    return yaml_error(file_, n, path(k),
                      "expected a number in " + range_text(lo, hi) + ", got " + shown(n));
  }
  if (*v < lo || *v > hi) {
    return yaml_error(file_, n, path(k),
                      "expected a number in " + range_text(lo, hi) + ", got " + shown(n));
  }
  return *v;
}

Result<std::optional<double>> YamlMap::opt_number(const std::string& k, double lo,
                                                  double hi) const {
  if (!has(k)) return std::optional<double>{};
  auto v = number(k, lo, hi);
  if (!v) return v.error();
  return std::optional<double>{*v};
}

Result<std::int64_t> YamlMap::integer(const std::string& k, std::int64_t lo,
                                      std::int64_t hi) const {
  const std::string expect =
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!has(k)) return yaml_error(file_, node_, path(k), "missing, " + expect);
  const YAML::Node n = get(k);
  if (!n.IsScalar()) return yaml_error(file_, n, path(k), expect + ", got " + shown(n));
  auto v = core::parse_csv_int64(n.Scalar(), "");
  if (!v || *v < lo || *v > hi) {
    return yaml_error(file_, n, path(k), expect + ", got " + shown(n));
  }
  return *v;
}

Result<std::optional<std::int64_t>> YamlMap::opt_integer(const std::string& k, std::int64_t lo,
                                                         std::int64_t hi) const {
  if (!has(k)) return std::optional<std::int64_t>{};
  auto v = integer(k, lo, hi);
  if (!v) return v.error();
  return std::optional<std::int64_t>{*v};
}

Result<std::string> YamlMap::text(const std::string& k) const {
  if (!has(k)) return yaml_error(file_, node_, path(k), "missing, expected text");
  const YAML::Node n = get(k);
  if (!n.IsScalar()) return yaml_error(file_, n, path(k), "expected text, got " + shown(n));
  return n.Scalar();
}

Result<std::optional<std::string>> YamlMap::opt_text(const std::string& k) const {
  if (!has(k)) return std::optional<std::string>{};
  auto v = text(k);
  if (!v) return v.error();
  return std::optional<std::string>{*v};
}

Result<bool> YamlMap::boolean(const std::string& k) const {
  if (!has(k)) return yaml_error(file_, node_, path(k), "missing, expected true or false");
  const YAML::Node n = get(k);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  return yaml_error(file_, n, path(k), "expected true or false, got " + shown(n));
}

Result<std::string> YamlMap::choice(const std::string& k,
                                    const std::vector<std::string>& allowed) const {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  if (!has(k)) return yaml_error(file_, node_, path(k), "missing, expected one of " + list);
  const YAML::Node n = get(k);
  if (n.IsScalar()) {
    for (const auto& a : allowed) {
      if (n.Scalar() == a) return a;
    }
  }
  return yaml_error(file_, n, path(k), "expected one of " + list + ", got " + shown(n));
}

Result<std::optional<std::string>> YamlMap::opt_choice(
    const std::string& k, const std::vector<std::string>& allowed) const {
  if (!has(k)) return std::optional<std::string>{};
  auto v = choice(k, allowed);
  if (!v) return v.error();
  return std::optional<std::string>{*v};
}

core::Status YamlMap::finish() const {
  if (!node_.IsMap()) return core::ok_status();
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key_node = it->first;
    const std::string k = key_node.IsScalar() ? key_node.Scalar() : std::string("<non-text key>");
    if (!known_.count(k)) {
      std::string list;
      for (const auto& a : known_) list += (list.empty() ? "" : ", ") + a;
      return yaml_error(file_, key_node, path(k), "unknown key (allowed here: " + list + ")");
    }
  }
  return core::ok_status();
}

}  // namespace aotrack::config
