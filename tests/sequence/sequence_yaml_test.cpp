#include "sequence/sequence_yaml.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/angles.h"

namespace aotrack::sequence {
namespace {

namespace fs = std::filesystem;

const char* kGood = R"(format_version: 1
name: test flight
description: "two cameras"
start_utc: 2022-08-25T14:27:28Z
cameras:
  - id: left
    intrinsics: {width: 640, height: 480, hfov_deg: 60}
    mount_deg: {roll: 0, pitch: 2, yaw: -25}
    frames: {type: images, path: cameras/left, pattern: "f{index:04}.png"}
  - id: right
    description: right one
    intrinsics:
      width: 640
      height: 480
      fx: 500
      cx: 320.5
      cy: 240.25
      distortion: {k1: -0.1, p2: 0.001}
    mount_deg: {yaw: 25}
    frames: {type: video, path: cameras/right.mkv}
nav:
  altitude_reference: msl
  max_gap_s: 2.5
attitude:
  file: att.csv
dtm: dem.tif
flat_ground_height_m: 450.5
truth:
  ownship: truth/ownship.csv
  sky_mask: truth/sky_mask
)";

core::Result<sequence::SequenceDescription> parse(const std::string& text) {
  return parse_sequence_yaml(text, "sequence.yaml", fs::path(::testing::TempDir()));
}

void expect_error(const std::string& text, const std::string& line_prefix,
                  const std::string& needle) {
  auto r = parse(text);
  ASSERT_FALSE(r) << "parsed although it should fail: " << needle;
  EXPECT_NE(r.error().message.find(line_prefix), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(SequenceYaml, ParsesAFullDescription) {
  auto r = parse(kGood);
  ASSERT_TRUE(r) << r.error().message;
  const auto& d = *r;
  EXPECT_EQ(d.name, "test flight");
  EXPECT_EQ(d.start_utc, 1661437648LL * core::kNsPerSecond);
  ASSERT_EQ(d.cameras.size(), 2u);
  const auto& l = d.cameras[0];
  EXPECT_EQ(l.id, "left");
  EXPECT_NEAR(l.intrinsics.fx, 320.0 / std::tan(core::deg2rad(30.0)), 1e-9);
  EXPECT_DOUBLE_EQ(l.intrinsics.cx, 319.5);
  EXPECT_NEAR(l.mount.yaw, core::deg2rad(-25), 1e-12);
  EXPECT_NEAR(l.mount.pitch, core::deg2rad(2), 1e-12);
  EXPECT_EQ(l.frames->pattern, "f{index:04}.png");
  const auto& rt = d.cameras[1];
  EXPECT_EQ(rt.frames->kind, core::FramesKind::kVideo);
  EXPECT_DOUBLE_EQ(rt.intrinsics.fy, 500.0);
  EXPECT_DOUBLE_EQ(rt.intrinsics.distortion.k1, -0.1);
  EXPECT_DOUBLE_EQ(rt.intrinsics.distortion.p2, 0.001);
  EXPECT_DOUBLE_EQ(rt.intrinsics.distortion.k2, 0.0);
  ASSERT_TRUE(d.nav);
  EXPECT_EQ(d.nav->altitude_reference, core::AltitudeReference::kMsl);
  EXPECT_EQ(d.nav->file, "nav.csv");
  EXPECT_DOUBLE_EQ(d.nav->max_gap_s, 2.5);
  ASSERT_TRUE(d.attitude);
  EXPECT_EQ(d.attitude->file, "att.csv");
  EXPECT_DOUBLE_EQ(d.attitude->max_gap_s, 1.0);
  EXPECT_EQ(d.dtm, "dem.tif");
  ASSERT_TRUE(d.flat_ground_height_m);
  EXPECT_DOUBLE_EQ(*d.flat_ground_height_m, 450.5);
  EXPECT_EQ(d.truth.ownship, "truth/ownship.csv");
  EXPECT_TRUE(d.truth.intruders.empty());
}

TEST(SequenceYaml, SaveThenLoadGivesTheSameDescription) {
  auto r = parse(kGood);
  ASSERT_TRUE(r);
  const fs::path file = fs::path(::testing::TempDir()) / "rt_sequence.yaml";
  ASSERT_TRUE(save_sequence_yaml(*r, file));
  auto back = load_sequence_yaml(file);
  ASSERT_TRUE(back) << back.error().message;
  const auto& a = *r;
  const auto& b = *back;
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.start_utc, b.start_utc);
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    const auto& x = a.cameras[i];
    const auto& y = b.cameras[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.description, y.description);
    EXPECT_EQ(x.intrinsics.width, y.intrinsics.width);
    EXPECT_EQ(x.intrinsics.fx, y.intrinsics.fx);  // exact: shortest round-trip text
    EXPECT_EQ(x.intrinsics.cy, y.intrinsics.cy);
    EXPECT_EQ(x.intrinsics.distortion.k1, y.intrinsics.distortion.k1);
    EXPECT_NEAR(x.mount.yaw, y.mount.yaw, 1e-15);
    EXPECT_EQ(x.frames->kind, y.frames->kind);
    EXPECT_EQ(x.frames->path, y.frames->path);
    EXPECT_EQ(x.frames->pattern, y.frames->pattern);
  }
  EXPECT_EQ(a.nav->altitude_reference, b.nav->altitude_reference);
  EXPECT_EQ(a.nav->max_gap_s, b.nav->max_gap_s);
  EXPECT_EQ(a.attitude->file, b.attitude->file);
  EXPECT_EQ(a.dtm, b.dtm);
  EXPECT_EQ(a.flat_ground_height_m, b.flat_ground_height_m);
  EXPECT_EQ(a.truth.ownship, b.truth.ownship);
  EXPECT_EQ(a.truth.sky_mask, b.truth.sky_mask);
}

TEST(SequenceYaml, WrongTypeNamesFileLineKeyAndExpectation) {
  expect_error(replace(kGood, "fx: 500", "fx: wide"),
               "sequence.yaml:15:", "key 'cameras[1].intrinsics.fx': expected a number");
  expect_error(replace(kGood, "max_gap_s: 2.5", "max_gap_s: [1, 2]"),
               "sequence.yaml:23:", "key 'nav.max_gap_s'");
  expect_error(replace(kGood, "width: 640\n      height", "width: 64.5\n      height"),
               "sequence.yaml:13:", "expected an integer");
  expect_error("format_version: 1\nname: x\nstart_utc: 2020-01-01T00:00:00Z\ncameras: {id: x}\n",
               "sequence.yaml:4:", "expected a list");
}

TEST(SequenceYaml, OutOfRangeNamesTheRange) {
  expect_error(replace(kGood, "pitch: 2", "pitch: 95"),
               "sequence.yaml:8:", "expected a number in [-90, 90]");
  expect_error(replace(kGood, "max_gap_s: 2.5", "max_gap_s: -1"),
               "sequence.yaml:23:", "nav.max_gap_s");
  expect_error(replace(kGood, "hfov_deg: 60", "hfov_deg: .nan"), "sequence.yaml:7:", "hfov_deg");
  expect_error(replace(kGood, "flat_ground_height_m: 450.5", "flat_ground_height_m: 12000"),
               "sequence.yaml:27:", "flat_ground_height_m");
}

TEST(SequenceYaml, WithoutAFlatGroundHeightItStaysUnset) {
  auto r = parse(replace(kGood, "flat_ground_height_m: 450.5\n", ""));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->flat_ground_height_m);
  const fs::path file = fs::path(::testing::TempDir()) / "no_ground_sequence.yaml";
  ASSERT_TRUE(save_sequence_yaml(*r, file));
  auto back = load_sequence_yaml(file);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_FALSE(back->flat_ground_height_m);
}

