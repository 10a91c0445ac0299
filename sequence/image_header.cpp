#include "sequence/image_header.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <iterator>
#include <optional>
#include <vector>

namespace aotrack::sequence {
namespace {

// Read first: a PNG's header is in its first 33 bytes; a TIFF's directory and a JPEG's frame
// header are read where they lie (FileView), a PNM header with its comments from up to
// kPnmHeaderBytes. The PNG's closing IEND is looked for in the last kTailBytes.
constexpr std::size_t kHeadBytes = 4 * 1024;
constexpr std::size_t kPnmHeaderBytes = 64 * 1024;
constexpr std::size_t kTailBytes = 16 * 1024;

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}
std::uint16_t be16(const unsigned char* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

// Bytes of the file at any offset: from the first bytes already read when they hold them, else
// read where they are (a TIFF's directory or a JPEG's frame header may lie far into the file).
class FileView {
 public:
  FileView(const std::vector<unsigned char>& head, std::istream& in, std::uintmax_t size)
      : head_(head), in_(in), size_(size) {}
  std::uintmax_t size() const { return size_; }
  std::optional<std::vector<unsigned char>> at(std::uint64_t offset, std::uint64_t n) const {
    if (offset > size_ || n > size_ - offset) return std::nullopt;
    if (offset + n <= head_.size()) {
      return std::vector<unsigned char>(head_.begin() + static_cast<std::ptrdiff_t>(offset),
                                        head_.begin() + static_cast<std::ptrdiff_t>(offset + n));
    }
    std::vector<unsigned char> out(static_cast<std::size_t>(n));
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
    if (!in_) return std::nullopt;
    return out;
  }

 private:
  const std::vector<unsigned char>& head_;
  std::istream& in_;
  std::uintmax_t size_;
};

core::Result<ImageHeader> parse_png(const std::vector<unsigned char>& b, const std::string& f) {
  // Signature (8), IHDR length (4), "IHDR", width, height, bit depth, colour type.
  if (b.size() < 26 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) {
    return core::Error{f + ": truncated or malformed PNG header (no IHDR chunk)"};
  }
  ImageHeader h;
  h.format = "png";
  const std::uint32_t w = be32(b.data() + 16), hh = be32(b.data() + 20);
  if (w == 0 || hh == 0 || w > 0x7fffffffu || hh > 0x7fffffffu) {
    return core::Error{f + ": PNG header declares a " + std::to_string(w) + "x" +
                       std::to_string(hh) + " image"};
  }
  h.width = static_cast<int>(w);
  h.height = static_cast<int>(hh);
  h.bits = b[24];
  switch (b[25]) {
    case 0:
      h.channels = 1;
      break;
    case 2:
      h.channels = 3;
      break;
    case 3:
      h.channels = 3;
      break;  // palette, decoded to colour
    case 4:
      h.channels = 2;
      break;
    case 6:
      h.channels = 4;
      break;
    default:
      return core::Error{f + ": PNG header has colour type " + std::to_string(b[25])};
  }
  return h;
}

// PNM: magic, then width, height and (but for P1/P4) maxval, separated by whitespace and
// '#' comments, then one whitespace byte before binary data.
core::Result<ImageHeader> parse_pnm(const std::vector<unsigned char>& b, const std::string& f) {
  ImageHeader h;
  const char kind = static_cast<char>(b[1]);
  h.format = "pnm";
  h.channels = (kind == '3' || kind == '6') ? 3 : 1;
  std::size_t i = 2;
  const int fields = (kind == '1' || kind == '4') ? 2 : 3;
  long v[3] = {0, 0, 1};
  for (int k = 0; k < fields; ++k) {
    for (;;) {
      while (i < b.size() && std::isspace(b[i])) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(b[i])) {
      return core::Error{f + ": truncated or malformed PNM header"};
    }
    long x = 0;
    while (i < b.size() && std::isdigit(b[i])) {
      x = x * 10 + (b[i] - '0');
      if (x > 0x7fffffffL) return core::Error{f + ": PNM header value out of range"};
      ++i;
    }
    v[k] = x;
  }
  if (i >= b.size()) return core::Error{f + ": truncated PNM header"};
  if (v[0] <= 0 || v[1] <= 0 || v[2] <= 0 || v[2] > 65535) {
    return core::Error{f + ": PNM header declares " + std::to_string(v[0]) + "x" +
                       std::to_string(v[1]) + " with maxval " + std::to_string(v[2])};
  }
  h.width = static_cast<int>(v[0]);
  h.height = static_cast<int>(v[1]);
  h.bits = v[2] > 255 ? 16 : 8;
  // Binary (P5, P6): the pixels start after the single whitespace byte after the last field.
  if (kind == '5' || kind == '6') h.pixel_offset = i + 1;
  return h;
}

// The first directory (IFD) gives the size. Writers often put it after the image data (libtiff
// does), so it is read from the file where it is, not from the first bytes.
core::Result<ImageHeader> parse_tiff(const std::vector<unsigned char>& head, const FileView& file,
                                     const std::string& f) {
  const std::uintmax_t file_size = file.size();
  if (head.size() < 8) return core::Error{f + ": truncated TIFF header"};
  const bool le = head[0] == 'I';
  auto u16 = [le](const unsigned char* p) -> std::uint32_t {
    return le ? (p[0] | (p[1] << 8)) : be16(p);
  };
  auto u32 = [le](const unsigned char* p) -> std::uint32_t {
    return le ? (std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
                 (std::uint32_t{p[3]} << 24))
              : be32(p);
  };
  // 64-bit offsets: a directory offset near 2^32 must not wrap around.
  const std::uint64_t ifd = u32(head.data() + 4);
  if (ifd < 8 || ifd + 2 > file_size) {
    return core::Error{f + ": TIFF directory at byte " + std::to_string(ifd) +
                       " is outside the file (" + std::to_string(file_size) + " bytes)"};
  }
  const auto count = file.at(ifd, 2);
  if (!count) return core::Error{f + ": truncated TIFF directory"};
  const std::uint64_t n = u16(count->data());
  const auto dir = file.at(ifd + 2, 12 * n);
  if (!dir) return core::Error{f + ": truncated TIFF directory"};
  ImageHeader h;
  h.format = "tiff";
  for (std::uint64_t k = 0; k < n; ++k) {
    const unsigned char* e = dir->data() + 12 * k;
    const std::uint32_t tag = u16(e), type = u16(e + 2), values = u32(e + 4);
    const std::uint32_t value = type == 3 ? u16(e + 8) : u32(e + 8);  // SHORT or LONG
    if (tag == 256) h.width = static_cast<int>(std::min<std::uint32_t>(value, 0x7fffffff));
    if (tag == 257) h.height = static_cast<int>(std::min<std::uint32_t>(value, 0x7fffffff));
    // BitsPerSample: in the entry itself for one or two samples (SHORT), else at an offset.
    if (tag == 258 && type == 3 && values <= 2) h.bits = static_cast<int>(value);
    if (tag == 277 && type == 3) h.channels = static_cast<int>(value);
  }
  if (h.width <= 0 || h.height <= 0) {
    return core::Error{f + ": TIFF directory has no image width or length"};
  }
  return h;
}

// Segments from the start of image to the first frame header (SOFn), skipped by their lengths.
core::Result<ImageHeader> parse_jpeg(const FileView& file, const std::string& f) {
  std::uint64_t i = 2;
  for (int segments = 0; segments < 100000; ++segments) {
    const auto m4 = file.at(i, 4);
    if (!m4) break;
    const unsigned char* p = m4->data();
    if (p[0] != 0xFF)
      return core::Error{f + ": malformed JPEG marker at byte " + std::to_string(i)};
    const unsigned char m = p[1];
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    const std::uint64_t len = be16(p + 2);
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) {
      const auto sf = file.at(i, 10);
      if (!sf) break;
      const unsigned char* q = sf->data();
      ImageHeader h;
      h.format = "jpeg";
      h.bits = q[4];
      h.height = be16(q + 5);
      h.width = be16(q + 7);
      h.channels = q[9];
      if (h.width == 0 || h.height == 0) {
        return core::Error{f + ": JPEG header declares a " + std::to_string(h.width) + "x" +
                           std::to_string(h.height) + " image"};
      }
      return h;
    }
    if (len < 2) return core::Error{f + ": malformed JPEG segment at byte " + std::to_string(i)};
    i += 2 + len;
  }
  return core::Error{f + ": truncated JPEG (no frame header before byte " + std::to_string(i) +
                     ")"};
}

}  // namespace

