#include "tracking/track_json.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/angles.h"
#include "tracking/bearing.h"
#include "tracking/measurement.h"

namespace aotrack::tracking {
namespace {

TrackReport sample() {
  TrackReport r;
  r.frame_index = 42;
  r.utc_ns = 1'700'000'000'123'456'789LL;
  r.id = 7;
  r.status = TrackStatus::kCoasting;
  r.valid = false;
  r.bearing_ned = ned_from_azel(core::deg2rad(12.5), core::deg2rad(-3.0));
  r.rate_ned = Eigen::Vector3d(0, 0.001, 0.0005);
  const AzEl ae = azel_from_ned(r.bearing_ned);
  r.azimuth_rad = ae.azimuth_rad;
  r.elevation_rad = ae.elevation_rad;
  r.azimuth_rate_rps = 0.001;
  r.elevation_rate_rps = -0.0005;
  r.sigma_rad = 2e-4;
  r.camera_id = "left";
  r.pixel = Eigen::Vector2d(1200.25, 800.5);
  r.pixel_measured = false;
  r.score = 9.5;
  r.size_px = 4;
  r.range = RangeEstimate{2400.0, 720.0, 21.5, 3.25};
  r.contrast = 31;
  r.polarity = core::Polarity::kBright;
  r.detectors = detector_bit(core::DetectorId::kDifferencing);
  r.age_frames = 30;
  r.age_s = 2.9;
  r.hits = 25;
  r.masked = 2;
  r.consecutive_misses = 1;
  r.rejection = {RejectReason::kFlareMotion, 40, "flare-line residual 0.3 px"};
  return r;
}

TEST(TrackJson, RoundTripsEveryField) {
  const TrackReport a = sample();
  std::istringstream in(track_to_json_line(a) + "\n\n" + track_to_json_line(a) + "\n");
  auto r = parse_tracks_jsonl(in, "t.jsonl");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  const TrackReport& b = r->front();
  EXPECT_EQ(b.frame_index, a.frame_index);
  EXPECT_EQ(b.utc_ns, a.utc_ns);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.valid, a.valid);
  EXPECT_LT((b.bearing_ned - a.bearing_ned).norm(), 1e-12);
  EXPECT_LT((b.rate_ned - a.rate_ned).norm(), 1e-15);
  EXPECT_NEAR(*b.azimuth_rate_rps, *a.azimuth_rate_rps, 1e-15);
  EXPECT_EQ(b.camera_id, "left");
  EXPECT_EQ(*b.pixel, *a.pixel);
  EXPECT_FALSE(b.pixel_measured);
  EXPECT_EQ(b.polarity, core::Polarity::kBright);
  EXPECT_EQ(b.detectors, a.detectors);
  EXPECT_EQ(b.hits, 25);
  EXPECT_EQ(b.masked, 2);
  EXPECT_EQ(b.rejection.reason, RejectReason::kFlareMotion);
  EXPECT_EQ(b.rejection.frame_index, 40);
  EXPECT_EQ(b.rejection.detail, a.rejection.detail);
  ASSERT_TRUE(b.range);
  EXPECT_EQ(b.range->range_m, 2400.0);
  EXPECT_EQ(b.range->range_sigma_m, 720.0);
  EXPECT_EQ(b.range->ttc_s, 21.5);
  EXPECT_EQ(b.range->ttc_sigma_s, 3.25);
}

TEST(TrackJson, RangeAndTimeToCollisionAreNullWhenUnknown) {
  TrackReport a = sample();
  a.range = RangeEstimate{900.0, 300.0, std::nullopt, std::nullopt};
  const nlohmann::json j = track_to_json(a);
  EXPECT_EQ(j["range_m"], 900.0);
  EXPECT_EQ(j["range_source"], "size");
  EXPECT_TRUE(j["ttc_s"].is_null());
  EXPECT_TRUE(j["ttc_sigma_s"].is_null());
  a.range.reset();
  const nlohmann::json k = track_to_json(a);
  EXPECT_TRUE(k["range_m"].is_null());
  EXPECT_TRUE(k["range_source"].is_null());
  std::istringstream in(k.dump() + "\n" + j.dump() + "\n");
  auto r = parse_tracks_jsonl(in, "t.jsonl");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE((*r)[0].range);
  ASSERT_TRUE((*r)[1].range);
  EXPECT_FALSE((*r)[1].range->ttc_s);
}

TEST(TrackJson, MalformedRecordsNameTheLineAndField) {
  const std::string good = track_to_json_line(sample());
  struct Case {
    std::string line;
    std::string expect;
  } cases[] = {
      {"{not json", "t.jsonl:2: not valid JSON"},
      {"[1,2]", "t.jsonl:2: a track record must be a JSON object"},
      {R"({"v":1,"frame":1,"utc_ns":5,"id":1,"status":"maybe","valid":true,"bearing_ned":[1,0,0]})",
       "field 'status'"},
      {R"({"v":1,"frame":1,"utc_ns":5,"id":1,"status":"confirmed","valid":true,"bearing_ned":[2,0,0]})",
       "field 'bearing_ned' must be a unit vector"},
      {R"({"v":1,"frame":1,"utc_ns":5,"id":1,"status":"confirmed","valid":true})",
       "field 'bearing_ned' is missing"},
      {R"({"v":2,"frame":1,"utc_ns":5,"id":1,"status":"confirmed","valid":true,"bearing_ned":[1,0,0]})",
       "field 'v' is 2"},
      {R"({"v":1,"frame":1.5,"utc_ns":5,"id":1,"status":"confirmed","valid":true,"bearing_ned":[1,0,0]})",
       "field 'frame' must be an integer"},
      {R"({"v":1,"frame":1,"utc_ns":5,"id":1,"status":"confirmed","valid":true,"bearing_ned":[1,0,0],"rejection":{"reason":"bad","frame":3}})",
       "rejection.reason"},
  };
  for (const Case& c : cases) {
    std::istringstream in(good + "\n" + c.line + "\n");
    auto r = parse_tracks_jsonl(in, "t.jsonl");
    ASSERT_FALSE(r.ok()) << c.line;
    EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("t.jsonl:2"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace aotrack::tracking
