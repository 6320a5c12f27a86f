camloc_add_test(NAME app_overlay_test SRCS overlay_test.cc DEPS camloc::app_logic)
camloc_add_test(NAME app_picking_test SRCS picking_test.cc DEPS camloc::app_logic camloc::render)
camloc_add_test(NAME app_calib_session_test SRCS calib_session_test.cc
                DEPS camloc::calib_session camloc::io camloc::testing)

# GUI tests: real windows, labelled gui. XVFB: OpenGL windows, run under Xvfb; otherwise
# Qt widgets only (the test picks Qt's offscreen platform itself).
find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
find_program(XVFB_RUN xvfb-run)
function(camloc_add_gui_test name source timeout)  # source: one file or a ;-list
  cmake_parse_arguments(ARG "XVFB" "" "" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE camloc::app camloc::testing GTest::gtest Qt5::Test ${VTK_LIBRARIES})
  target_compile_definitions(${name} PRIVATE CAMLOC_SOURCE_DIR="${CAMLOC_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  vtk_module_autoinit(TARGETS ${name} MODULES ${VTK_LIBRARIES})
  if(ARG_XVFB AND XVFB_RUN)
    add_test(NAME ${name} COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND $<TARGET_FILE:${name}>)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} LABELS gui)
endfunction()

# The main window on a small generated data set.
camloc_add_gui_test(app_gui_smoke_test "gui_smoke_test.cc;gui_test_main.cc" 300 XVFB)
if(TARGET camloc-cli)
  # It compares the GUI's Run sequence with camloc-cli localize's.
  target_compile_definitions(app_gui_smoke_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
  add_dependencies(app_gui_smoke_test camloc-cli)
endif()
# Picking, the annotations dock, the error plots and a bad file, in the main window.
camloc_add_gui_test(app_gui_views_test "gui_views_test.cc;gui_test_main.cc" 120 XVFB)
# The annotations dock and its controller, on Qt's offscreen platform (no OpenGL).
camloc_add_gui_test(app_annotation_controller_test annotation_controller_test.cc 120)
# The Session's frame to open a sequence at (camloc --frame).
camloc_add_gui_test(app_session_test session_test.cc 60)
# The error plots' per-iteration chart and its controller, offscreen.
camloc_add_gui_test(app_plots_controller_test plots_controller_test.cc 60)
# The calibration debugger's window on a real KITTI frame.
camloc_add_gui_test(app_calibration_gui_test calibration_gui_test.cc 600 XVFB)
# The GUI's --chain: a chain it does not open, or --chain beside --model, is refused with
# a message (exit 2) before any window opens.
if(TARGET camloc)
  add_test(NAME app_gui_chain_far_refused COMMAND camloc --chain far)
  add_test(NAME app_gui_chain_with_model_refused COMMAND camloc --chain side --model x.pt)
  add_test(NAME app_gui_frame_not_a_number_refused COMMAND camloc --frame abc)
  set_tests_properties(app_gui_frame_not_a_number_refused PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
                       PASS_REGULAR_EXPRESSION "--frame abc: expected a frame number \\(0 or more\\)" LABELS gui)
  set_tests_properties(app_gui_chain_far_refused PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
                       PASS_REGULAR_EXPRESSION "--chain far: not a chain to open \\(default or side\\)" LABELS gui)
  set_tests_properties(app_gui_chain_with_model_refused PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
                       PASS_REGULAR_EXPRESSION "--chain opens the bundled files; it does not go with --model" LABELS gui)
  # Without a display: --help is answered (Qt alone would abort), a window is refused with a
  # message (exit 2), never a core dump.
  set(no_display ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM)
  add_test(NAME app_gui_help_without_display COMMAND ${no_display} $<TARGET_FILE:camloc> --help)
  add_test(NAME app_gui_window_without_display_refused COMMAND ${no_display} $<TARGET_FILE:camloc> --chain default)
  set_tests_properties(app_gui_help_without_display PROPERTIES
                       PASS_REGULAR_EXPRESSION "Usage: [^\n]*camloc[^\n]*\n.*--chain <name>" LABELS gui)
  set_tests_properties(app_gui_window_without_display_refused PROPERTIES
                       PASS_REGULAR_EXPRESSION "camloc: no display to open a window on" LABELS gui)
  # A display named but not there (no X server on :4871): Qt's fatal start-up message
  # becomes camloc's (exit 2), and --help is still answered.
  set(gone_display ${CMAKE_COMMAND} -E env --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM DISPLAY=:4871)
  add_test(NAME app_gui_unreachable_display_refused COMMAND ${gone_display} $<TARGET_FILE:camloc> --chain default)
  add_test(NAME app_gui_help_unreachable_display COMMAND ${gone_display} $<TARGET_FILE:camloc> --help)
  set_tests_properties(app_gui_unreachable_display_refused PROPERTIES
                       PASS_REGULAR_EXPRESSION "camloc: cannot open a window on the display :4871" LABELS gui)
  set_tests_properties(app_gui_help_unreachable_display PROPERTIES
                       PASS_REGULAR_EXPRESSION "Usage: [^\n]*camloc[^\n]*\n.*--chain <name>" LABELS gui)
  # Each chain opens the first stage of its own far chain as the wide model: the forward
  # camera's wide model beside the default chain, the side camera's beside the side chain.
  add_test(NAME app_gui_chain_default_opens_far_wide_model
           COMMAND camloc --chain default --screenshot ${CMAKE_CURRENT_BINARY_DIR}/chain_default.png)
  add_test(NAME app_gui_chain_side_opens_side_wide_model
           COMMAND camloc --chain side --screenshot ${CMAKE_CURRENT_BINARY_DIR}/chain_side.png)
  set_tests_properties(app_gui_chain_default_opens_far_wide_model PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
                       PASS_REGULAR_EXPRESSION "wide model [^\n]*/models/enforcenet-wide\\.pt:"
                       FAIL_REGULAR_EXPRESSION "enforcenet-side;incomplete" LABELS gui)
  set_tests_properties(app_gui_chain_side_opens_side_wide_model PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
                       PASS_REGULAR_EXPRESSION "wide model [^\n]*/models/enforcenet-side-wide\\.pt:"
                       FAIL_REGULAR_EXPRESSION "models/enforcenet-wide\\.pt;models/enforcenet\\.pt;incomplete"
                       LABELS gui)
endif()
