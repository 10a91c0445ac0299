#pragma once
// What an image file's header says (format, size, channels, bit depth), read from its first
// bytes without decoding it, and whether the file is complete. A frame is checked against its
// camera before it is decoded: a 875 KB PNG that declares 30000x30000 would otherwise cost
// seconds and a gigabyte. PNG, PGM/PPM (binary and ASCII), classic TIFF and JPEG are parsed;
// other files have no header here (nullopt) and are left to the decoder.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/result.h"
#include "core/status.h"

namespace aotrack::sequence {

struct ImageHeader {
  std::string format;  // "png" | "pnm" | "tiff" | "jpeg"
  int width = 0, height = 0;
  int channels = 0;                // 0 when the header does not say (TIFF without SamplesPerPixel)
  int bits = 0;                    // bits per sample, 0 when not said
  std::uint64_t pixel_offset = 0;  // binary PGM/PPM: where the pixels start; 0 otherwise
};

// An error for a missing, unreadable or empty file and for a known format whose header is cut
// short or malformed; nullopt for a file of another format.
core::Result<std::optional<ImageHeader>> read_image_header(const std::filesystem::path& file);

// Whether the file holds all the data its header announces: PNG ends with its IEND chunk,
// binary PGM/PPM is at least header + width * height * channels * bytes long. Other formats
// pass (their decoder reports what is cut).
core::Status check_image_complete(const std::filesystem::path& file, const ImageHeader& h);

}  // namespace aotrack::sequence
