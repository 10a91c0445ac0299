// Fault injection against the real binary: degenerate and hostile inputs (tiny and broken
// images, a decompression bomb, a truncated DTM, duplicate config keys, bad addresses), faults
// while running (a disk that is full, a reader that closes the pipe, a 24 h gap in the frame
// times interrupted by SIGTERM, idle HTTP clients) and broken logs to import. Each case asserts
// the documented outcome: the exit code, the error text naming the file, field or line, the
// counters in the closing summary. Nothing may abort, hang or lose output in silence.
#include <arpa/inet.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/app/run_command.h"
#include "tests/file_text.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;
using test::slurp;
using test::spit;

const std::string kBin = AOTRACK_BINARY;
const fs::path kSrc = AOTRACK_SOURCE_DIR;

int count_lines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

// A PNG whose header declares w x h 8-bit grey and whose data is a deflate stream of `rows`
// zero rows: a few KB that decode to gigabytes when w x h is large.
std::string png_bomb(std::uint32_t w, std::uint32_t h, std::uint32_t rows) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string td = type + data;
    const auto crc = static_cast<std::uint32_t>(
        ::crc32(0, reinterpret_cast<const Bytef*>(td.data()), static_cast<uInt>(td.size())));
    return be32(static_cast<std::uint32_t>(data.size())) + td + be32(crc);
  };
  const std::string raw(static_cast<std::size_t>(w + 1) * rows, '\0');
  uLongf n = ::compressBound(static_cast<uLong>(raw.size()));
  std::string z(n, '\0');
  ::compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(raw.data()),
              static_cast<uLong>(raw.size()), 9);
  z.resize(n);
  const std::string ihdr = be32(w) + be32(h) + std::string{8, 0, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) +
         chunk("IEND", "");
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("aotrack_faults_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 2-s head-on (21 frames at 10 Hz, camera "left") in dir_/seq: at 160x120 the intruder is
  // below a pixel (no tracks), at 640x480 it is tracked from the first frame.
  fs::path simulate(double duration_s = 2.0, const std::string& size = "160x120") {
    const fs::path seq = dir_ / "seq";
    const auto r =
        run_command(kBin + " sim " + (kSrc / "tests/data/scenarios/short_headon.yaml").string() +
                    " --out " + seq.string() + " --size " + size + " --camera left" +
                    " --quiet --overwrite --duration " + std::to_string(duration_s));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return seq;
  }
  fs::path frame(const fs::path& seq, int i) const {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    return seq / "frames/left" / name;
  }
  // `aotrack run` on a replay as fast as possible with the project's config.
  test::CommandOutput run_replay(const fs::path& seq, const std::string& extra,
                                 const std::string& config = "") {
    return run_command(kBin + " run --config " +
                       (config.empty() ? (kSrc / "config/aotrack.yaml").string() : config) +
                       " --source replay:" + seq.string() + " --speed max --summary-json " +
                       (dir_ / "summary.json").string() + " " + extra);
  }
  nlohmann::json summary() const { return nlohmann::json::parse(slurp(dir_ / "summary.json")); }
  // The project's config with `yaml` appended (later keys are new top-level keys).
  fs::path config_with(const std::string& yaml) {
    std::string base = slurp(kSrc / "config/aotrack.yaml");
    // Camera files resolve beside the config: keep it in the config folder's terms.
    base = std::regex_replace(base, std::regex("file: cameras/"),
                              "file: " + (kSrc / "config/cameras/").string());
    const fs::path p = dir_ / "aotrack.yaml";
    spit(p, base + "\n" + yaml);
    return p;
  }

  fs::path dir_;
};

// --- 1. degenerate image sizes ------------------------------------------------------------

TEST_F(Faults, ImagesBelowTheMinimumSizeAreRejectedNamingTheFile) {
  for (const cv::Size s : {cv::Size(1, 1), cv::Size(2, 2), cv::Size(1, 480), cv::Size(640, 1),
                           cv::Size(100, 3), cv::Size(15, 64)}) {
    const fs::path img =
        dir_ / ("tiny_" + std::to_string(s.width) + "x" + std::to_string(s.height) + ".png");
    ASSERT_TRUE(cv::imwrite(img.string(), cv::Mat(s, CV_8UC1, cv::Scalar(90))));
    for (const std::string cmd : {"flare", "detect"}) {
      const auto r = run_command(kBin + " " + cmd + " --image " + img.string() + " --hfov-deg 30");
      EXPECT_EQ(r.exit_code, 2) << cmd << " " << img << ": " << r.err;
      EXPECT_NE(r.err.find(img.string()), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("each side must be 16..65536 px"), std::string::npos) << r.err;
    }
  }
  // The smallest accepted size runs through both.
  const fs::path ok = dir_ / "min.png";
  ASSERT_TRUE(cv::imwrite(ok.string(), cv::Mat(16, 16, CV_8UC1, cv::Scalar(90))));
  EXPECT_EQ(run_command(kBin + " detect --image " + ok.string() + " --previous " + ok.string() +
                        " --hfov-deg 30")
                .exit_code,
            0);
}

