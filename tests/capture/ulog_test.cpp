#include "capture/ulog.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "capture/log_import.h"
#include "core/angles.h"
#include "tests/capture/ulog_test_builder.h"

namespace aotrack::capture {
namespace {

namespace fs = std::filesystem;
using test::UlogBuilder;

const fs::path kLog = fs::path(AOTRACK_SHARED_DATA_DIR) / "flight_logs/px4_sample_log_small.ulg";

TEST(Ulog, RealSampleLogFigures) {
  if (!fs::exists(kLog)) GTEST_SKIP() << "PX4 sample log not found at " << kLog;
  auto log = read_ulog(kLog);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->version, 1);
  EXPECT_EQ(log->start_timestamp_us, 20309082u);
  EXPECT_EQ(log->info_string("sys_name"), std::optional<std::string>("PX4"));
  EXPECT_EQ(log->corrupt_regions, 0);
  EXPECT_EQ(log->dropouts, 1);
  const UlogSubscription* att = log->find("vehicle_attitude");
  ASSERT_NE(att, nullptr);
  EXPECT_EQ(att->records.size(), 1298u);
  const UlogSubscription* gps = log->find("vehicle_gps_position");
  ASSERT_NE(gps, nullptr);
  EXPECT_EQ(gps->records.size(), 32u);

  auto m = import_ulog(*log);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->attitude.size(), 1298u);
  EXPECT_EQ(m->nav.size(), 32u);
  EXPECT_EQ(m->best_fix, core::kFix3D);
  EXPECT_EQ(m->gps_without_fix, 0);
  for (const auto& s : m->nav) EXPECT_EQ(s.fix, core::kFix3D);
  // Trondheim, standing still.
  EXPECT_NEAR(core::rad2deg(m->nav.front().position.lat_rad), 63.4170622, 1e-7);
  EXPECT_NEAR(core::rad2deg(m->nav.front().position.lon_rad), 10.4082151, 1e-7);
  EXPECT_NEAR(m->nav.front().position.alt_m, 106.766, 1e-3);
  EXPECT_EQ(core::format_utc(m->nav.front().utc_ns).substr(0, 23), "2021-04-21T06:30:58.613");
  EXPECT_EQ(core::format_utc(m->attitude.front().utc_ns).substr(0, 23), "2021-04-21T06:30:58.468");
  EXPECT_NEAR(m->utc_offset_spread_s, 0.018, 0.001);  // GPS time vs boot clock jitter
  // The first attitude: level within ~1 deg, heading 13.9 deg.
  const auto e = m->attitude.front().euler();
  EXPECT_NEAR(core::rad2deg(e.roll), 1.08, 0.01);
  EXPECT_NEAR(core::rad2deg(e.pitch), -0.11, 0.01);
  EXPECT_NEAR(core::rad2deg(e.yaw), 13.88, 0.01);
}

