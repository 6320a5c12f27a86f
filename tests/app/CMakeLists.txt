camloc_add_test(NAME app_overlay_test SRCS overlay_test.cc DEPS camloc::app_logic)
camloc_add_test(NAME app_picking_test SRCS picking_test.cc DEPS camloc::app_logic camloc::render)
camloc_add_test(NAME app_calib_session_test SRCS calib_session_test.cc
                DEPS camloc::calib_session camloc::io camloc::testing)

# GUI smoke tests open real windows with OpenGL: run under Xvfb.
find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)
find_program(XVFB_RUN xvfb-run)
add_executable(app_gui_smoke_test gui_smoke_test.cc)
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
target_link_libraries(app_gui_smoke_test PRIVATE camloc::app camloc::testing GTest::gtest Qt5::Test ${VTK_LIBRARIES})
set_target_properties(app_gui_smoke_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS app_gui_smoke_test MODULES ${VTK_LIBRARIES})
if(XVFB_RUN)
  add_test(NAME app_gui_smoke_test
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:app_gui_smoke_test>)
else()
  add_test(NAME app_gui_smoke_test COMMAND $<TARGET_FILE:app_gui_smoke_test>)
endif()
set_tests_properties(app_gui_smoke_test PROPERTIES TIMEOUT 300 LABELS gui)

# The annotations dock and its controller, on Qt's offscreen platform (no OpenGL).
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
add_executable(app_annotation_controller_test annotation_controller_test.cc)
target_link_libraries(app_annotation_controller_test PRIVATE camloc::app camloc::testing GTest::gtest Qt5::Test)
set_target_properties(app_annotation_controller_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME app_annotation_controller_test COMMAND $<TARGET_FILE:app_annotation_controller_test>)
set_tests_properties(app_annotation_controller_test PROPERTIES TIMEOUT 120 LABELS gui)

# The calibration debugger's window on a real KITTI frame, under Xvfb.
add_executable(app_calibration_gui_test calibration_gui_test.cc)
target_link_libraries(app_calibration_gui_test PRIVATE camloc::app camloc::testing GTest::gtest ${VTK_LIBRARIES})
set_target_properties(app_calibration_gui_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
vtk_module_autoinit(TARGETS app_calibration_gui_test MODULES ${VTK_LIBRARIES})
if(XVFB_RUN)
  add_test(NAME app_calibration_gui_test
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:app_calibration_gui_test>)
else()
  add_test(NAME app_calibration_gui_test COMMAND $<TARGET_FILE:app_calibration_gui_test>)
endif()
set_tests_properties(app_calibration_gui_test PROPERTIES TIMEOUT 600 LABELS gui)
