# Evaluation: per-frame errors (paper), evo-compatible APE / RPE, paper tables.
camloc_add_library(NAME eval CORE
  SRCS statistics.cc frame_errors.cc trajectory_metrics.cc paper_table.cc
  PUBLIC_DEPS camloc::geometry Eigen3::Eigen)
