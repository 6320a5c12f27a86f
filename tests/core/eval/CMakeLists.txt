camloc_add_test(NAME eval_statistics_test SRCS statistics_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_frame_errors_test SRCS frame_errors_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_trajectory_metrics_test SRCS trajectory_metrics_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_paper_table_test SRCS paper_table_test.cc DEPS camloc::eval camloc::testing)
camloc_add_test(NAME eval_evo_fixture_test SRCS evo_fixture_test.cc DEPS camloc::eval camloc::io camloc::testing)
camloc_add_test(NAME eval_curve_plot_test SRCS curve_plot_test.cc DEPS camloc::eval camloc::io camloc::testing)
camloc_add_test(NAME eval_results_test SRCS results_test.cc DEPS camloc::eval camloc::io camloc::testing)
# End-to-end: runs the camloc-cli binary on files the test writes.
if(TARGET camloc-cli)
  camloc_add_test(NAME eval_cli_test SRCS cli_test.cc
    DEPS camloc::eval camloc::io camloc::testing nlohmann_json::nlohmann_json)
  target_compile_definitions(eval_cli_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(eval_cli_test camloc-cli)
endif()
