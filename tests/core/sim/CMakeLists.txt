camloc_add_test(NAME sim_world_test SRCS world_test.cc DEPS camloc::sim camloc::testing)
camloc_add_test(NAME sim_lidar_test SRCS lidar_test.cc DEPS camloc::sim camloc::map camloc::testing)
camloc_add_test(NAME sim_camera_test SRCS camera_test.cc DEPS camloc::sim camloc::render camloc::testing opencv_imgproc)
