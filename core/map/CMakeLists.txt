# The map: spatial index by tiles for frustum culling, voxel-grid downsampling, the
# directions it is built along (Manhattan axes).
camloc_add_library(NAME map CORE
  SRCS tiled_map.cc frustum.cc voxel_filter.cc grid_key.cc manhattan_axes.cc
  PUBLIC_DEPS camloc::geometry Eigen3::Eigen)
