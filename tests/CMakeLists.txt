# Tests mirror core/: tests/core/<module>/<unit>_test.cc, one executable per unit.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/testing/CMakeLists.txt)
  add_subdirectory(testing)
endif()
foreach(module base geometry io map render sim dataset model localize eval annotate calib)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/${module}/CMakeLists.txt)
    add_subdirectory(core/${module})
  endif()
endforeach()
foreach(dir tools widgets app)
  if(TARGET camloc_${dir} OR "${dir}" STREQUAL "tools")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
  endif()
endforeach()

# core/ must never include Qt or VTK headers.
add_test(NAME core_has_no_gui_includes
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CAMLOC_SOURCE_DIR}/core
          -P ${CAMLOC_SOURCE_DIR}/cmake/CheckNoGuiIncludes.cmake)

# scripts/pool-errors (the README's pooled figures) on rows with known answers.
find_program(CAMLOC_PYTHON3 python3)
if(CAMLOC_PYTHON3)
  add_test(NAME scripts_pool_errors
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/pool_errors_test.sh ${CAMLOC_SOURCE_DIR}/scripts/pool-errors)
  # scripts/stage-errors (the README's per-stage height errors) on a trace with known answers.
  add_test(NAME scripts_stage_errors
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/stage_errors_test.sh ${CAMLOC_SOURCE_DIR}/scripts/stage-errors)
endif()
