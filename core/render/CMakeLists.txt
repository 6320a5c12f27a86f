# Depth projection of the sparse map (z-buffer splats, clipping, occlusion filter,
# inpainting) and depth colour previews.
camloc_add_library(NAME render CORE
  SRCS depth_renderer.cc colormap.cc
  PUBLIC_DEPS camloc::map camloc::geometry opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_photo)

# Benchmark against PCL's RangeImagePlanar and a cv::projectPoints baseline. PCL is linked
# here only, never by the library.
if(CAMLOC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_render.cc)
  camloc_add_executable(NAME camloc-bench-render
    SRCS bench/bench_render.cc
    DEPS camloc::render pcl_common opencv_calib3d Threads::Threads)
  target_include_directories(camloc-bench-render SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()
