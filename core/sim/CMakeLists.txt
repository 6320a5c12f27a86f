# The procedural garage world and its sensors (Embree stays private to this library).
camloc_add_library(NAME sim CORE
  SRCS world.cc surface.cc ray_scene.cc paths.cc lidar.cc camera_render.cc
  PUBLIC_DEPS camloc::geometry opencv_core Eigen3::Eigen
  PRIVATE_DEPS embree Threads::Threads)

if(CAMLOC_BUILD_BENCHMARKS)
  camloc_add_executable(NAME camloc-bench-sim SRCS bench/bench_sim.cc DEPS camloc::sim opencv_imgcodecs)
  # Open3D only for the comparison in the benchmark; the library never depends on it.
  find_package(Open3D QUIET)
  if(Open3D_FOUND)
    target_link_libraries(camloc-bench-sim PRIVATE Open3D::Open3D)
    target_compile_definitions(camloc-bench-sim PRIVATE CAMLOC_HAVE_OPEN3D)
  endif()
endif()
