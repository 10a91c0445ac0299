// The include rules of docs/architecture.md ("Allowed includes"), checked on every source file:
// a module includes its own headers and those of the modules the table allows, nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kSource(AOTRACK_SOURCE_DIR);

// module -> the modules it may include ("*": any).
using Rules = std::map<std::string, std::set<std::string>>;

// The table between <!-- include-rules --> and <!-- /include-rules -->.
Rules read_rules(const std::string& markdown) {
  Rules rules;
  std::istringstream in(markdown);
  std::string line;
  bool inside = false;
  const std::regex row(R"(^\|\s*`([a-z_]+)`\s*\|([^|]*)\|\s*$)");
  while (std::getline(in, line)) {
    if (line.find("<!-- include-rules -->") != std::string::npos) inside = true;
    if (line.find("<!-- /include-rules -->") != std::string::npos) inside = false;
    std::smatch m;
    if (!inside || !std::regex_match(line, m, row)) continue;
    std::set<std::string>& allowed = rules[m[1]];
    std::istringstream list(m[2].str());
    std::string item;
    while (std::getline(list, item, ',')) {
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) allowed.insert(item);
    }
  }
  return rules;
}

// "file:line: module 'a' includes "b/x.h"; a may include: ..." for every forbidden include
// under `root` (paths in the messages relative to it).
std::vector<std::string> violations(const fs::path& root, const Rules& rules) {
  std::vector<std::string> out;
  const std::regex include(R"re(^\s*#\s*include\s*"(([a-z_]+)/[^"]+)")re");
  for (const auto& [module, allowed] : rules) {
    if (!fs::is_directory(root / module) || allowed.count("*")) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / module)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string target = m[2];
        if (target == module || !rules.count(target) || allowed.count(target)) continue;
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        out.push_back(fs::relative(entry.path(), root).string() + ":" + std::to_string(n) +
                      ": module '" + module + "' includes \"" + m[1].str() + "\"; " + module +
                      " may include: " + (list.empty() ? "nothing" : list));
      }
    }
  }
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(IncludeRules, TheTableNamesEveryModuleFolder) {
  const Rules rules = read_rules(read_file(kSource / "docs/architecture.md"));
  for (const char* m : {"core", "runtime", "config", "sequence", "flare", "terrain", "detectors",
                        "tracking", "capture", "sim", "pipeline", "eval", "app", "tests"}) {
    EXPECT_TRUE(rules.count(m)) << "docs/architecture.md has no include rule for " << m;
  }
  for (const auto& entry : fs::directory_iterator(kSource)) {
    if (entry.is_directory() && fs::exists(entry.path() / "CMakeLists.txt")) {
      EXPECT_TRUE(rules.count(entry.path().filename().string()))
          << "module folder " << entry.path().filename() << " has no include rule";
    }
  }
}

TEST(IncludeRules, NoModuleIncludesWhatItMayNot) {
  const Rules rules = read_rules(read_file(kSource / "docs/architecture.md"));
  ASSERT_FALSE(rules.empty());
  const std::vector<std::string> found = violations(kSource, rules);
  std::string all;
  for (const auto& v : found) all += v + "\n";
  EXPECT_TRUE(found.empty()) << all;
}

TEST(IncludeRules, AForbiddenIncludeIsReportedWithFileAndLine) {
  const fs::path root = fs::temp_directory_path() / "aotrack_include_rules_test";
  fs::remove_all(root);
  fs::create_directories(root / "flare");
  fs::create_directories(root / "pipeline");
  fs::create_directories(root / "eval");
  std::ofstream(root / "flare/ok.cpp") << "#include \"flare/a.h\"\n#include \"core/b.h\"\n";
  std::ofstream(root / "flare/bad.h") << "#pragma once\n\n#include \"pipeline/frame_chain.h\"\n";
  std::ofstream(root / "pipeline/bad.cpp") << "// x\n  #  include \"eval/suite.h\"\n";
  const Rules rules = read_rules(read_file(kSource / "docs/architecture.md"));
  std::vector<std::string> found = violations(root, rules);
  std::sort(found.begin(), found.end());
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].rfind("flare/bad.h:3: module 'flare' includes \"pipeline/frame_chain.h\"", 0),
            0u)
      << found[0];
  EXPECT_EQ(found[1].rfind("pipeline/bad.cpp:2: module 'pipeline' includes \"eval/suite.h\"", 0),
            0u)
      << found[1];
  fs::remove_all(root);
}

}  // namespace
