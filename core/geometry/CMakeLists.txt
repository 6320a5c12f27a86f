camloc_add_library(NAME geometry CORE
  SRCS pose.cc camera.cc perturb.cc trajectory.cc
  PUBLIC_DEPS camloc::base Eigen3::Eigen)
