# Every third-party package camloc uses, found once. All come from Debian (scripts/setup).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs photo calib3d)
# Link PCL by component target (pcl_common, pcl_io), never ${PCL_LIBRARIES}: that
# variable lists VTK rendering modules.
find_package(PCL 1.12 REQUIRED COMPONENTS common io)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(embree 3 REQUIRED)
if(CAMLOC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CAMLOC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