core::Result<std::optional<ImageHeader>> read_image_header(const std::filesystem::path& file) {
  const std::string f = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return core::Error{f + ": frame file missing"};
  std::ifstream in(file, std::ios::binary);
  if (!in) return core::Error{f + ": cannot open for reading"};
  std::vector<unsigned char> b(kHeadBytes);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<std::size_t>(in.gcount()));
  if (b.empty()) return core::Error{f + ": empty file (0 bytes)"};
  std::error_code size_ec;
  const std::uintmax_t size = std::filesystem::file_size(file, size_ec);
  if (size_ec) return core::Error{f + ": " + size_ec.message()};
  const FileView view(b, in, size);
  static constexpr std::array<unsigned char, 8> kPng = {0x89, 'P',  'N',  'G',
                                                        0x0D, 0x0A, 0x1A, 0x0A};
  if (b.size() >= 8 && std::memcmp(b.data(), kPng.data(), 8) == 0) {
    auto h = parse_png(b, f);
    if (!h) return h.error();
    return std::optional<ImageHeader>(*h);
  }
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
    const auto pnm = view.at(0, std::min<std::uintmax_t>(size, kPnmHeaderBytes));
    if (!pnm) return core::Error{f + ": read error"};
    auto h = parse_pnm(*pnm, f);
    if (!h) return h.error();
    return std::optional<ImageHeader>(*h);
  }
  if (b.size() >= 4 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                        (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42))) {
    auto h = parse_tiff(b, view, f);
    if (!h) return h.error();
    return std::optional<ImageHeader>(*h);
  }
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    auto h = parse_jpeg(view, f);
    if (!h) return h.error();
    return std::optional<ImageHeader>(*h);
  }
  return std::optional<ImageHeader>{};
}

