# Fuzz harnesses for every file parser of camloc (fuzz/targets/*.cc, one per format), and the
# replay of their seeds (fuzz/seeds/<target>/) and of the inputs they found
# (tests/data/fuzz/<target>/).
#
#   CAMLOC_BUILD_FUZZERS=ON (clang; scripts/fuzz sets it up in build-fuzz/):
#     fuzz_<target> libFuzzer binaries, and a ctest fuzz_regress_<target> that runs each
#     binary once over its seeds and regression inputs (-runs=0).
#   otherwise, in a test build: fuzz_replay_<target>, the same harness with a plain main
#     (replay_main.cc), and a ctest fuzz_replay_<target> that feeds it those inputs, so that
#     every build checks that each input found so far gives a clean error, not a crash.
#
# In the fuzz build the harnesses compile the parser sources they need directly, so that
# fuzzing a JSON reader does not build LibTorch or Embree code; in a normal build they link
# the module's library when it exists.

set_property(GLOBAL PROPERTY CAMLOC_FUZZ_TARGETS "")
add_custom_target(camloc_fuzzers)

# camloc_add_fuzz_target(NAME <target> SRCS harness.cc [LIB camloc_<module>]
#                        [MODULE_SRCS core/...cc ...] [DEPS ...] [DEFS ...])
function(camloc_add_fuzz_target)
  cmake_parse_arguments(ARG "" "NAME;LIB" "SRCS;MODULE_SRCS;DEPS;DEFS" ${ARGN})
  set(module_srcs "")
  foreach(src IN LISTS ARG_MODULE_SRCS)
    if(NOT EXISTS ${CAMLOC_SOURCE_DIR}/${src})
      message(STATUS "fuzz: ${ARG_NAME} skipped (${src} does not exist yet)")
      return()
    endif()
    list(APPEND module_srcs ${CAMLOC_SOURCE_DIR}/${src})
  endforeach()
  set(inputs "")
  foreach(dir ${CAMLOC_SOURCE_DIR}/fuzz/seeds/${ARG_NAME} ${CAMLOC_SOURCE_DIR}/tests/data/fuzz/${ARG_NAME})
    if(IS_DIRECTORY ${dir})
      list(APPEND inputs ${dir})
    endif()
  endforeach()

  if(CAMLOC_BUILD_FUZZERS)
    set(exe fuzz_${ARG_NAME})
    add_executable(${exe} ${ARG_SRCS} ${module_srcs})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${ARG_NAME})
    if(ARG_LIB AND TARGET ${ARG_LIB})
      set(module_srcs "")
      list(APPEND ARG_DEPS ${ARG_LIB})
    endif()
    add_executable(${exe} ${ARG_SRCS} ${module_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  endif()
  target_include_directories(${exe} PRIVATE ${CAMLOC_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${ARG_DEPS})
  target_compile_definitions(${exe} PRIVATE ${ARG_DEFS})
  target_compile_options(${exe} PRIVATE -Wall -Wextra)
  add_dependencies(camloc_fuzzers ${exe})
  set_property(GLOBAL APPEND PROPERTY CAMLOC_FUZZ_TARGETS ${ARG_NAME})

  if(CAMLOC_BUILD_TESTS AND inputs)
    if(CAMLOC_BUILD_FUZZERS)
      set(test fuzz_regress_${ARG_NAME})
      add_test(NAME ${test} COMMAND ${exe} -runs=0 ${inputs})
    else()
      set(test fuzz_replay_${ARG_NAME})
      add_test(NAME ${test} COMMAND ${exe} ${inputs})
    endif()
    set_tests_properties(${test} PROPERTIES LABELS fuzz TIMEOUT 120
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
endfunction()

set(T ${CMAKE_CURRENT_SOURCE_DIR}/targets)

foreach(format tum kitti euroc)
  string(SUBSTRING ${format} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${format} 1 -1 rest)
  camloc_add_fuzz_target(NAME trajectory_${format} SRCS ${T}/trajectory.cc
      DEPS camloc::io DEFS CAMLOC_FUZZ_FORMAT=k${first}${rest})
endforeach()
camloc_add_fuzz_target(NAME calib_yaml SRCS ${T}/calib_yaml.cc DEPS camloc::io)
camloc_add_fuzz_target(NAME calib_kitti SRCS ${T}/calib_kitti.cc DEPS camloc::io)
camloc_add_fuzz_target(NAME calib_opencalib SRCS ${T}/calib_opencalib.cc
    LIB camloc_calib MODULE_SRCS core/calib/calib_formats.cc
    DEPS camloc::io nlohmann_json::nlohmann_json)
camloc_add_fuzz_target(NAME kitti_bin SRCS ${T}/kitti_bin.cc DEPS camloc::io)
camloc_add_fuzz_target(NAME pcd SRCS ${T}/pcd.cc DEPS camloc::io)
camloc_add_fuzz_target(NAME ply SRCS ${T}/ply.cc DEPS camloc::io)
camloc_add_fuzz_target(NAME annotations SRCS ${T}/annotations.cc
    LIB camloc_annotate
    MODULE_SRCS core/annotate/annotation_json.cc core/annotate/annotation_set.cc
                core/annotate/atomic_file.cc
    DEPS camloc::base nlohmann_json::nlohmann_json)
camloc_add_fuzz_target(NAME model_config SRCS ${T}/model_config.cc
    LIB camloc_model MODULE_SRCS core/model/model_config.cc
    DEPS camloc::base nlohmann_json::nlohmann_json)
camloc_add_fuzz_target(NAME splits SRCS ${T}/splits.cc
    LIB camloc_dataset MODULE_SRCS core/dataset/splits.cc core/dataset/layout.cc
    DEPS camloc::base nlohmann_json::nlohmann_json)
camloc_add_fuzz_target(NAME dataset_meta SRCS ${T}/dataset_meta.cc
    LIB camloc_dataset
    MODULE_SRCS core/dataset/dataset.cc core/dataset/splits.cc core/dataset/layout.cc
    DEPS camloc::io nlohmann_json::nlohmann_json)
camloc_add_fuzz_target(NAME trace SRCS ${T}/trace.cc
    LIB camloc_localize MODULE_SRCS core/localize/trace_io.cc core/localize/localizer.cc
    DEPS camloc::geometry opencv_core nlohmann_json::nlohmann_json)

# Read by scripts/fuzz.
get_property(targets GLOBAL PROPERTY CAMLOC_FUZZ_TARGETS)
string(REPLACE ";" "\n" targets "${targets}")
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${targets}\n")

# Seed corpora, written with camloc's own writers (scripts/fuzz runs it; fuzz/seeds/ holds
# its synthetic output so that every build replays them).
set(seed_module_srcs core/calib/calib_formats.cc core/annotate/annotation_json.cc
    core/annotate/annotation_set.cc core/annotate/atomic_file.cc core/model/model_config.cc
    core/localize/trace_io.cc core/localize/localizer.cc)
set(seed_srcs "")
foreach(src IN LISTS seed_module_srcs)
  if(EXISTS ${CAMLOC_SOURCE_DIR}/${src})
    list(APPEND seed_srcs ${CAMLOC_SOURCE_DIR}/${src})
  endif()
endforeach()
list(LENGTH seed_srcs n_found)
list(LENGTH seed_module_srcs n_wanted)
if(CAMLOC_BUILD_FUZZERS AND n_found EQUAL n_wanted)
  add_executable(fuzz_make_seeds make_seeds.cc ${seed_srcs})
  target_include_directories(fuzz_make_seeds PRIVATE ${CAMLOC_SOURCE_DIR})
  target_link_libraries(fuzz_make_seeds PRIVATE camloc::io opencv_core nlohmann_json::nlohmann_json)
  add_dependencies(camloc_fuzzers fuzz_make_seeds)
endif()
