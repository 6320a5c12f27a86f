# Helpers shared by every CMakeLists.txt of camloc.
#
#   camloc_add_library(NAME <module> SRCS ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [CORE])
#     -> target camloc_<module>, alias camloc::<module>. CORE libraries are checked
#        by camloc_assert_no_gui_deps.
#   camloc_add_test(NAME <name> SRCS ... DEPS ... [LABELS ...])
#     -> one GoogleTest executable, its tests discovered by ctest.
#   camloc_add_executable(NAME <name> SRCS ... DEPS ...)

include(CMakeParseArguments)

# Link libraries a core target must never name directly. pcl_io carries VTK IO in its
# interface on Debian, so the check looks at direct link libraries, not the closure.
set(CAMLOC_FORBIDDEN_CORE_DEPS_REGEX
    "^(Qt5::.*|Qt::.*|VTK::GUISupportQt|VTK::Rendering.*|VTK::Interaction.*|VTK::Views.*|pcl_visualization|vtk.*)$")

function(camloc_assert_no_gui_deps target)
  get_target_property(libs ${target} LINK_LIBRARIES)
  get_target_property(ilibs ${target} INTERFACE_LINK_LIBRARIES)
  foreach(lib IN LISTS libs ilibs)
    if(lib MATCHES "${CAMLOC_FORBIDDEN_CORE_DEPS_REGEX}")
      message(FATAL_ERROR "core target '${target}' links '${lib}': core/ must not depend on Qt or VTK")
    endif()
  endforeach()
endfunction()

function(camloc_add_library)
  cmake_parse_arguments(ARG "CORE;INTERFACE" "NAME" "SRCS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target camloc_${ARG_NAME})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
    target_include_directories(${target} INTERFACE ${CAMLOC_SOURCE_DIR})
  else()
    add_library(${target} STATIC ${ARG_SRCS})
    target_include_directories(${target} PUBLIC ${CAMLOC_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
  add_library(camloc::${ARG_NAME} ALIAS ${target})
  if(ARG_CORE)
    # Checked at the end of configuration, when every link library is known.
    set_property(GLOBAL APPEND PROPERTY CAMLOC_CORE_TARGETS ${target})
  endif()
endfunction()

function(camloc_check_all_core_targets)
  get_property(targets GLOBAL PROPERTY CAMLOC_CORE_TARGETS)
  foreach(t IN LISTS targets)
    camloc_assert_no_gui_deps(${t})
  endforeach()
endfunction()

function(camloc_add_executable)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS})
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra)
endfunction()

function(camloc_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
      CAMLOC_REAL_DATA_DIR="${CAMLOC_REAL_DATA_DIR}"
      CAMLOC_TEST_DATA_DIR="${CAMLOC_SOURCE_DIR}/tests/data"
      CAMLOC_SOURCE_DIR="${CAMLOC_SOURCE_DIR}")
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${ARG_NAME}
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
      DISCOVERY_TIMEOUT 60)
endfunction()
