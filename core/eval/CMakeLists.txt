# Evaluation: per-frame errors (paper), evo-compatible APE / RPE, paper tables, and the
# reader of results directories (the only part that needs core/io).
camloc_add_library(NAME eval CORE
  SRCS statistics.cc frame_errors.cc trajectory_metrics.cc paper_table.cc results.cc curve_plot.cc
  PUBLIC_DEPS camloc::geometry camloc::base Eigen3::Eigen opencv_core
  PRIVATE_DEPS camloc::io opencv_imgproc)
