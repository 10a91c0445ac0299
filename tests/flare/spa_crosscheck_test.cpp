// Cross-check of compute_sun_position against an independent ephemeris: astropy (ERFA), through
// scripts/spa_crosscheck.py. Skips when Debian's python3-astropy is missing.
//
// Delta T: every sample is computed with Delta T = 69 s and Delta UT1 = 0, and the script imposes
// exactly these time scales on astropy (TT = UT + 69 s, UT1 = UTC), so the comparison is of the
// two ephemerides and reductions, not of two Delta T models (astropy's own TT - UTC differs by up
// to 37 s over 1950..2049, which would move the sun by up to 0.15 deg).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "flare/sun_position.h"

#ifndef AOTRACK_SOURCE_DIR
#error "AOTRACK_SOURCE_DIR (the repository root, as a string literal) must be defined"
#endif

namespace aotrack::flare {
namespace {

constexpr double kDeltaTSeconds = 69.0;
constexpr const char* kPython = "/usr/bin/python3";

struct Civil {
  std::int64_t y;
  int m, d;
};

// Proleptic Gregorian date of a day count from 1970-01-01 (Hinnant).
Civil civil_from_days(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const int d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  return {yoe + era * 400 + (m <= 2), m, d};
}

std::string iso_utc(std::int64_t unix_s) {
  const std::int64_t days = unix_s >= 0 ? unix_s / 86400 : -((-unix_s + 86399) / 86400);
  const std::int64_t sod = unix_s - days * 86400;
  const Civil c = civil_from_days(days);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04lld-%02d-%02dT%02lld:%02lld:%02lld",
                static_cast<long long>(c.y), c.m, c.d, static_cast<long long>(sod / 3600),
                static_cast<long long>(sod / 60 % 60), static_cast<long long>(sod % 60));
  return buf;
}

struct Sample {
  std::string utc_iso;
  SunObserver obs;
  double zenith_airless_deg;
  double azimuth_deg;
};

// n random instants in 1950..2049 (whole seconds) and places on the globe (uniform by area).
std::vector<Sample> make_samples(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::int64_t t0 = -631152000;  // 1950-01-01T00:00:00Z
  const std::int64_t t1 = 2524608000;  // 2050-01-01T00:00:00Z
  std::uniform_int_distribution<std::int64_t> instant(t0, t1 - 1);
  std::uniform_real_distribution<double> sinlat(-1.0, 1.0), lon(-180.0, 180.0), alt(0.0, 5000.0);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    const std::int64_t s = instant(rng);
    const SunObserver obs{std::asin(sinlat(rng)) * 180.0 / std::numbers::pi, lon(rng), alt(rng)};
    const double jd_ut = 2440587.5 + static_cast<double>(s) / 86400.0;
    const SunPosition p = compute_sun_position(jd_ut, 0.0, kDeltaTSeconds, obs, Atmosphere{});
    out.push_back({iso_utc(s), obs, 90.0 - p.elevation_airless_deg, p.azimuth_deg});
  }
  return out;
}

struct ScriptRun {
  int exit_code = -1;
  std::string output;
};

// Writes the samples as the script's CSV and runs it; returns its exit code and output.
ScriptRun run_crosscheck(const std::vector<Sample>& samples) {
  std::string path = (std::filesystem::temp_directory_path() / "spa_crosscheck_XXXXXX").string();
  const int fd = mkstemp(path.data());
  EXPECT_GE(fd, 0) << "mkstemp failed";
  if (fd < 0) return {};
  close(fd);
  {
    std::ofstream csv(path);
    csv << "utc_iso,lat_deg,lon_deg,alt_m,delta_t_s,zenith_airless_deg,azimuth_deg\n";
    char line[256];
    for (const Sample& s : samples) {
      std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.3f,%.3f,%.9f,%.9f\n", s.utc_iso.c_str(),
                    s.obs.lat_deg, s.obs.lon_deg, s.obs.elevation_m, kDeltaTSeconds,
                    s.zenith_airless_deg, s.azimuth_deg);
      csv << line;
    }
  }
  const std::string cmd = std::string(kPython) + " '" + AOTRACK_SOURCE_DIR +
                          "/scripts/spa_crosscheck.py' < '" + path + "' 2>&1";
  ScriptRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr) << cmd;
  if (pipe != nullptr) {
    std::array<char, 512> buf;
    while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) run.output += buf.data();
    const int status = pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::filesystem::remove(path);
  return run;
}

bool astropy_available() {
  const std::string cmd = std::string(kPython) + " -c 'import astropy' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

TEST(SpaCrosscheck, AgreesWithAstropyOver200RandomDatesAndPlaces) {
  if (!astropy_available()) GTEST_SKIP() << kPython << " cannot import astropy (python3-astropy)";
  const std::vector<Sample> samples = make_samples(200, 0x5a5a2003);
  const ScriptRun run = run_crosscheck(samples);
  std::cout << run.output;
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("RESULT n=200 "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("status=PASS"), std::string::npos) << run.output;
}

// The check has teeth: a 0.05 deg error in one zenith, or in one azimuth, fails it.
TEST(SpaCrosscheck, FailsWhenOneSampleIsOff) {
  if (!astropy_available()) GTEST_SKIP() << kPython << " cannot import astropy (python3-astropy)";
  std::vector<Sample> samples = make_samples(20, 7);
  samples[11].zenith_airless_deg += 0.05;
  ScriptRun run = run_crosscheck(samples);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("status=FAIL"), std::string::npos) << run.output;

  samples = make_samples(20, 7);
  const double s = std::sin(samples[5].zenith_airless_deg * std::numbers::pi / 180.0);
  samples[5].azimuth_deg = std::fmod(samples[5].azimuth_deg + 0.05 / std::max(s, 0.01), 360.0);
  run = run_crosscheck(samples);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("status=FAIL"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace aotrack::flare
