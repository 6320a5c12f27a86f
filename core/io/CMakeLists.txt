# core/io: trajectories, calibration, point clouds, images. PCL stays private (its headers
# are slow to compile and pull VTK in): public headers speak Eigen, camloc types and cv::Mat.
camloc_add_library(NAME io CORE
  SRCS io_util.cc yaml_reader.cc trajectory_io.cc calibration_io.cc point_cloud_io.cc ply_io.cc kitti_bin_io.cc image_io.cc
  PUBLIC_DEPS camloc::geometry opencv_core
  PRIVATE_DEPS opencv_imgcodecs pcl_common pcl_io)
# PCL's include folders, for point_cloud_io.cc and ply_io.cc only (its targets do not carry them).
target_include_directories(camloc_io PRIVATE ${PCL_INCLUDE_DIRS})