TEST(SequenceYaml, UnknownKeysAreRejected) {
  expect_error(replace(kGood, "dtm: dem.tif", "dtm: dem.tif\nterrain: x"),
               "sequence.yaml:27:", "key 'terrain': unknown key");
  expect_error(replace(kGood, "pattern: \"f{index:04}.png\"", "patern: x"),
               "sequence.yaml:9:", "key 'cameras[0].frames.patern': unknown key");
}

TEST(SequenceYaml, MissingRequiredKeysAndBadValues) {
  expect_error(replace(kGood, "name: test flight\n", ""), "sequence.yaml", "key 'name': missing");
  expect_error(replace(kGood, "  altitude_reference: msl\n", ""), "sequence.yaml",
               "nav.altitude_reference");
  expect_error(replace(kGood, "altitude_reference: msl", "altitude_reference: agl"),
               "sequence.yaml:22:", "ellipsoid | msl");
  expect_error(replace(kGood, "2022-08-25T14:27:28Z", "2022-08-25 14:27:28"),
               "sequence.yaml:4:", "start_utc");
  expect_error(replace(kGood, "format_version: 1", "format_version: 2"),
               "sequence.yaml:1:", "format_version");
  expect_error(replace(kGood, "id: right", "id: left"), "sequence.yaml", "appears twice");
  expect_error(replace(kGood, "id: right", "id: \"bad id\""), "sequence.yaml:10:", "cameras[1].id");
  expect_error(replace(kGood, "f{index:04}.png", "frame.png"), "sequence.yaml:9:", "pattern");
  expect_error(replace(kGood, "    mount_deg: {yaw: 25}\n", ""), "sequence.yaml", "mount_deg");
}

