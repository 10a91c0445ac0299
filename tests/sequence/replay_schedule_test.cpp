#include "sequence/replay_schedule.h"

#include <gtest/gtest.h>

namespace aotrack::sequence {
namespace {

sequence::LoadedSequence two_camera_sequence() {
  sequence::LoadedSequence s;
  for (const char* id : {"left", "right"}) {
    core::CameraSpec c;
    c.id = id;
    s.description.cameras.push_back(c);
  }
  // 10 Hz frames, the right camera 5 ms later; nav 1 Hz; attitude 50 Hz.
  for (int i = 0; i < 10; ++i) {
    s.timestamps["left"].push_back({i, i * 100'000'000LL, ""});
    s.timestamps["right"].push_back({i, i * 100'000'000LL + 5'000'000, ""});
  }
  for (int i = 0; i < 2; ++i) s.nav.push_back(core::NavSample{i * 1'000'000'000LL, {}, {}, {}});
  for (int i = 0; i < 50; ++i) {
    s.attitude.push_back(core::AttitudeSample::from_euler(i * 20'000'000LL, {}));
  }
  return s;
}

TEST(ReplaySchedule, MergesEverythingInTimeOrderMetaFirst) {
  auto ev = build_replay_schedule(two_camera_sequence(), {});
  ASSERT_TRUE(ev) << ev.error().message;
  EXPECT_EQ(ev->size(), 20u + 2u + 50u);
  for (std::size_t i = 1; i < ev->size(); ++i) {
    EXPECT_LE((*ev)[i - 1].recorded_utc, (*ev)[i].recorded_utc);
  }
  // At t = 0 the nav and attitude samples precede the left camera's frame 0.
  EXPECT_EQ((*ev)[0].kind, ReplayEvent::Kind::kNav);
  EXPECT_EQ((*ev)[1].kind, ReplayEvent::Kind::kAttitude);
  EXPECT_EQ((*ev)[2].kind, ReplayEvent::Kind::kFrame);
  EXPECT_EQ((*ev)[2].camera, 0u);
}

TEST(ReplaySchedule, OneCameraAndFramesOnly) {
  ReplayOptions o;
  o.camera = "right";
  o.with_meta = false;
  auto ev = build_replay_schedule(two_camera_sequence(), o);
  ASSERT_TRUE(ev);
  ASSERT_EQ(ev->size(), 10u);
  for (const auto& e : *ev) EXPECT_EQ(e.camera, 1u);
  o.camera = "nose";
  auto bad = build_replay_schedule(two_camera_sequence(), o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("left, right"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::sequence
