#pragma once
// The Dtm's bounded tile cache: blocks of posts (float, NaN = nodata) keyed by source and tile
// index, evicted least-recently-used when the byte bound is exceeded. Internal to terrain/.
//
// Threading: every method takes the cache's own mutex; tiles are immutable and shared, so a
// tile handed out stays valid after eviction for as long as the caller holds it.

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "terrain/dtm.h"

namespace aotrack::terrain::detail {

struct Tile {
  int x0 = 0;  // first post column of the tile in its source
  int y0 = 0;  // first post row
  int w = 0;   // [posts]
  int h = 0;
  bool failed = false;   // the read failed: every query in it is kReadError
  std::vector<float> z;  // row-major heights [m] (scale, offset, units applied); NaN = nodata
  float at(int x, int y) const { return z[static_cast<std::size_t>(y) * w + x]; }
  std::size_t bytes() const { return sizeof(Tile) + z.size() * sizeof(float); }
};

using TileKey = std::uint64_t;
inline TileKey tile_key(int source, int tx, int ty) {
  return (static_cast<std::uint64_t>(source) << 48) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx) & 0xFFFFFF) << 24) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ty) & 0xFFFFFF));
}

class TileCache {
 public:
  explicit TileCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  // The cached tile, or nullptr (counted as a miss).
  std::shared_ptr<const Tile> find(TileKey key);
  // Inserts (or returns the tile another thread inserted first) and evicts down to the bound.
  std::shared_ptr<const Tile> insert(TileKey key, std::shared_ptr<const Tile> tile);
  void count_read(bool failed);
  DtmCacheStats stats() const;

 private:
  struct Entry {
    TileKey key;
    std::shared_ptr<const Tile> tile;
  };
  mutable std::mutex mu_;
  std::size_t max_bytes_;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<TileKey, std::list<Entry>::iterator> index_;
  DtmCacheStats stats_;
};

}  // namespace aotrack::terrain::detail
