camloc_add_test(NAME base_status_test SRCS status_test.cc DEPS camloc::base)
