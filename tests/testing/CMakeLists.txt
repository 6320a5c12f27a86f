# Shared test helpers: pose matchers, random poses, paths of test data.
camloc_add_library(NAME testing SRCS testing.cc PUBLIC_DEPS camloc::geometry GTest::gtest GTest::gmock)
target_compile_definitions(camloc_testing PRIVATE
    CAMLOC_REAL_DATA_DIR_VALUE="${CAMLOC_REAL_DATA_DIR}"
    CAMLOC_TEST_DATA_DIR_VALUE="${CAMLOC_SOURCE_DIR}/tests/data")
