#pragma once
// The published figures of Table I of Nussberger et al., "Robust Aerial Object Tracking in
// Images with Lens Flare" (the paper in ../shared/seed/): per scenario the distance and time to
// CPA at the first valid track and the number of false tracks, without and with the lens flare
// filter. Reference values to print beside ours, never used as results.

#include <array>
#include <optional>
#include <string_view>

namespace aotrack::eval {

struct PaperRow {
  char scenario;
  std::string_view type;        // "Head-on" or "Crossing"
  std::string_view background;  // "Sky" or "Terrain"
  double distance_off_m, ttc_off_s;
  int false_off;
  double distance_on_m, ttc_on_s;
  int false_on;
};

inline constexpr std::array<PaperRow, 12> kPaperTable1{{
    {'A', "Head-on", "Sky", 1874, 17.6, 1, 1874, 17.6, 1},
    {'B', "Head-on", "Sky", 1622, 14.5, 0, 1622, 14.5, 0},
    {'C', "Head-on", "Terrain", 980, 7.8, 0, 980, 7.8, 0},
    {'D', "Head-on", "Terrain", 1116, 9.0, 11, 1116, 9.0, 11},
    {'E', "Crossing", "Sky", 2830, 35.3, 2, 2830, 35.3, 2},
    {'F', "Crossing", "Sky", 2588, 42.2, 0, 2588, 42.2, 0},
    {'G', "Crossing", "Sky", 1831, 17.7, 2, 1831, 17.7, 2},
    {'H', "Crossing", "Terrain", 1550, 14.2, 18, 1637, 15.2, 1},
    {'I', "Crossing", "Terrain", 1489, 14.0, 2, 1489, 14.0, 2},
    {'K', "Crossing", "Terrain", 1593, 23.4, 4, 1593, 23.4, 4},
    {'L', "Crossing", "Terrain", 2884, 39.6, 5, 2884, 39.6, 0},
    {'M', "Head-on", "Terrain", 1419, 11.0, 5, 1419, 11.0, 0},
}};
// The paper's "Average" row (without / with the filter).
inline constexpr double kPaperMeanDistanceOffM = 1815, kPaperMeanDistanceOnM = 1822;

inline std::optional<PaperRow> paper_row(char scenario) {
  for (const PaperRow& r : kPaperTable1) {
    if (r.scenario == scenario) return r;
  }
  return std::nullopt;
}

}  // namespace aotrack::eval
