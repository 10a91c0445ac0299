#include "terrain/tile_cache.h"

namespace aotrack::terrain::detail {

std::shared_ptr<const Tile> TileCache::find(TileKey key) {
  std::lock_guard lock(mu_);
  auto it = index_.find(key);
  if (it == index_.end()) {
    ++stats_.misses;
    return nullptr;
  }
  ++stats_.hits;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->tile;
}

std::shared_ptr<const Tile> TileCache::insert(TileKey key, std::shared_ptr<const Tile> tile) {
  std::lock_guard lock(mu_);
  auto it = index_.find(key);
  if (it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->tile;
  }
  stats_.bytes += tile->bytes();
  ++stats_.tiles;
  lru_.push_front(Entry{key, tile});
  index_[key] = lru_.begin();
  // Evict down to the bound, but never the tile just inserted.
  while (stats_.bytes > max_bytes_ && lru_.size() > 1) {
    Entry& victim = lru_.back();
    stats_.bytes -= victim.tile->bytes();
    --stats_.tiles;
    ++stats_.evictions;
    index_.erase(victim.key);
    lru_.pop_back();
  }
  return tile;
}

void TileCache::count_read(bool failed) {
  std::lock_guard lock(mu_);
  ++stats_.reads;
  if (failed) ++stats_.read_errors;
}

DtmCacheStats TileCache::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

}  // namespace aotrack::terrain::detail
