#include "capture/attitude_datagram.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"

namespace aotrack::capture {
namespace {

TEST(AttitudeDatagram, ParsesTheDocumentedMessage) {
  auto r = parse_attitude_datagram(
      R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":3.1,"pitch_deg":2.0,)"
      R"("yaw_deg":245.2,"rates_dps":[0.1,-0.2,0.05]})");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->utc_ns, 1661438700000000000);
  const auto e = r->euler();
  EXPECT_NEAR(core::rad2deg(e.roll), 3.1, 1e-9);
  EXPECT_NEAR(core::rad2deg(e.pitch), 2.0, 1e-9);
  EXPECT_NEAR(core::wrap_360(core::rad2deg(e.yaw)), 245.2, 1e-9);
  ASSERT_TRUE(r->body_rates_rps);
  EXPECT_NEAR(core::rad2deg(r->body_rates_rps->y()), -0.2, 1e-12);
  auto iso = parse_attitude_datagram(
      R"({"type":"attitude","utc":"2022-08-25T14:45:00Z","roll_deg":0,"pitch_deg":0,"yaw_deg":0})");
  ASSERT_TRUE(iso) << iso.error().message;
  EXPECT_EQ(iso->utc_ns, 1661438700000000000);
}

TEST(AttitudeDatagram, RejectsBadInputNamingTheField) {
  struct Case {
    const char* json;
    const char* names;
  };
  const Case cases[] = {
      {"not json", "JSON"},
      {"[1,2]", "object"},
      {R"({"type":"nav","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})",
       "type"},
      {R"({"type":"attitude","roll_deg":0,"pitch_deg":0,"yaw_deg":0})", "utc"},
      {R"({"type":"attitude","utc_ns":1.5,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})", "utc_ns"},
      {R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":200,"pitch_deg":0,"yaw_deg":0})",
       "roll_deg"},
      {R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":"x","yaw_deg":0})",
       "pitch_deg"},
      {R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0})", "yaw_deg"},
      {R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0,"yaw_deg":0,"rol":1})",
       "rol"},
      {R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0,"yaw_deg":0,"rates_dps":[1]})",
       "rates_dps"},
      {R"({"type":"attitude","utc":"yesterday","roll_deg":0,"pitch_deg":0,"yaw_deg":0})", "utc"},
      // Times no sample can have (and that would overflow the latency against the receive time).
      {R"({"type":"attitude","utc":"1722-08-25T14:45:00Z","roll_deg":0,"pitch_deg":0,"yaw_deg":0})",
       "1980-01-01"},
      {R"({"type":"attitude","utc_ns":-9223372036854775807,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})",
       "utc_ns"},
      {R"({"type":"attitude","utc_ns":5,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})", "utc"},
  };
  for (const Case& c : cases) {
    auto r = parse_attitude_datagram(c.json);
    ASSERT_FALSE(r) << c.json;
    EXPECT_NE(r.error().message.find(c.names), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(parse_attitude_datagram(std::string(2000, ' ')));
  // A valid object followed by a NUL and garbage: the whole datagram is the message.
  const std::string good =
      R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})";
  ASSERT_TRUE(parse_attitude_datagram(good));
  auto nul = parse_attitude_datagram(good + std::string("\0garbage", 8));
  ASSERT_FALSE(nul);
  EXPECT_NE(nul.error().message.find("NUL"), std::string::npos) << nul.error().message;
}

TEST(AttitudeDatagram, RandomBytesNeverCrash) {
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int> len(0, 200), byte(0, 255);
  const std::string prefix = R"({"type":"attitude","utc_ns":)";
  for (int i = 0; i < 5000; ++i) {
    std::string s = prefix;
    const int n = len(rng);
    for (int k = 0; k < n; ++k) s.push_back(static_cast<char>(byte(rng)));
    (void)parse_attitude_datagram(s);
  }
}

}  // namespace
}  // namespace aotrack::capture
