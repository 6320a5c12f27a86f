camloc_add_test(NAME calib_calib_formats_test SRCS calib_formats_test.cc DEPS camloc::calib camloc::io camloc::testing)
camloc_add_test(NAME calib_extrinsic_editor_test SRCS extrinsic_editor_test.cc DEPS camloc::calib camloc::testing)
camloc_add_test(NAME calib_refine_test SRCS refine_test.cc DEPS camloc::calib camloc::io camloc::testing)
# The CLI end to end: a perturbed KITTI frame refined by `camloc-cli calibrate`.
if(TARGET camloc-cli)
  camloc_add_test(NAME calib_cli_test SRCS cli_test.cc DEPS camloc::calib camloc::testing nlohmann_json::nlohmann_json)
  target_compile_definitions(calib_cli_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(calib_cli_test camloc-cli)
endif()
