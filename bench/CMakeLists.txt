# Whole-program benchmarks of camloc.
#   camloc-bench-load: loading a large binary PCD map (time, peak memory, cancel).
camloc_add_executable(NAME camloc-bench-load SRCS bench_load.cc DEPS camloc::io camloc::base)
if(CAMLOC_BUILD_TESTS)
  # A small map, so that the test takes about a second: counts, values, memory and cancel.
  add_test(NAME bench_load_small COMMAND camloc-bench-load --points 2000000
           --path ${CMAKE_BINARY_DIR}/bench_load_small.pcd)
  set_tests_properties(bench_load_small PROPERTIES LABELS bench TIMEOUT 120)
endif()

# camloc-bench-mapview: frame times of the 3-D view with a large map (needs X or Xvfb).
if(TARGET camloc_widgets)
  find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)
  camloc_add_executable(NAME camloc-bench-mapview SRCS bench_map_view.cc
    DEPS camloc::widgets CLI11::CLI11 ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS camloc-bench-mapview MODULES ${VTK_LIBRARIES})
  find_program(XVFB_RUN xvfb-run)
  if(CAMLOC_BUILD_TESTS AND XVFB_RUN)
    add_test(NAME bench_mapview_small
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:camloc-bench-mapview> --points 600000 --frames 3)
    set_tests_properties(bench_mapview_small PROPERTIES LABELS "bench;gui" TIMEOUT 300)
  endif()
endif()
