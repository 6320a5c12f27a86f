# The localizers: the learned iterative one of EnforceNet (candidates scored by the value
# head) and the classical NMI baseline, with a shared trace. The PoseNet adapter is built
# when core/model (LibTorch) is part of the build.
set(CAMLOC_LOCALIZE_SRCS bundled_chain.cc chain_plan.cc localizer.cc chained_localizer.cc learned_localizer.cc manhattan.cc multi_start.cc nelder_mead.cc nmi.cc nmi_localizer.cc sequence.cc
    synthetic_room.cc trace_io.cc)
set(CAMLOC_LOCALIZE_DEPS camloc::render camloc::map camloc::geometry opencv_core Eigen3::Eigen)
set(CAMLOC_LOCALIZE_PRIVATE_DEPS opencv_imgproc nlohmann_json::nlohmann_json)
if(TARGET camloc_model)
  list(APPEND CAMLOC_LOCALIZE_SRCS pose_predictor.cc)
  list(APPEND CAMLOC_LOCALIZE_DEPS camloc::model)
  # The learned localizer renders its candidates on the OpenMP threads LibTorch uses. Only
  # with GCC: LibTorch here runs on GCC's libgomp, and a second OpenMP runtime (clang's
  # libomp) in the process would compete with it.
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND CAMLOC_LOCALIZE_PRIVATE_DEPS OpenMP::OpenMP_CXX)
    set(CAMLOC_LOCALIZE_OPENMP ON)
    set_property(GLOBAL PROPERTY CAMLOC_LINKS_OPENMP ON)  # packaging: libgomp1 in Depends
  endif()
endif()
camloc_add_library(NAME localize CORE
  SRCS ${CAMLOC_LOCALIZE_SRCS}
  PUBLIC_DEPS ${CAMLOC_LOCALIZE_DEPS}
  PRIVATE_DEPS ${CAMLOC_LOCALIZE_PRIVATE_DEPS})
if(CAMLOC_LOCALIZE_OPENMP)
  target_compile_definitions(camloc_localize PRIVATE CAMLOC_LOCALIZE_OPENMP=1)
endif()

if(CAMLOC_BUILD_BENCHMARKS AND TARGET camloc_model)
  camloc_add_executable(NAME camloc-bench-localize
    SRCS bench/bench_localize.cc
    DEPS camloc::localize camloc::model)
  if(CAMLOC_BUILD_TESTS)
    # A few frames with the bundled model, two refine stages (the bundled refine model, then
    # the first model again), the Manhattan stage and the translation stage: every stage is
    # listed and the summary line comes last.
    add_test(NAME bench_localize_refine COMMAND camloc-bench-localize --frames 2 --threads 1
             --model ${CMAKE_SOURCE_DIR}/resources/models/enforcenet.pt
             --refine-model ${CMAKE_SOURCE_DIR}/resources/models/enforcenet-refine.pt
             --refine-model ${CMAKE_SOURCE_DIR}/resources/models/enforcenet.pt --refine-iterations 2 --manhattan
             --translation-model ${CMAKE_SOURCE_DIR}/resources/models/enforcenet-translate320.pt)
    set_tests_properties(bench_localize_refine PROPERTIES LABELS bench TIMEOUT 120
      PASS_REGULAR_EXPRESSION "refine stage [^\n]*enforcenet-refine.pt: 2 iterations, plain regression\nrefine stage [^\n]*enforcenet.pt: 2 iterations, plain regression\nmanhattan stage: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320.pt: [^\n]*mirror averaging on\n.*summary median_ms=[0-9.]+ p95_ms=[0-9.]+\n$")
    # The bundled default chain (camloc-cli localize --chain default): its stages listed in
    # order, the translation stages' files as the chain repeats them, the forward stage last
    # (ctest's expressions have no {n}: the repeats are written out).
    add_test(NAME bench_localize_chain COMMAND camloc-bench-localize --chain default --frames 1 --threads 2)
    set_tests_properties(bench_localize_chain PROPERTIES LABELS bench TIMEOUT 300
      ENVIRONMENT "CAMLOC_RESOURCE_DIR=${CMAKE_SOURCE_DIR}/resources"
      PASS_REGULAR_EXPRESSION "model [^\n]*models/enforcenet.pt [^\n]*\n[^\n]*\nsettings K=4 [^\n]*\nchain default [^\n]*\nrefine stage [^\n]*enforcenet-refine.pt: 1 iterations[^\n]*\nrefine stage [^\n]*enforcenet-refine2.pt: 1 iterations[^\n]*\nmanhattan stage: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320-fine.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320-finer.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320-finer.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate320-finer.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate480.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate480.pt: [^\n]*\ntranslation stage [^\n]*enforcenet-translate480.pt: [^\n]*\nforward stage [^\n]*enforcenet-forward640.pt: 1 iteration, forward translation only, mirror averaging on\n.*summary median_ms=[0-9.]+ p95_ms=[0-9.]+\n$")
    # The throughput of a sequence both ways (one frame at a time on two threads, two at
    # once on one each): a line a round, the summary last.
    add_test(NAME bench_localize_throughput COMMAND camloc-bench-localize --throughput --frames 4 --rounds 2
             --threads 2 --model ${CMAKE_SOURCE_DIR}/resources/models/enforcenet.pt)
    set_tests_properties(bench_localize_throughput PROPERTIES LABELS bench TIMEOUT 120
      PASS_REGULAR_EXPRESSION "throughput: 4 frames[^\n]*\nround 1: within [0-9.]+ frames/s, frames [0-9.]+ frames/s\nround 2: [^\n]*\n[^\n]*\nsummary within_fps=[0-9.]+ frames_fps=[0-9.]+ ratio=[0-9.]+\n$")
  endif()
endif()
