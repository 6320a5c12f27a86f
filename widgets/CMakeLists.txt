# Qt + VTK views. They depend on core; core never depends on them.
set(CMAKE_AUTOMOC ON)
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Charts)
find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore RenderingAnnotation
             RenderingFreeType InteractionStyle FiltersSources CommonCore)

add_library(camloc_widgets STATIC
  map_view.h map_view.cc
  image_pane.h image_pane.cc
  timeline.h timeline.cc
  error_plots.h error_plots.cc
  view_options.h view_options.cc
  localizer_panel.h localizer_panel.cc
  annotation_panel.h annotation_panel.cc
  calibration_panel.h calibration_panel.cc)
add_library(camloc::widgets ALIAS camloc_widgets)
target_include_directories(camloc_widgets PUBLIC ${CAMLOC_SOURCE_DIR})
# Boost/PCL headers use `signals` as an identifier.
target_compile_definitions(camloc_widgets PUBLIC QT_NO_KEYWORDS)
target_link_libraries(camloc_widgets
  PUBLIC camloc::geometry Qt5::Widgets Qt5::Charts ${OpenCV_LIBS}
  PRIVATE ${VTK_LIBRARIES})
target_compile_options(camloc_widgets PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS camloc_widgets MODULES ${VTK_LIBRARIES})
