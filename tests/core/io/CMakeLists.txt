camloc_add_test(NAME io_trajectory_io_test SRCS trajectory_io_test.cc DEPS camloc::io camloc::testing)
camloc_add_test(NAME io_calibration_io_test SRCS calibration_io_test.cc DEPS camloc::io camloc::testing)
camloc_add_test(NAME io_yaml_reader_test SRCS yaml_reader_test.cc DEPS camloc::io camloc::testing)
# PCL is used here as the reference reader/writer the files are compared with.
camloc_add_test(NAME io_point_cloud_io_test SRCS point_cloud_io_test.cc
  DEPS camloc::io camloc::testing pcl_common pcl_io)
target_include_directories(io_point_cloud_io_test PRIVATE ${PCL_INCLUDE_DIRS})
camloc_add_test(NAME io_image_io_test SRCS image_io_test.cc DEPS camloc::io camloc::testing opencv_imgcodecs)
# Runs the built camloc-cli info on the real data.
if(TARGET camloc-cli)
  camloc_add_test(NAME io_cmd_info_test SRCS cmd_info_test.cc
    DEPS camloc::io camloc::testing nlohmann_json::nlohmann_json)
  target_compile_definitions(io_cmd_info_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(io_cmd_info_test camloc-cli)
endif()