std::string minimal_log() {
  UlogBuilder b;
  b.format(test::kAttitudeFormat).format(test::kGpsFormat).info("char[3] sys_name", "SIM");
  b.subscribe(1, "vehicle_attitude").subscribe(2, "vehicle_gps_position");
  // yaw +90 deg about NED down: q_NB = (cos 45, 0, 0, sin 45).
  const float c = static_cast<float>(std::cos(core::kPi / 4));
  b.data(1, test::attitude_record(2'000'000, c, 0, 0, c));
  b.data(2, test::gps_record(2'500'000, 1'600'000'000'000'000ULL, 47.0, 8.0, 500.0, 3));
  b.data(1, test::attitude_record(3'000'000, 1, 0, 0, 0));
  b.data(2, test::gps_record(3'500'000, 1'600'000'001'000'000ULL, 47.001, 8.0, 501.0, 1));
  return b.bytes();
}

TEST(Ulog, SyntheticLogParsesAndImports) {
  auto log = parse_ulog(minimal_log(), "mini.ulg");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->start_timestamp_us, 1000u);
  auto topic = UlogTopic::open(*log, "vehicle_attitude");
  ASSERT_TRUE(topic) << topic.error().message;
  EXPECT_EQ(topic->size(), 2u);
  EXPECT_EQ(topic->format().size, 8u + 16 + 16 + 1 + 7);
  EXPECT_EQ(topic->u64(0, "timestamp"), std::optional<std::uint64_t>(2'000'000));
  EXPECT_FALSE(topic->number(0, "_padding0", 0));  // not in the logged bytes
  EXPECT_FALSE(topic->number(0, "q", 4));          // beyond the array
  EXPECT_FALSE(topic->number(0, "no_such_field"));

  auto m = import_ulog(*log);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->attitude.size(), 2u);
  EXPECT_NEAR(core::rad2deg(m->attitude[0].euler().yaw), 90.0, 1e-5);
  // Boot 2.5 s <-> UTC 1600000000 s: attitude at boot 2.0 s is 0.5 s earlier.
  EXPECT_EQ(m->attitude[0].utc_ns, 1'599'999'999'500'000'000LL);
  ASSERT_EQ(m->nav.size(), 1u);  // the second GPS record has no fix
  EXPECT_EQ(m->gps_without_fix, 1);
  EXPECT_NEAR(core::rad2deg(m->nav[0].position.lat_rad), 47.0, 1e-7);
  EXPECT_NEAR(m->nav[0].position.alt_m, 500.0, 1e-3);
  ASSERT_TRUE(m->nav[0].vel_ned_mps);
  EXPECT_FLOAT_EQ(static_cast<float>(m->nav[0].vel_ned_mps->y()), 2.0f);
}

TEST(Ulog, BadMagicAndUnknownIncompatFlagsAreErrors) {
  auto bad = parse_ulog("not a ulog file at all", "x.ulg");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("x.ulg"), std::string::npos);
  std::string s = minimal_log();
  s[16 + 3 + 8 + 1] = '\x01';  // incompat_flags[1]
  EXPECT_FALSE(parse_ulog(s, "x.ulg"));
}

TEST(Ulog, TruncatedFileKeepsWhatWasCompleteAndWarns) {
  const std::string full = minimal_log();
  for (std::size_t cut = 16; cut < full.size(); cut += 7) {
    auto log = parse_ulog(full.substr(0, cut), "cut.ulg");
    ASSERT_TRUE(log) << cut;
    if (const auto* s = log->find("vehicle_attitude")) {
      EXPECT_LE(s->records.size(), 2u);
    }
  }
  auto log = parse_ulog(full.substr(0, full.size() - 5), "cut.ulg");
  ASSERT_TRUE(log);
  ASSERT_FALSE(log->warnings.empty());
  EXPECT_NE(log->warnings.back().message.find("cut short"), std::string::npos);
}

TEST(Ulog, CorruptBytesAreSkippedToTheNextSyncMarker) {
  UlogBuilder b;
  b.format(test::kAttitudeFormat).subscribe(1, "vehicle_attitude");
  b.data(1, test::attitude_record(1, 1, 0, 0, 0));
  b.raw(std::string("\x05\x00\x7f\x01\x02\x03\x04\x05\x06", 9));  // type 0x7f: not a message
  b.message('S', std::string("\x2F\x73\x13\x20\x25\x0C\xBB\x12", 8));
  b.data(1, test::attitude_record(2, 1, 0, 0, 0));
  auto log = parse_ulog(b.bytes(), "corrupt.ulg");
  ASSERT_TRUE(log);
  EXPECT_EQ(log->corrupt_regions, 1);
  EXPECT_EQ(log->find("vehicle_attitude")->records.size(), 2u);
}

TEST(Ulog, SyncMarkerRightAfterCorruptByteStillMovesForward) {
  // Found by fuzz_ulog (a timeout): the sync magic one byte after a corrupt header made the
  // reader step back to the same place forever.
  UlogBuilder b;
  b.format(test::kAttitudeFormat).subscribe(1, "vehicle_attitude");
  b.raw(std::string("\x05\x2F\x73\x13\x20\x25\x0C\xBB\x12", 9));
  b.data(1, test::attitude_record(2, 1, 0, 0, 0));
  auto log = parse_ulog(b.bytes(), "sync.ulg");
  ASSERT_TRUE(log);
  EXPECT_EQ(log->corrupt_regions, 1);
  EXPECT_EQ(log->find("vehicle_attitude")->records.size(), 1u);
}

TEST(Ulog, NestedFormatsResolveAndCyclesDoNot) {
  UlogBuilder b;
  b.format("inner:float a;float b;");
  b.format("outer:uint64_t timestamp;inner[2] pair;uint8_t x;");
  b.format("loop_a:loop_b x;");
  b.format("loop_b:loop_a y;");
  b.subscribe(1, "outer").subscribe(2, "loop_a");
  std::string rec = UlogBuilder::le(std::uint64_t{5});
  for (float v : {1.f, 2.f, 3.f, 4.f}) rec += UlogBuilder::le(v);
  rec.push_back('\x09');
  b.data(1, rec);
  auto log = parse_ulog(b.bytes(), "nested.ulg");
  ASSERT_TRUE(log);
  auto outer = UlogTopic::open(*log, "outer");
  ASSERT_TRUE(outer) << outer.error().message;
  EXPECT_EQ(outer->format().size, 8u + 16 + 1);
  EXPECT_EQ(outer->number(0, "x"), std::optional<double>(9.0));
  EXPECT_FALSE(UlogTopic::open(*log, "loop_a"));
  EXPECT_FALSE(UlogTopic::open(*log, "vehicle_attitude"));
}

TEST(Ulog, TimestampsOutsideTheUtcRangeAreSkipped) {
  // Found by fuzz_ulog: a boot timestamp near 2^64 overflowed the UTC conversion.
  UlogBuilder b;
  b.format(test::kAttitudeFormat).format(test::kGpsFormat);
  b.subscribe(1, "vehicle_attitude").subscribe(2, "vehicle_gps_position");
  b.data(2, test::gps_record(1'000'000, 1'600'000'000'000'000ULL, 47, 8, 500, 3));
  b.data(1, test::attitude_record(0xFFFFFFFFFFFF0000ULL, 1, 0, 0, 0));
  b.data(1, test::attitude_record(1'000'000, 1, 0, 0, 0));
  auto log = parse_ulog(b.bytes(), "huge.ulg");
  ASSERT_TRUE(log);
  auto m = import_ulog(*log);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->attitude.size(), 1u);
  EXPECT_EQ(m->rows_rejected, 1);
}

TEST(LogImport, SuggestedGapOfTimesFarApartDoesNotOverflow) {
  // Found by fuzz_ulog: consecutive samples 9.6e18 ns apart (a GPS time near -8e18 ns), whose
  // int64 difference overflowed. The median interval decides; the huge one is just the largest.
  const std::vector<core::UtcNs> t{-7'970'149'207'962'304'000LL, 1'600'000'000'400'000'000LL,
                                   1'600'000'000'500'000'000LL, 1'600'000'000'600'000'000LL};
  EXPECT_DOUBLE_EQ(suggest_max_gap_s(t), 2.5 * 0.1);
}

TEST(Ulog, MissingTopicsAreClearErrors) {
  UlogBuilder b;
  b.format(test::kAttitudeFormat).subscribe(1, "vehicle_attitude");
  auto log = parse_ulog(b.bytes(), "nogps.ulg");
  ASSERT_TRUE(log);
  auto m = import_ulog(*log);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("vehicle_gps_position"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::capture
