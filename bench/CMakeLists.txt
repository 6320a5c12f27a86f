# Whole-program benchmarks of camloc.
#   camloc-bench-load: loading a large binary PCD map (time, peak memory, cancel).
camloc_add_executable(NAME camloc-bench-load SRCS bench_load.cc DEPS camloc::io camloc::base)
if(CAMLOC_BUILD_TESTS)
  # A small map, so that the test takes about a second: counts, values, memory and cancel.
  add_test(NAME bench_load_small COMMAND camloc-bench-load --points 2000000
           --path ${CMAKE_BINARY_DIR}/bench_load_small.pcd)
  set_tests_properties(bench_load_small PROPERTIES LABELS bench TIMEOUT 120)
endif()
