#include "config/daemon_config.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace aotrack::config {
namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(AOTRACK_SOURCE_DIR) / "config";

TEST(DaemonConfig, ShippedDefaultLoads) {
  auto c = load_daemon_config(kConfigDir / "aotrack.yaml");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->cameras.size(), 1u);
  EXPECT_EQ(c->cameras[0].spec.intrinsics.width, 3296);
  EXPECT_EQ(c->pipeline.deadline_ns, 100'000'000);
  EXPECT_EQ(c->pipeline.degrade_slack_ns, 25'000'000);
  EXPECT_EQ(c->pipeline.drop_policy, runtime::DropPolicy::kDropOldest);
  EXPECT_TRUE(c->lens_flare_filter);
  EXPECT_EQ(c->status.bind_address, "127.0.0.1");
  ASSERT_TRUE(c->source);
  EXPECT_DOUBLE_EQ(c->source->speed, 1.0);
  const std::string yaml = daemon_config_yaml(*c);
  EXPECT_NE(yaml.find("deadline_ms: 100"), std::string::npos) << yaml;
}

std::string with_camera(const std::string& rest) {
  return "cameras:\n  - id: nose\n    file: " +
         (kConfigDir / "cameras/nose_pod_8mp.yaml").string() + "\n" + rest;
}

TEST(DaemonConfig, ErrorsNameFileLineKeyAndRange) {
  struct Case {
    std::string yaml;
    std::string must_contain;
  };
  const Case cases[] = {
      {with_camera("pipeline:\n  threads: 0\n"), "cfg.yaml:5"},
      {with_camera("pipeline:\n  threads: 0\n"), "pipeline.threads"},
      {with_camera("pipeline:\n  deadline_ms: fast\n"), "pipeline.deadline_ms"},
      {with_camera("pipeline:\n  drop_policy: random\n"), "drop_oldest"},
      {with_camera("pipeline:\n  deadline_ms: 50\n  degrade_slack_ms: 80\n"), "degrade_slack_ms"},
      {with_camera("pipelin:\n  threads: 2\n"), "pipelin"},
      {with_camera("source: camera0\n"), "replay:DIR"},
      {with_camera("speed: warp\n"), "realtime"},
      {with_camera("outputs:\n  tracks_udp: nowhere\n"), "host:port"},
      {with_camera("status:\n  port: 70000\n"), "status.port"},
      {"cameras: []\n", "cameras"},
      {"cameras:\n  - id: x\n    file: /nonexistent/cam.yaml\n", "/nonexistent/cam.yaml"},
      {with_camera("lens_flare_filter: maybe\n"), "lens_flare_filter"},
      {with_camera("camera_source:\n  pixel_format: RGB24\n"), "camera_source.pixel_format"},
      {with_camera("camera_source:\n  buffers: 1\n"), "camera_source.buffers"},
      {with_camera("camera_source:\n  packet_size: 100\n"), "576"},
      {with_camera("camera_source:\n  exposure: 100\n"), "exposure"},
      {with_camera("outputs:\n  tracks_udp: 127.0.0.1:99999\n"), "port 99999"},
      {with_camera("outputs:\n  tracks_udp: 127.0.0.1:0\n"), "outside 1..65535"},
      {with_camera("outputs:\n  tracks_udp: 999.1.1.1:5005\n"), "'999.1.1.1' in"},
      {with_camera("outputs:\n  tracks_udp: ::1:5005\n"), "needs brackets"},
      {with_camera("meta:\n  bind_address: 999.1.1.1\n"), "meta.bind_address"},
      {with_camera("meta:\n  bind_address: ::1\n"), "not an IPv4 address"},
      {with_camera("status:\n  bind_address: localhost\n"), "status.bind_address"},
      {with_camera("meta:\n  max_time_offset_s: 0\n"), "meta.max_time_offset_s"},
      {with_camera("log_level: info\nlog_level: debug\n"), "duplicate key (first at line"},
  };
  for (const Case& c : cases) {
    auto r = parse_daemon_config(c.yaml, "cfg.yaml", kConfigDir);
    ASSERT_FALSE(r) << c.yaml;
    EXPECT_NE(r.error().message.find(c.must_contain), std::string::npos)
        << c.yaml << "\n-> " << r.error().message;
  }
}

TEST(DaemonConfig, AddressesThatAreValid) {
  for (const char* udp : {"127.0.0.1:5005", "\"[::1]:5005\"", "ground-station.local:65535"}) {
    auto r = parse_daemon_config(with_camera(std::string("outputs:\n  tracks_udp: ") + udp + "\n"),
                                 "cfg.yaml", kConfigDir);
    EXPECT_TRUE(r) << udp << ": " << r.error().message;
  }
  auto r = parse_daemon_config(with_camera("status:\n  bind_address: \"::1\"\n"), "cfg.yaml",
                               kConfigDir);
  EXPECT_TRUE(r) << r.error().message;
}

TEST(DaemonConfig, LiveCameraSettings) {
  auto r = parse_daemon_config(with_camera("camera_source:\n  width: 1024\n  height: 768\n"
                                           "  pixel_format: Mono16\n  gain_db: 6\n"
                                           "  fake_interface: true\n"),
                               "cfg.yaml", kConfigDir);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->camera_source.width, 1024);
  EXPECT_EQ(r->camera_source.height, 768);
  EXPECT_EQ(r->camera_source.pixel_format, "Mono16");
  ASSERT_TRUE(r->camera_source.gain_db);
  EXPECT_DOUBLE_EQ(*r->camera_source.gain_db, 6.0);
  EXPECT_TRUE(r->camera_source.fake_interface);
  EXPECT_EQ(r->camera_source.buffers, 4);  // default kept
  EXPECT_NE(daemon_config_yaml(*r).find("pixel_format: Mono16"), std::string::npos);
}

TEST(DaemonConfig, SourceAndSpeedForms) {
  EXPECT_EQ(parse_source("v4l2:/dev/video0")->kind, SourceKind::kV4l2);
  EXPECT_EQ(parse_source("aravis:Fake_1")->location, "Fake_1");
  EXPECT_FALSE(parse_source("replay:"));
  EXPECT_DOUBLE_EQ(*parse_speed("max"), 0.0);
  EXPECT_DOUBLE_EQ(*parse_speed("2.5"), 2.5);
  EXPECT_FALSE(parse_speed("-1"));
  EXPECT_FALSE(parse_speed("2x"));
}

}  // namespace
}  // namespace aotrack::config
