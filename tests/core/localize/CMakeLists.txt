camloc_add_test(NAME localize_nelder_mead_test SRCS nelder_mead_test.cc DEPS camloc::localize)
camloc_add_test(NAME localize_nmi_test SRCS nmi_test.cc DEPS camloc::localize)
camloc_add_test(NAME localize_learned_localizer_test SRCS learned_localizer_test.cc
  DEPS camloc::localize camloc::testing)
camloc_add_test(NAME localize_nmi_localizer_test SRCS nmi_localizer_test.cc
  DEPS camloc::localize camloc::testing)
camloc_add_test(NAME localize_trace_io_test SRCS trace_io_test.cc DEPS camloc::localize camloc::testing)
if(TARGET camloc_model)
  camloc_add_test(NAME localize_pose_net_predictor_test SRCS pose_net_predictor_test.cc
    DEPS camloc::localize camloc::model camloc::testing)
endif()
# The bundled model (resources/models/) on a generated garage it never saw.
if(TARGET camloc_model AND TARGET camloc_dataset)
  camloc_add_test(NAME localize_bundled_model_test SRCS bundled_model_test.cc
    DEPS camloc::localize camloc::model camloc::dataset camloc::eval camloc::testing)
endif()
camloc_add_test(NAME localize_chained_localizer_test SRCS chained_localizer_test.cc
  DEPS camloc::localize camloc::testing)
if(TARGET camloc_dataset)
  camloc_add_test(NAME localize_manhattan_test SRCS manhattan_test.cc
    DEPS camloc::localize camloc::dataset camloc::eval camloc::testing)
endif()
camloc_add_test(NAME localize_sequence_test SRCS sequence_test.cc DEPS camloc::localize camloc::testing)
camloc_add_test(NAME localize_multi_start_test SRCS multi_start_test.cc DEPS camloc::localize camloc::testing)
camloc_add_test(NAME localize_bundled_chain_test SRCS bundled_chain_test.cc DEPS camloc::localize)
camloc_add_test(NAME localize_chain_plan_test SRCS chain_plan_test.cc DEPS camloc::localize)
