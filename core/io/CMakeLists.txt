# core/io: trajectories, calibration, point clouds, images. PCL stays private (its headers
# are slow to compile and pull VTK in): public headers speak Eigen, camloc types and cv::Mat.
camloc_add_library(NAME io CORE
  SRCS io_util.cc trajectory_io.cc calibration_io.cc
  PUBLIC_DEPS camloc::geometry opencv_core
  PRIVATE_DEPS)