TEST_F(Faults, SequenceWithATinyCameraIsAnErrorBeforeAnyFrame) {
  const fs::path seq = simulate();
  std::string yaml = slurp(seq / "sequence.yaml");
  yaml = std::regex_replace(yaml, std::regex("width: 160"), "width: 3");
  yaml = std::regex_replace(yaml, std::regex("height: 120"), "height: 3");
  yaml = std::regex_replace(yaml, std::regex("cx: [0-9.]+"), "cx: 1");
  yaml = std::regex_replace(yaml, std::regex("cy: [0-9.]+"), "cy: 1");
  spit(seq / "sequence.yaml", yaml);
  const auto info = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.out.find("width 3 outside 16..65536"), std::string::npos) << info.out << info.err;
  const auto run = run_replay(seq, "--tracks /dev/null");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("width 3 outside 16..65536"), std::string::npos) << run.err;
}

// --- 2. a 24 h gap in the frame times, then SIGTERM -----------------------------------------

TEST_F(Faults, SigtermDuringATimestampGapStopsAtOnceWithTheSummaryAndTheTracks) {
  const fs::path seq = simulate(2.0, "640x480");
  // Frames 10.. a day later.
  const fs::path ts = seq / "frames/left/timestamps.csv";
  std::istringstream in(slurp(ts));
  std::ostringstream out;
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    const long long index = std::stoll(line.substr(0, comma));
    long long t = std::stoll(line.substr(comma + 1));
    if (index >= 10) t += 86'400'000'000'000LL;
    out << index << "," << t << "\n";
  }
  spit(ts, out.str());
  const auto info = run_command(kBin + " info " + seq.string());
  EXPECT_NE(info.out.find("gap of 86400.100 s"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("before frame_index 10"), std::string::npos) << info.out;

  const fs::path tracks = dir_ / "tracks.jsonl";
  const std::string cmd =
      "exec " + kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
      " --source replay:" + seq.string() + " --speed 1 --tracks " + tracks.string() +
      " --summary-json " + (dir_ / "summary.json").string() + " 2>" + (dir_ / "err.txt").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The first 10 frames take 1 s of replay; then the daemon waits for the next day.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const int lines_before_stop = count_lines(tracks);
  ::kill(pid, SIGTERM);
  int status = 0;
  bool exited = false;
  for (int i = 0; i < 300 && !exited; ++i) {  // up to 30 s: a hang fails, it does not block
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(exited) << "the daemon ignored SIGTERM during the gap";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(dir_ / "err.txt");
  const auto s = summary();
  EXPECT_TRUE(s["stopped_early"].get<bool>());
  EXPECT_EQ(s["frames"]["completed"], 10);
  // Every line the tracker produced was on disk before the stop (written frame by frame).
  EXPECT_GT(lines_before_stop, 0);
  EXPECT_EQ(count_lines(tracks), s["track_lines"].get<int>());
  EXPECT_EQ(lines_before_stop, s["track_lines"].get<int>());
}

// --- 4. track output that cannot be written ---------------------------------------------------

TEST_F(Faults, TracksToAFullDiskFailTheRunAndAreCounted) {
  const fs::path seq = simulate(2.0, "640x480");
  const auto r = run_replay(seq, "--tracks /dev/full");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full: No space left on device"), std::string::npos) << r.err;
  const auto s = summary();
  EXPECT_GT(s["outputs"]["track_lines_lost"].get<int>(), 0);
  EXPECT_EQ(s["outputs"]["track_lines"], 0);
  EXPECT_EQ(s["track_lines"], 0);
  EXPECT_EQ(s["state"], "degraded");
  EXPECT_NE(s["problems"].dump().find("track lines lost"), std::string::npos) << s.dump(2);
}

TEST_F(Faults, TracksToAClosedPipeFailTheRun) {
  const fs::path seq = simulate(2.0, "640x480");
  const fs::path rc = dir_ / "rc";
  run_command(
      "(" + kBin + " run --config " + (kSrc / "config/aotrack.yaml").string() +
      " --source replay:" + seq.string() + " --speed max --tracks - --summary-json " +
      (dir_ / "summary.json").string() + " 2>" + (dir_ / "err.txt").string() + "; echo $? > " +
      rc.string() +
      ") | true");  // the reader is gone before the daemon's first line (start-up takes longer)
  const std::string err = slurp(dir_ / "err.txt");
  EXPECT_EQ(std::stoi(slurp(rc)), 1) << err;
  EXPECT_NE(err.find("stdout: Broken pipe"), std::string::npos) << err;
  EXPECT_GT(summary()["outputs"]["track_lines_lost"].get<int>(), 0);
}

TEST_F(Faults, TrackDatagramsToNoListenerAreCountedAndReported) {
  const fs::path seq = simulate(2.0, "640x480");
  // A port nobody listens on: bind one, note it, close it.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(fd);
  const fs::path cfg =
      config_with("");  // outputs.tracks_udp through the file: there is no command-line flag
  std::string text = slurp(cfg);
  text = std::regex_replace(text, std::regex("  # tracks_udp: .*"),
                            "  tracks_udp: 127.0.0.1:" + std::to_string(port));
  spit(cfg, text);
  const auto r = run_replay(seq, "--tracks /dev/null", cfg.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;  // datagrams are fire-and-forget: counted, not fatal
  const auto s = summary();
  EXPECT_GT(s["outputs"]["udp_errors"].get<int>(), 0) << s.dump(2);
  EXPECT_NE(r.err.find("Connection refused"), std::string::npos) << r.err;
}

TEST_F(Faults, BadAddressesAndPortsAreConfigErrorsNamingTheKey) {
  const fs::path seq = simulate();
  const std::pair<std::string, std::string> cases[] = {
      {"outputs_udp_port", "127.0.0.1:99999"},
      {"outputs_udp_ip", "999.1.1.1:5005"},
  };
  for (const auto& [name, value] : cases) {
    const fs::path cfg = config_with("");
    std::string text = slurp(cfg);
    text = std::regex_replace(text, std::regex("  # tracks_udp: .*"), "  tracks_udp: " + value);
    spit(cfg, text);
    const auto r = run_replay(seq, "--tracks /dev/null", cfg.string());
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("key 'outputs.tracks_udp'"), std::string::npos) << name << ": " << r.err;
  }
  const fs::path cfg = config_with("");
  std::string text = slurp(cfg);
  text = std::regex_replace(text, std::regex("bind_address: 127.0.0.1"), "bind_address: 999.1.1.1");
  spit(cfg, text);
  const auto r = run_replay(seq, "--tracks /dev/null", cfg.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("'999.1.1.1' is not an IPv"), std::string::npos) << r.err;
}

// --- 5. a decompression bomb among the frames ------------------------------------------------

TEST_F(Faults, ADecompressionBombIsRefusedFromItsHeaderWithoutDecoding) {
  const fs::path seq = simulate();
  spit(frame(seq, 10), png_bomb(30000, 30000, 2000));
  const auto r = run_replay(seq, "--tracks /dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;  // one bad frame of 21: counted, the run goes on
  EXPECT_NE(r.err.find("frame is 30000x30000 (its header; not decoded), expected 160x120"),
            std::string::npos)
      << r.err;
  const auto s = summary();
  EXPECT_EQ(s["frames"]["failed"], 1);
  EXPECT_EQ(s["frames"]["completed"], 20);
}

// --- 6. a truncated DTM ----------------------------------------------------------------------

TEST_F(Faults, ATruncatedDtmIsNeverReportedHealthy) {
  // A real GeoTIFF written by GDAL (geographic, 400 x 400 posts around the simulated flight),
  // cut to a quarter of its length.
  GDALAllRegister();
  const fs::path full = dir_ / "dem_full.tif";
  {
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    ASSERT_NE(gtiff, nullptr);
    GDALDataset* ds = gtiff->Create(full.c_str(), 400, 400, 1, GDT_Int16, nullptr);
    ASSERT_NE(ds, nullptr);
    double gt[6] = {8.4, 0.001, 0, 47.5, 0, -0.001};
    ds->SetGeoTransform(gt);
    ds->SetProjection(
        "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
        "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]");
    std::vector<std::int16_t> z(400 * 400, 450);
    ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, 400, 400, z.data(), 400, 400,
                                             GDT_Int16, 0, 0),
              CE_None);
    GDALClose(ds);
  }
  const std::string bytes = slurp(full);
  const fs::path cut = dir_ / "dem_cut.tif";
  spit(cut, bytes.substr(0, bytes.size() / 4));

  const auto sky = run_command(kBin + " skymask --dtm " + cut.string() +
                               " --hfov-deg 60 --width 160 --height 120 --lat 47.3 --lon 8.6"
                               " --alt 1100 --roll 0 --pitch 0 --yaw 0 --out " +
                               (dir_ / "m.png").string());
  EXPECT_NE(sky.exit_code, 0);
  EXPECT_NE(sky.err.find("truncated or corrupt"), std::string::npos) << sky.err;

  const fs::path seq = simulate();
  spit(seq / "sequence.yaml", slurp(seq / "sequence.yaml") + "dtm: " + cut.string() + "\n");
  const auto info = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.out.find("cannot read its posts"), std::string::npos) << info.out;
  const auto r = run_replay(seq, "--tracks /dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;  // degraded, not stopped
  const auto s = summary();
  EXPECT_FALSE(s["dtm_available"].get<bool>());
  EXPECT_EQ(s["state"], "degraded");
  EXPECT_NE(s["faults"].dump().find("cannot read its posts"), std::string::npos) << s.dump(2);
  // A text file named as the DTM is an error in info too.
  spit(dir_ / "dem.tif", "not a raster\n");
  std::string yaml = slurp(seq / "sequence.yaml");
  yaml = std::regex_replace(yaml, std::regex("dtm: .*"), "dtm: " + (dir_ / "dem.tif").string());
  spit(seq / "sequence.yaml", yaml);
  const auto info2 = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(info2.exit_code, 1);
  EXPECT_NE(info2.out.find("not a raster GDAL can open"), std::string::npos) << info2.out;
}

