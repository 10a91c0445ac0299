# terrain: DTM via GDAL (any CRS, mosaics, EGM96), height queries, horizon, sky mask, ray-terrain hits.
find_package(GDAL REQUIRED)
add_library(aotrack_terrain
  gdal_util.cpp
  transform_grid.cpp
  tile_cache.cpp
  geoid.cpp
  dtm.cpp
  ray_terrain.cpp
  horizon.cpp
  sky_mask.cpp
)
target_link_libraries(aotrack_terrain PUBLIC aotrack_core opencv_core PRIVATE GDAL::GDAL aotrack_warnings)
