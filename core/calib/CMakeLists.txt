# Calibration debugging: camera-LiDAR rig calibration in camloc YAML, KITTI calib.txt and
# OpenCalib JSON; the extrinsic editor model; NMI and edge alignment scores, cost
# landscapes and Nelder-Mead refinement (the score and optimizer of core/localize).
camloc_add_library(NAME calib CORE
  SRCS calib_formats.cc extrinsic_editor.cc alignment_score.cc refine.cc
  PUBLIC_DEPS camloc::io camloc::geometry camloc::base opencv_core
  PRIVATE_DEPS camloc::localize camloc::render opencv_imgproc nlohmann_json::nlohmann_json)
