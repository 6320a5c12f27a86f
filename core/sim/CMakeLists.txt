# The procedural garage world and its sensors (Embree stays private to this library).
camloc_add_library(NAME sim CORE
  SRCS world.cc surface.cc ray_scene.cc paths.cc lidar.cc camera_render.cc
  PUBLIC_DEPS camloc::geometry opencv_core Eigen3::Eigen
  PRIVATE_DEPS embree Threads::Threads)

if(CAMLOC_BUILD_BENCHMARKS)
  camloc_add_executable(NAME camloc-bench-sim SRCS bench/bench_sim.cc DEPS camloc::sim opencv_imgcodecs)
endif()
