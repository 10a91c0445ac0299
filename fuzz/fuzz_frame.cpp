// libFuzzer target: a frame file as the sequence reader sees it (sequence/frame_image.h): the
// header check (PNG, PGM/PPM, TIFF, JPEG), the completeness check and, when they pass, the
// decoder, for a 64x48 camera. A header declaring any other size must be refused before
// decoding, so no input may take more than the decoder's time for 64x48 pixels.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "sequence/frame_image.h"
#include "sequence/image_header.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aotrack;
  static const std::string file = [] {
    char name[] = "/tmp/aotrack-fuzz-frame-XXXXXX";
    const int fd = ::mkstemp(name);
    if (fd < 0) std::abort();
    ::close(fd);
    return std::string(name);
  }();
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  auto header = sequence::read_image_header(file);
  auto frame = sequence::read_frame_image(file, sequence::FrameDepth::k8, cv::Size(64, 48));
  if (frame && (frame->cols != 64 || frame->rows != 48 || frame->type() != CV_8UC1)) {
    std::abort();  // what passes is the camera's size, mono 8-bit
  }
  if (header && *header && frame) {
    if ((*header)->width != 64 || (*header)->height != 48) std::abort();
  }
  return 0;
}
