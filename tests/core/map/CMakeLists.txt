camloc_add_test(NAME map_tiled_map_test SRCS tiled_map_test.cc DEPS camloc::map camloc::testing)
camloc_add_test(NAME map_voxel_filter_test SRCS voxel_filter_test.cc DEPS camloc::map camloc::testing)
camloc_add_test(NAME map_manhattan_axes_test SRCS manhattan_axes_test.cc DEPS camloc::map camloc::testing)
