find_package(Torch REQUIRED)
# Public API only (compiles without torch headers).
camloc_add_test(NAME model_config_test SRCS model_config_test.cc
  DEPS camloc::model camloc::testing nlohmann_json::nlohmann_json)
camloc_add_test(NAME model_preprocess_test SRCS preprocess_test.cc DEPS camloc::model camloc::testing)
camloc_add_test(NAME model_pose_net_test SRCS pose_net_test.cc DEPS camloc::model camloc::testing opencv_imgproc)
camloc_add_test(NAME model_trainer_test SRCS trainer_test.cc DEPS camloc::model camloc::testing)
# The network and loss, through the private LibTorch header.
camloc_add_test(NAME model_network_test SRCS network_test.cc
  DEPS camloc::model camloc::testing ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
