// `eval::run_suite` (the paper's Table I) on a tiny scenario library: the cache is filled once and
// reused, --simulate-only stops after the cache, a broken scenario file is listed with its error.
#include "eval/suite.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace aotrack::eval {
namespace {

namespace fs = std::filesystem;

struct Library {
  fs::path scenarios, out, cache;
};

Library make_library(const std::string& name) {
  const fs::path root = fs::path(::testing::TempDir()) / ("aotrack_suite_" + name);
  fs::remove_all(root);
  Library lib{root / "scenarios", root / "out", root / "cache"};
  fs::create_directories(lib.scenarios);
  fs::copy_file(fs::path(AOTRACK_SOURCE_DIR) / "tests/data/scenarios/short_headon.yaml",
                lib.scenarios / "A_short_headon_sky.yaml");
  return lib;
}

SuiteOptions options(const Library& lib) {
  SuiteOptions o;
  o.scenarios_dir = lib.scenarios;
  o.out_dir = lib.out;
  o.cache_dir = lib.cache;
  o.size = "320x240";
  o.quiet = true;
  return o;
}

TEST(Suite, SimulateOnlyFillsTheCacheWhichTheNextRunReuses) {
  const Library lib = make_library("simulate_only");
  SuiteOptions o = options(lib);
  o.simulate_only = true;
  auto first = run_suite(o);
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_EQ(first->rows.size(), 1u);
  EXPECT_TRUE(first->rows[0].error.empty()) << first->rows[0].error;
  EXPECT_FALSE(first->rows[0].cached);
  EXPECT_FALSE(first->rows[0].on.ok);  // no pipeline run
  EXPECT_TRUE(fs::exists(lib.cache / "A_short_headon_sky" / "sequence.yaml"));
  EXPECT_FALSE(fs::exists(lib.out / "table.md"));

  o.simulate_only = false;
  auto second = run_suite(o);
  ASSERT_TRUE(second.ok()) << second.error().message;
  ASSERT_EQ(second->rows.size(), 1u);
  const SuiteRow& row = second->rows[0];
  EXPECT_TRUE(row.cached);
  EXPECT_EQ(row.letter, 'A');
  EXPECT_EQ(row.background, "Sky");
  EXPECT_EQ(row.type, "Head-on");
  EXPECT_TRUE(row.off.ok) << row.off.error;
  EXPECT_TRUE(row.on.ok) << row.on.error;
  for (const char* run : {"lff_off", "lff_on"}) {
    const fs::path dir = lib.out / "runs" / "A_short_headon_sky" / run;
    EXPECT_TRUE(fs::exists(dir / "tracks.jsonl")) << dir;
    EXPECT_TRUE(fs::exists(dir / "eval.json")) << dir;
  }
  EXPECT_TRUE(fs::exists(lib.out / "table.md"));
  EXPECT_TRUE(fs::exists(lib.out / "table.csv"));
  EXPECT_NE(second->markdown.find("A_short_headon_sky"), std::string::npos);
}

TEST(Suite, AnotherSizeIsSimulatedAgainAndABadSizeIsAnError) {
  const Library lib = make_library("size");
  SuiteOptions o = options(lib);
  o.simulate_only = true;
  ASSERT_TRUE(run_suite(o).ok());
  o.size = "256x192";
  auto other = run_suite(o);
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(other->rows[0].cached);  // the key holds the size
  o.size = "256by192";
  auto bad = run_suite(o);
  ASSERT_TRUE(bad.ok());
  EXPECT_NE(bad->rows[0].error.find("256by192"), std::string::npos) << bad->rows[0].error;
}

TEST(Suite, ABrokenScenarioIsListedWithItsErrorAndTheOthersStillRun) {
  const Library lib = make_library("broken");
  std::ofstream(lib.scenarios / "B_broken.yaml") << "name: broken\nduration_s: [not a number\n";
  SuiteOptions o = options(lib);
  o.simulate_only = true;
  auto r = run_suite(o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->rows.size(), 2u);
  EXPECT_TRUE(r->rows[0].error.empty()) << r->rows[0].error;
  EXPECT_NE(r->rows[1].error.find("B_broken.yaml"), std::string::npos) << r->rows[1].error;
}

TEST(Suite, AnEmptyScenarioFolderIsAnError) {
  const Library lib = make_library("empty");
  fs::remove(lib.scenarios / "A_short_headon_sky.yaml");
  auto r = run_suite(options(lib));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no scenario"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace aotrack::eval