// --- 7, 8. config keys ignored in silence; duplicate keys ------------------------------------

TEST_F(Faults, ConfigCamerasAReplayDoesNotUseAreSaid) {
  const fs::path seq = simulate();
  const auto r = run_replay(seq, "--tracks /dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("config camera 'nose' (3296x2472) is not in the sequence (cameras: left "
                       "160x120)"),
            std::string::npos)
      << r.err;
}

TEST_F(Faults, DuplicateYamlKeysAreErrorsWithBothLines) {
  const fs::path cfg = config_with("log_level: debug\n");  // the file already has log_level
  const auto r = run_command(kBin + " run --config " + cfg.string() + " --max-frames 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("key 'log_level': duplicate key (first at line"), std::string::npos)
      << r.err;
  const fs::path seq = simulate();
  spit(seq / "sequence.yaml", slurp(seq / "sequence.yaml") + "name: \"again\"\n");
  const auto info = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.out.find("key 'name': duplicate key (first at line 3)"), std::string::npos)
      << info.out;
}

// --- 10, 11. broken frames: info finds every one; a replay of unreadable frames fails ---------

TEST_F(Faults, InfoChecksEveryFramesHeaderAndTheMetaFiles) {
  const fs::path seq = simulate();
  const std::string good = slurp(frame(seq, 3));
  spit(frame(seq, 3), good.substr(0, good.size() / 2));  // truncated
  spit(frame(seq, 4), "");                               // zero bytes
  spit(frame(seq, 5), std::string(3000, '\x5a'));        // no image at all
  ASSERT_TRUE(cv::imwrite(frame(seq, 6).string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(1))));
  spit(frame(seq, 7), png_bomb(30000, 30000, 10));                    // oversized
  spit(seq / "attitude.csv", "utc_ns,roll_deg,pitch_deg,yaw_deg\n");  // header only
  const auto r = run_command(kBin + " info " + seq.string());
  EXPECT_EQ(r.exit_code, 1);
  for (const char* want :
       {"frame_index 3:", "truncated PNG", "frame_index 4:", "empty file (0 bytes)",
        "frame_index 5:", "not a PNG, PGM/PPM, TIFF or JPEG file",
        "frame_index 6:", "frame is 64x48 (its header), camera 'left' is 160x120",
        "frame_index 7:", "frame is 30000x30000", "no attitude samples", "bad frame files: 5"}) {
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  }
}