core::Status check_image_complete(const std::filesystem::path& file, const ImageHeader& h) {
  const std::string f = file.string();
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return core::Error{f + ": " + ec.message()};
  if (h.format == "png") {
    std::ifstream in(file, std::ios::binary);
    if (!in) return core::Error{f + ": cannot open for reading"};
    // The IEND chunk closes the file; some writers append bytes after it, which decoders
    // ignore, so it is looked for in the last kTailBytes rather than at the very end.
    static constexpr unsigned char kIend[12] = {0,   0,   0,    0,    'I',  'E',
                                                'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    const std::uintmax_t n = std::min<std::uintmax_t>(size, kTailBytes);
    std::vector<unsigned char> tail(static_cast<std::size_t>(n));
    in.seekg(static_cast<std::streamoff>(size - n));
    in.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(n));
    const bool found = in && std::search(tail.begin(), tail.end(), std::begin(kIend),
                                         std::end(kIend)) != tail.end();
    if (!found) {
      return core::Error{f + ": truncated PNG (" + std::to_string(size) +
                         " bytes, no IEND chunk at the end)"};
    }
    return core::ok_status();
  }
  if (h.format == "pnm" && h.pixel_offset > 0) {  // binary; ASCII is free form
    const std::uintmax_t need = h.pixel_offset + static_cast<std::uintmax_t>(h.width) * h.height *
                                                     h.channels * (h.bits > 8 ? 2 : 1);
    if (size < need) {
      return core::Error{f + ": truncated PNM (" + std::to_string(size) + " bytes, the header's " +
                         std::to_string(h.width) + "x" + std::to_string(h.height) + " needs " +
                         std::to_string(need) + ")"};
    }
  }
  return core::ok_status();
}

}  // namespace aotrack::sequence
