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
# End to end through the camloc-cli binary: generate, train, localize.
if(TARGET camloc-cli)
  camloc_add_test(NAME model_train_cli_test SRCS train_cli_test.cc DEPS camloc::model camloc::localize camloc::io camloc::testing)
  target_compile_definitions(model_train_cli_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(model_train_cli_test camloc-cli)
  # The chain's later stages (Manhattan, translation, forward, NMI polish) with the bundled models.
  camloc_add_test(NAME model_localize_chain_cli_test SRCS localize_chain_cli_test.cc
    DEPS camloc::localize camloc::io camloc::testing)
  target_compile_definitions(model_localize_chain_cli_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(model_localize_chain_cli_test camloc-cli)
endif()
