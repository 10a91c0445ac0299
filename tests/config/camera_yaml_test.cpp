#include "config/camera_yaml.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/angles.h"

namespace aotrack::config {
namespace {

namespace fs = std::filesystem;

TEST(CameraYaml, ShippedDefaultNosePodCameraLoads) {
  auto c = load_camera_yaml(fs::path(AOTRACK_SOURCE_DIR) / "config/cameras/nose_pod_8mp.yaml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->id, "nose_pod_8mp");
  EXPECT_EQ(c->intrinsics.width, 3296);
  EXPECT_EQ(c->intrinsics.height, 2472);
  const double hfov = core::rad2deg(2 * std::atan(1648.0 / c->intrinsics.fx));
  EXPECT_NEAR(hfov, 59.06, 0.01);
  EXPECT_TRUE(c->intrinsics.distortion.is_zero());
  EXPECT_EQ(c->intrinsics.validate(), "");
}

TEST(CameraYaml, SaveLoadRoundTrip) {
  core::CameraSpec c;
  c.id = "cam";
  c.description = "a \"quoted\" lens: 16 mm";
  c.intrinsics = core::Intrinsics::from_hfov(1024, 768, core::deg2rad(45.0));
  c.intrinsics.cx = 510.123456789;
  c.intrinsics.distortion.k1 = -0.0123;
  c.mount = core::EulerZYX::from_deg(1.5, -3, 25);
  const fs::path p = fs::path(::testing::TempDir()) / "cam_rt.yaml";
  ASSERT_TRUE(save_camera_yaml(c, p));
  auto b = load_camera_yaml(p);
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->id, c.id);
  EXPECT_EQ(b->description, c.description);
  EXPECT_EQ(b->intrinsics.fx, c.intrinsics.fx);
  EXPECT_EQ(b->intrinsics.cx, c.intrinsics.cx);
  EXPECT_EQ(b->intrinsics.distortion.k1, c.intrinsics.distortion.k1);
  EXPECT_NEAR(b->mount.roll, c.mount.roll, 1e-15);
  EXPECT_NEAR(b->mount.yaw, c.mount.yaw, 1e-15);
}

TEST(CameraYaml, ErrorsNameLineAndKey) {
  auto r = parse_camera_yaml("intrinsics:\n  width: 100\n  height: abc\n  fx: 50\nmount_deg: {}\n",
                             "cam.yaml");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cam.yaml:3: key 'intrinsics.height'"), std::string::npos)
      << r.error().message;
  auto f = parse_camera_yaml(
      "intrinsics: {width: 10, height: 10, fx: 5}\nmount_deg: {}\nframes: {type: images}\n",
      "cam.yaml");
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("not allowed in a camera file"), std::string::npos);
  auto both = parse_camera_yaml(
      "intrinsics: {width: 10, height: 10, fx: 5, hfov_deg: 40}\nmount_deg: {}\n", "cam.yaml");
  ASSERT_FALSE(both);
  EXPECT_NE(both.error().message.find("either hfov_deg or fx"), std::string::npos);
  auto unknown = parse_camera_yaml(
      "intrinsics: {width: 40, height: 30, fx: 5}\nmount_deg: {yaw: 1, heading: 2}\n", "cam.yaml");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("cam.yaml:2: key 'mount_deg.heading': unknown key"),
            std::string::npos)
      << unknown.error().message;
  auto cx = parse_camera_yaml(
      "intrinsics: {width: 10, height: 10, fx: 5, cx: 100}\nmount_deg: {}\n", "cam.yaml");
  ASSERT_FALSE(cx);
  EXPECT_NE(cx.error().message.find("intrinsics.cx"), std::string::npos);
  EXPECT_FALSE(parse_camera_yaml("intrinsics: {width: 10, height: 10, fx: 5}\n", "cam.yaml"));
}

}  // namespace
}  // namespace aotrack::config
