# The camloc GUI: Session (state), JobRunner (work off the GUI thread), one controller per
# feature, MainWindow (docks and actions). Logic without Qt lives in camloc_app_logic.
set(CMAKE_AUTOMOC ON)

add_library(camloc_app_logic STATIC overlay.h overlay.cc picking.h picking.cc)
target_include_directories(camloc_app_logic PUBLIC ${CAMLOC_SOURCE_DIR})
target_link_libraries(camloc_app_logic PUBLIC camloc::geometry ${OpenCV_LIBS})
add_library(camloc::app_logic ALIAS camloc_app_logic)

# The calibration debugger's state (rig, edit history, scores, overlay), without Qt.
add_library(camloc_calib_session STATIC calib_session.h calib_session.cc)
target_include_directories(camloc_calib_session PUBLIC ${CAMLOC_SOURCE_DIR})
target_link_libraries(camloc_calib_session PUBLIC camloc::app_logic camloc::calib camloc::io PRIVATE camloc::render)
target_compile_options(camloc_calib_session PRIVATE -Wall -Wextra)
add_library(camloc::calib_session ALIAS camloc_calib_session)

add_library(camloc_app STATIC
  session.h session.cc
  job_runner.h job_runner.cc
  loaders.h loaders.cc
  main_window.h main_window.cc
  controllers/open_controller.h controllers/open_controller.cc
  controllers/frame_view_controller.h controllers/frame_view_controller.cc
  controllers/map_view_controller.h controllers/map_view_controller.cc
  controllers/timeline_controller.h controllers/timeline_controller.cc
  controllers/plots_controller.h controllers/plots_controller.cc
  controllers/localizer_controller.h controllers/localizer_controller.cc
  controllers/annotation_controller.h controllers/annotation_controller.cc
  controllers/pick_controller.h controllers/pick_controller.cc
  calibration_window.h calibration_window.cc
  controllers/calibration_controller.h controllers/calibration_controller.cc)
target_include_directories(camloc_app PUBLIC ${CAMLOC_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(camloc_app PUBLIC camloc::app_logic camloc::calib_session camloc::widgets camloc::io camloc::render camloc::localize camloc::model camloc::dataset camloc::annotate camloc::geometry)
target_compile_options(camloc_app PRIVATE -Wall -Wextra)
add_library(camloc::app ALIAS camloc_app)

find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2)
add_executable(camloc main.cc)
target_link_libraries(camloc PRIVATE camloc::app ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS camloc MODULES ${VTK_LIBRARIES})
install(TARGETS camloc RUNTIME DESTINATION bin)
