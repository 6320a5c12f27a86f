camloc_add_test(NAME geometry_pose_test SRCS pose_test.cc DEPS camloc::geometry camloc::testing)
camloc_add_test(NAME geometry_camera_test SRCS camera_test.cc DEPS camloc::geometry camloc::testing)
camloc_add_test(NAME geometry_perturb_test SRCS perturb_test.cc DEPS camloc::geometry camloc::testing)
camloc_add_test(NAME geometry_trajectory_test SRCS trajectory_test.cc DEPS camloc::geometry camloc::testing)
