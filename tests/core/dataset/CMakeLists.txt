camloc_add_test(NAME dataset_layout_test SRCS layout_test.cc DEPS camloc::dataset camloc::testing)
camloc_add_test(NAME dataset_generate_test SRCS generate_test.cc DEPS camloc::dataset camloc::io camloc::testing)
camloc_add_test(NAME dataset_pair_sampler_test SRCS pair_sampler_test.cc DEPS camloc::pairs camloc::testing)