TEST(SequenceYaml, SyntaxErrorNamesTheLine) {
  expect_error("format_version: 1\nname: [unclosed\n", "sequence.yaml:", "YAML syntax error");
  expect_error("", "sequence.yaml", "expected a mapping");
  expect_error("- a\n- b\n", "sequence.yaml:1:", "expected a mapping");
}

TEST(SequenceYaml, CameraFileReferenceWithMountOverride) {
  const fs::path dir = fs::path(::testing::TempDir()) / "seq_camfile";
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "cam.yaml");
    f << "id: pod\nintrinsics: {width: 100, height: 80, fx: 90}\nmount_deg: {yaw: 5}\n";
  }
  const std::string text =
      "format_version: 1\nname: x\nstart_utc: 2020-01-01T00:00:00Z\ncameras:\n"
      "  - id: a\n    file: cam.yaml\n    frames: {type: images, path: a}\n"
      "  - id: b\n    file: cam.yaml\n    mount_deg: {yaw: -30}\n    frames: {type: images, path: "
      "b}\n";
  auto r = parse_sequence_yaml(text, "s.yaml", dir);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->cameras[0].id, "a");
  EXPECT_NEAR(r->cameras[0].mount.yaw, core::deg2rad(5), 1e-12);
  EXPECT_NEAR(r->cameras[1].mount.yaw, core::deg2rad(-30), 1e-12);
  EXPECT_DOUBLE_EQ(r->cameras[1].intrinsics.fx, 90.0);
  auto bad = parse_sequence_yaml(
      "format_version: 1\nname: x\nstart_utc: 2020-01-01T00:00:00Z\ncameras:\n"
      "  - id: a\n    file: missing.yaml\n    frames: {type: images, path: a}\n",
      "s.yaml", dir);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("s.yaml:6:"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("missing.yaml"), std::string::npos);
  auto both = parse_sequence_yaml(
      "format_version: 1\nname: x\nstart_utc: 2020-01-01T00:00:00Z\ncameras:\n"
      "  - id: a\n    file: cam.yaml\n    intrinsics: {width: 1, height: 1, fx: 1}\n"
      "    frames: {type: images, path: a}\n",
      "s.yaml", dir);
  ASSERT_FALSE(both);
}

TEST(SequenceYaml, ValidateDescriptionBuiltInCode) {
  sequence::SequenceDescription d;
  EXPECT_NE(validate_sequence_description(d).find("name is empty"), std::string::npos);
  d.name = "x";
  core::CameraSpec c;
  c.id = "c";
  c.intrinsics = core::Intrinsics::from_hfov(64, 48, 1.0);
  d.cameras.push_back(c);
  EXPECT_NE(validate_sequence_description(d).find("no frames"), std::string::npos);
  d.cameras[0].frames = core::FramesSpec{core::FramesKind::kImages, "c", "", "{index}.png"};
  EXPECT_EQ(validate_sequence_description(d), "");
  EXPECT_FALSE(save_sequence_yaml(sequence::SequenceDescription{},
                                  fs::path(::testing::TempDir()) / "x.yaml"));
}

}  // namespace
}  // namespace aotrack::sequence
