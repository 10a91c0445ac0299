#pragma once
// Whether a terrain query could be answered from the DTM. Every query result carries one.

#include <string_view>

namespace aotrack::terrain {

enum class Coverage {
  kInside,     // answered from DTM posts that were all valid
  kNoData,     // inside a source's extent, but a needed post is nodata (NaN, -32767, ...)
  kOutside,    // outside every source's extent
  kReadError,  // the posts could not be read (corrupt or truncated file); see Dtm::last_error()
};

// True only for kInside; anything else means "unknown terrain here".
constexpr bool known(Coverage c) { return c == Coverage::kInside; }

constexpr std::string_view to_string(Coverage c) {
  switch (c) {
    case Coverage::kInside:
      return "inside";
    case Coverage::kNoData:
      return "nodata";
    case Coverage::kOutside:
      return "outside";
    case Coverage::kReadError:
      return "read_error";
  }
  return "unknown";
}

}  // namespace aotrack::terrain