TEST_F(Faults, AReplayWhoseFramesMostlyCannotBeReadFailsAndSaysHowManyWarningsWereSuppressed) {
  const fs::path seq = simulate();
  for (int i = 0; i <= 20; ++i) spit(frame(seq, i), "");
  const auto r = run_replay(seq, "--tracks /dev/null");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("21 of 21 frames failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("messages suppressed since the last one logged (21 in all)"),
            std::string::npos)
      << r.err;
}

// --- 9. idle HTTP clients ----------------------------------------------------------------------

TEST_F(Faults, IdleHttpClientsDoNotBlockTheStatusEndpoint) {
  const fs::path seq = simulate(20.0);
  const int port = 30000 + static_cast<int>(::getpid() % 20000);
  const fs::path cfg = config_with("");
  std::string text = slurp(cfg);
  text = std::regex_replace(text, std::regex("  port: 8078"), "  port: " + std::to_string(port));
  spit(cfg, text);
  const std::string cmd = "exec " + kBin + " run --config " + cfg.string() +
                          " --source replay:" + seq.string() +
                          " --speed 1 --tracks /dev/null 2>/dev/null";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto connect_to = [&]() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      return -1;
    }
    return fd;
  };
  int probe = -1;
  for (int i = 0; i < 100 && probe < 0; ++i) {  // the daemon's start-up
    probe = connect_to();
    if (probe < 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(probe, 0) << "status endpoint never came up";
  ::close(probe);
  // 24 clients that send half a request and then nothing.
  std::vector<int> idle;
  for (int i = 0; i < 24; ++i) {
    const int fd = connect_to();
    ASSERT_GE(fd, 0);
    const std::string half = "GET /status HTTP/1.1\r\nHost: x\r\n";
    ASSERT_EQ(::send(fd, half.data(), half.size(), 0), static_cast<ssize_t>(half.size()));
    idle.push_back(fd);
  }
  const int fd = connect_to();
  ASSERT_GE(fd, 0);
  timeval tv{10, 0};  // an answer must come, well before this
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const std::string req = "GET /status HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  ::send(fd, req.data(), req.size(), 0);
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) reply.append(buf, n);
  ::close(fd);
  // An idle client is disconnected by the server's read timeout, not held for as long as it
  // trickles (recv returns 0 or a reset once the server closed; -1 with EAGAIN if it never did).
  ::setsockopt(idle.front(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const ssize_t got = ::recv(idle.front(), buf, sizeof buf, 0);
  const bool closed_by_server = got >= 0 || errno == ECONNRESET;
  for (int f : idle) ::close(f);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(closed_by_server) << "an idle half-sent request kept its connection";
  EXPECT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << reply;
  EXPECT_NE(reply.find("\"state\""), std::string::npos) << reply;
}

// --- 12, 13. imports and CSV ------------------------------------------------------------------

TEST_F(Faults, G1000ImportSkipsRowsItsOwnReaderWouldRejectAndCsvMayStartWithABom) {
  const fs::path log = dir_ / "g1000.csv";
  // The G1000 layout: a header of names, a units row is not required by the importer.
  spit(log,
       "Lcl Date,Lcl Time,UTCOfst,Latitude,Longitude,AltGPS,Pitch,Roll,HDG,MagVar\n"
       "2021-07-01,10:00:00,+00:00,46.9,7.4,5000,1.0,0.0,90.0,2.0\n"
       "2021-07-01,10:00:01,+00:00,46.9,7.4,1e30,1.0,0.0,90.0,2.0\n"
       "2021-07-01,10:00:02,+00:00,46.9,7.4,5010,1.0,0.0,90.0,2.0\n");
  const fs::path out = dir_ / "imported";
  const auto r = run_command(kBin + " import g1000 " + log.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE((r.out + r.err).find(":3:"), std::string::npos) << r.out << r.err;  // the row named
  EXPECT_NE((r.out + r.err).find("alt_m"), std::string::npos) << r.out << r.err;
  const std::string nav = slurp(out / "nav.csv");
  EXPECT_EQ(nav.find("e+29"), std::string::npos) << nav;
  // What it wrote, its reader reads; with a byte order mark in front as well.
  spit(out / "nav.csv", "\xEF\xBB\xBF" + nav);
  const auto info = run_command(kBin + " info " + (out / "sequence.yaml").string());
  EXPECT_EQ(info.out.find("missing required column"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("nav (nav.csv"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("2 samples"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace aotrack
