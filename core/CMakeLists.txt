# Core libraries, in dependency order. Each folder owns its CMakeLists.txt.
foreach(module base geometry io map render sim dataset model localize eval annotate calib)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
camloc_check_all_core_targets()
