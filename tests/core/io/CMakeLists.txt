camloc_add_test(NAME io_trajectory_io_test SRCS trajectory_io_test.cc DEPS camloc::io camloc::testing)
camloc_add_test(NAME io_calibration_io_test SRCS calibration_io_test.cc DEPS camloc::io camloc::testing)
