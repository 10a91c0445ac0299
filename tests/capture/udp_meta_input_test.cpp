// The live UDP meta input on real loopback sockets.
#include "capture/udp_meta_input.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <vector>

#include "core/angles.h"
#include "core/meta_feed.h"

namespace aotrack::capture {
namespace {

void send_udp(int port, const std::string& payload) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::close(fd);
}

std::string nmea(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", sum);
  return "$" + body + buf + "\r\n";
}

struct Collected {
  std::mutex m;
  std::condition_variable cv;
  std::vector<core::NavSample> nav;
  std::vector<core::AttitudeSample> att;
  std::vector<std::string> errors;
  // Waits on the condition (not a sleep): returns false after a generous safety timeout.
  bool wait_for(std::size_t n_nav, std::size_t n_att, std::size_t n_err) {
    std::unique_lock<std::mutex> l(m);
    return cv.wait_for(l, std::chrono::seconds(20), [&] {
      return nav.size() >= n_nav && att.size() >= n_att && errors.size() >= n_err;
    });
  }
};

UdpMetaInput::Sink sink_for(Collected& c) {
  UdpMetaInput::Sink s;
  s.nav = [&c](const core::NavSample& n) {
    std::lock_guard<std::mutex> l(c.m);
    c.nav.push_back(n);
    c.cv.notify_all();
  };
  s.attitude = [&c](const core::AttitudeSample& a) {
    std::lock_guard<std::mutex> l(c.m);
    c.att.push_back(a);
    c.cv.notify_all();
  };
  s.error = [&c](const std::string& e) {
    std::lock_guard<std::mutex> l(c.m);
    c.errors.push_back(e);
    c.cv.notify_all();
  };
  return s;
}

TEST(UdpMetaInput, ReceivesNmeaAndAttitudeOnLoopback) {
  const core::UtcNs day = core::days_from_civil(2022, 8, 25) * core::kNsPerDay;
  core::ManualClock clock(day + (14 * 3600 + 45 * 60) * core::kNsPerSecond + 200'000'000);
  Collected c;
  UdpMetaInputConfig cfg;
  cfg.nmea_port = 0;
  cfg.attitude_port = 0;
  UdpMetaInput in(cfg, sink_for(c), clock);
  auto started = in.start();
  ASSERT_TRUE(started) << started.error().message;
  ASSERT_GT(in.nmea_port(), 0);
  ASSERT_GT(in.attitude_port(), 0);
  send_udp(in.nmea_port(),
           nmea("GPGSV,3,1,11,03,03,111,00") +
               nmea("GNGGA,144500.00,4657.000,N,00727.000,E,1,12,0.8,2240.0,M,48.5,M,,"));
  send_udp(in.attitude_port(),
           R"({"type":"attitude","utc_ns":)" +
               std::to_string(day + (14 * 3600 + 45 * 60) * core::kNsPerSecond) +
               R"(,"roll_deg":3,"pitch_deg":2,"yaw_deg":245})");
  send_udp(in.attitude_port(), "{\"type\":\"attitude\"");  // truncated: counted error
  send_udp(in.nmea_port(), "$GNGGA,garbage*00\r\n");       // bad checksum: counted error
  ASSERT_TRUE(c.wait_for(1, 1, 2));
  in.stop();
  EXPECT_EQ(c.nav[0].utc_ns, day + (14 * 3600 + 45 * 60) * core::kNsPerSecond);
  EXPECT_NEAR(c.nav[0].position.alt_m, 2240.0 + 48.5, 1e-9);
  EXPECT_NEAR(core::rad2deg(c.nav[0].position.lat_rad), 46.95, 1e-9);
  EXPECT_NEAR(core::rad2deg(c.att[0].euler().roll), 3.0, 1e-9);
  EXPECT_EQ(in.counters().parse_errors.load(), 2u);
  EXPECT_EQ(in.counters().ignored_sentences.load(), 1u);  // the GSV sentence
  EXPECT_EQ(in.counters().last_latency_ns.load(), 200'000'000);
}

TEST(UdpMetaInput, SharedPortAcceptsBothKinds) {
  core::ManualClock clock(1'661'438'700'000'000'000);  // 2022-08-25T14:45:00Z
  Collected c;
  // Find a free port by binding an ephemeral one first.
  UdpMetaInputConfig probe_cfg;
  probe_cfg.nmea_port = 0;
  UdpMetaInput probe(probe_cfg, {}, clock);
  ASSERT_TRUE(probe.start());
  const int port = probe.nmea_port();
  probe.stop();
  UdpMetaInputConfig cfg;
  cfg.nmea_port = port;
  cfg.attitude_port = port;
  UdpMetaInput in(cfg, sink_for(c), clock);
  auto started = in.start();
  ASSERT_TRUE(started) << started.error().message;
  send_udp(
      port,
      R"({"type":"attitude","utc_ns":1661438700000000000,"roll_deg":0,"pitch_deg":0,"yaw_deg":0})");
  send_udp(port, nmea("GPGGA,144500.00,4657.000,N,00727.000,E,1,12,0.8,500.0,M,,M,,"));
  ASSERT_TRUE(c.wait_for(1, 1, 0));
}

TEST(UdpMetaInput, BindErrorNamesAddressAndPort) {
  core::ManualClock clock(0);
  UdpMetaInputConfig cfg;
  cfg.bind_address = "not-an-ip";
  cfg.nmea_port = 0;
  UdpMetaInput in(cfg, {}, clock);
  auto r = in.start();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not-an-ip"), std::string::npos);
}

// Every datagram is accounted for: a sample, an ignored sentence, or a counted parse error.
TEST(UdpMetaInput, EveryDatagramIsCounted) {
  core::ManualClock clock(1'661'438'700'000'000'000);
  int samples = 0;
  UdpMetaInput::Sink sink;
  sink.nav = [&](const core::NavSample&) { ++samples; };
  sink.attitude = [&](const core::AttitudeSample&) { ++samples; };
  UdpMetaInput in(UdpMetaInputConfig{}, sink, clock);
  const std::string good_gga =
      nmea("GPGGA,144500,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  const std::string cases[] = {"",
                               "\r\n\r\n",
                               "   ",
                               "{",
                               "{\"type\":\"attitude\"}",
                               "$GPGGA,garbage*00",
                               nmea("GPGSV,1,1,00"),
                               good_gga};
  for (const std::string& d : cases) {
    const auto& c = in.counters();
    const std::uint64_t e0 = c.parse_errors, i0 = c.ignored_sentences;
    const int s0 = samples;
    in.handle_datagram(d, true, clock.now());
    EXPECT_TRUE(samples > s0 || c.parse_errors > e0 || c.ignored_sentences > i0)
        << "datagram '" << d << "' was neither used nor counted";
  }
  EXPECT_EQ(samples, 1);
  EXPECT_EQ(in.counters().datagrams, 8u);
}

// One sample stamped far from its arrival (a clock ahead, a wrong date, a replayed log) is
// rejected with its reason and counted; the good samples after it reach the meta feed, which
// stays valid at the frames' times.
TEST(UdpMetaInput, SamplesStampedFarFromTheirArrivalAreRejectedAndHideNothing) {
  core::ManualClock clock(1'661'438'700'000'000'000);  // 2022-08-25T14:45:00Z
  core::MetaFeedOptions mopt;
  mopt.edge_tolerance_ns = 1'000'000'000;
  core::MetaFeed feed(mopt);
  std::vector<std::string> errors;
  UdpMetaInput::Sink sink;
  sink.nav = [&](const core::NavSample& s) { feed.push_nav(s); };
  sink.attitude = [&](const core::AttitudeSample& s) { feed.push_attitude(s); };
  sink.error = [&](const std::string& e) { errors.push_back(e); };
  UdpMetaInput in(UdpMetaInputConfig{}, sink, clock);
  auto attitude = [](std::int64_t utc_ns) {
    return R"({"type":"attitude","utc_ns":)" + std::to_string(utc_ns) +
           R"(,"roll_deg":0,"pitch_deg":2,"yaw_deg":90})";
  };
  const std::int64_t t0 = clock.now();
  in.handle_datagram(attitude(t0 + 10'000'000'000), false, clock.now());        // +10 s
  in.handle_datagram(attitude(4'070'908'800'000'000'000), false, clock.now());  // 2099
  in.handle_datagram(attitude(t0 - 3'600'000'000'000), false, clock.now());     // an hour old
  in.handle_datagram(nmea("GPGGA,154500,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), true,
                     clock.now());  // time of day an hour ahead
  EXPECT_EQ(in.counters().rejected_future.load(), 3u);
  EXPECT_EQ(in.counters().rejected_stale.load(), 1u);
  EXPECT_EQ(in.counters().parse_errors.load(), 4u);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("10.0 s ahead of its arrival"), std::string::npos) << errors[0];
  EXPECT_NE(errors[2].find("behind its arrival"), std::string::npos) << errors[2];
  // Then a second of good samples at 50 Hz (attitude) and 5 Hz (GGA).
  for (int i = 0; i <= 50; ++i) {
    clock.set(t0 + i * 20'000'000);
    in.handle_datagram(attitude(clock.now()), false, clock.now());
    if (i % 10 == 0) {
      char gga[96];
      std::snprintf(gga, sizeof gga,
                    "GPGGA,1445%02d.%02d,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", i / 50,
                    (i % 50) * 2);
      in.handle_datagram(nmea(gga), true, clock.now());
    }
  }
  EXPECT_EQ(in.counters().attitude_samples.load(), 51u);
  EXPECT_EQ(in.counters().nav_samples.load(), 6u);
  const core::FrameMeta m = feed.at(t0 + 950'000'000);
  EXPECT_TRUE(m.valid()) << core::meta_flags_to_string(m.flags);
}

TEST(UdpMetaInput, GgaWithoutAFixIsCountedAsRejected) {
  core::ManualClock clock(1'661'438'700'000'000'000);
  std::vector<std::string> errors;
  UdpMetaInput::Sink sink;
  sink.error = [&](const std::string& e) { errors.push_back(e); };
  UdpMetaInput in(UdpMetaInputConfig{}, sink, clock);
  in.handle_datagram(nmea("GPGGA,144500,4807.038,N,01131.000,E,0,00,99.9,545.4,M,46.9,M,,"), true,
                     clock.now());
  EXPECT_EQ(in.counters().parse_errors.load(), 1u);
  EXPECT_EQ(in.counters().nav_samples.load(), 0u);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("without a fix"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace aotrack::capture
