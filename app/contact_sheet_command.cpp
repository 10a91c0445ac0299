// `aotrack contact-sheet DIR`: a run's annotated previews (`aotrack run --preview-dir DIR`,
// preview_<frame>.png) as one picture of evenly spaced frames, each labelled with its frame
// index, and optionally as a video of every preview (Motion JPEG in AVI: OpenCV's own encoder,
// which every Debian OpenCV has, without FFmpeg).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <vector>

#include "app/command.h"

namespace aotrack::app {
namespace {

namespace fs = std::filesystem;

struct SheetArgs {
  std::string dir;
  std::string out;
  std::string video;
  double fps = 5.0;
  int tiles = 12;
  int columns = 3;
  int tile_width = 480;
};

struct Preview {
  std::int64_t frame = 0;
  fs::path file;
};

std::vector<Preview> list_previews(const fs::path& dir) {
  static const std::regex name(R"(preview_(\d+)\.png)");
  std::vector<Preview> v;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(n, m, name)) {
      v.push_back({std::stoll(m[1].str()), e.path()});
    }
  }
  std::sort(v.begin(), v.end(),
            [](const Preview& a, const Preview& b) { return a.frame < b.frame; });
  return v;
}

// `count` indices spread evenly over [0, n), first and last included.
std::vector<std::size_t> spread(std::size_t n, std::size_t count) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  count = std::min(count, n);
  for (std::size_t k = 0; k < count; ++k) {
    idx.push_back(count == 1 ? 0 : k * (n - 1) / (count - 1));
  }
  return idx;
}

int write_video(const SheetArgs& a, const std::vector<Preview>& previews, int& unreadable) {
  cv::VideoWriter video;
  cv::Size size;  // the first preview's: every frame of a video has one size
  for (const Preview& p : previews) {
    cv::Mat img = cv::imread(p.file.string(), cv::IMREAD_COLOR);
    if (img.empty()) {
      std::cerr << "aotrack contact-sheet: " << p.file.string() << ": unreadable, left out\n";
      ++unreadable;
      continue;
    }
    if (!video.isOpened()) {
      size = img.size();
      video.open(a.video, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), a.fps,
                 size);
      if (!video.isOpened()) {
        std::cerr << "aotrack contact-sheet: --video " << a.video << ": cannot write the video\n";
        return kExitFailure;
      }
    }
    if (img.size() != size) cv::resize(img, img, size, 0, 0, cv::INTER_AREA);
    video.write(img);
  }
  return kExitOk;
}

int run(const SheetArgs& a) {
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec))
    return usage_error("contact-sheet", a.dir + ": not a directory");
  const std::vector<Preview> previews = list_previews(a.dir);
  if (previews.empty()) {
    return usage_error("contact-sheet",
                       a.dir + ": no preview_<frame>.png files (aotrack run --preview-dir)");
  }
  int unreadable = 0;
  std::vector<cv::Mat> tiles;
  for (std::size_t i : spread(previews.size(), static_cast<std::size_t>(a.tiles))) {
    cv::Mat img = cv::imread(previews[i].file.string(), cv::IMREAD_COLOR);
    if (img.empty()) {
      std::cerr << "aotrack contact-sheet: " << previews[i].file.string()
                << ": unreadable, left out\n";
      ++unreadable;
      continue;
    }
    cv::Mat tile;
    cv::resize(img, tile,
               cv::Size(a.tile_width, std::max(1, img.rows * a.tile_width / std::max(1, img.cols))),
               0, 0, cv::INTER_AREA);
    // Top right: the preview's own captions are top left (flare stage) and bottom left.
    const std::string label = "frame " + std::to_string(previews[i].frame);
    int base = 0;
    const int w = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.6, 3, &base).width;
    const cv::Point at(std::max(0, tile.cols - w - 8), 22);
    cv::putText(tile, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(tile, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1, cv::LINE_AA);
    tiles.push_back(tile);
  }
  if (tiles.empty()) {
    std::cerr << "aotrack contact-sheet: " << a.dir << ": no readable preview\n";
    return kExitFailure;
  }
  const int cols = std::min<int>(a.columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  int tile_h = 0;
  for (const cv::Mat& t : tiles) tile_h = std::max(tile_h, t.rows);
  const int gap = 4;
  cv::Mat sheet(rows * tile_h + (rows + 1) * gap, cols * a.tile_width + (cols + 1) * gap, CV_8UC3,
                cv::Scalar(24, 20, 17));
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const int r = static_cast<int>(k) / cols, c = static_cast<int>(k) % cols;
    tiles[k].copyTo(sheet(cv::Rect(gap + c * (a.tile_width + gap), gap + r * (tile_h + gap),
                                   tiles[k].cols, tiles[k].rows)));
  }
  if (!cv::imwrite(a.out, sheet)) {
    std::cerr << "aotrack contact-sheet: --out " << a.out << ": cannot write the image\n";
    return kExitFailure;
  }
  std::cout << a.out << ": " << tiles.size() << " of " << previews.size() << " previews (frames "
            << previews.front().frame << "-" << previews.back().frame << ")\n";
  if (!a.video.empty()) {
    if (const int rc = write_video(a, previews, unreadable); rc != kExitOk) return rc;
    std::cout << a.video << ": " << previews.size() - static_cast<std::size_t>(unreadable)
              << " frames at " << a.fps << " fps (Motion JPEG)\n";
  }
  return unreadable > 0 ? kExitFailure : kExitOk;
}

}  // namespace

CommandAction add_contact_sheet_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "contact-sheet", "A run's annotated previews as one picture (and optionally a video)");
  auto a = std::make_shared<SheetArgs>();
  cmd->add_option("dir", a->dir, "Preview directory (aotrack run --preview-dir)")->required();
  cmd->add_option("--out", a->out, "The contact sheet (PNG or JPEG)")->required();
  cmd->add_option("--video", a->video, "Also every preview as a video here (.avi, Motion JPEG)");
  cmd->add_option("--fps", a->fps, "The video's frame rate")->check(CLI::Range(0.1, 120.0));
  cmd->add_option("--tiles", a->tiles, "Frames on the sheet, evenly spaced")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--columns", a->columns, "Tiles per row")->check(CLI::Range(1, 20));
  cmd->add_option("--tile-width", a->tile_width, "[px]")->check(CLI::Range(64, 4096));
  return [a]() { return run(*a); };
}

}  // namespace aotrack::app
