camloc_add_test(NAME base_status_test SRCS status_test.cc DEPS camloc::base)
camloc_add_test(NAME base_enum_names_test SRCS enum_names_test.cc DEPS camloc::base)
camloc_add_test(NAME base_memory_test SRCS memory_test.cc DEPS camloc::base)
