camloc_add_test(NAME eval_statistics_test SRCS statistics_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_frame_errors_test SRCS frame_errors_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_trajectory_metrics_test SRCS trajectory_metrics_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_paper_table_test SRCS paper_table_test.cc DEPS camloc::eval camloc::testing)
