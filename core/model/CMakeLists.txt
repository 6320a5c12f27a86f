# EnforceNet and PoseRegression (Chen & Wang) in LibTorch. LibTorch stays private: the
# public headers speak Eigen, cv::Mat and camloc types, so dependants compile without it.
find_package(Torch REQUIRED)

camloc_add_library(NAME model CORE
  SRCS model_config.cc preprocess.cc pair_source.cc synthetic_pairs.cc
       internal/network.cc pose_net.cc trainer.cc
  PUBLIC_DEPS camloc::geometry opencv_core Eigen3::Eigen
  PRIVATE_DEPS ${TORCH_LIBRARIES} opencv_imgproc nlohmann_json::nlohmann_json)

if(CAMLOC_BUILD_BENCHMARKS)
  camloc_add_executable(NAME camloc-bench-model
    SRCS bench/bench_model.cc
    DEPS camloc::model)
endif()
