camloc_add_library(NAME base CORE
  SRCS memory.cc openmp_wait.cc progress.cc resources.cc
  PUBLIC_DEPS Threads::Threads)
# resources.cc falls back to the source tree's resources/ when run from a build tree.
set_source_files_properties(resources.cc PROPERTIES
  COMPILE_DEFINITIONS "CAMLOC_SOURCE_RESOURCE_DIR=\"${CAMLOC_SOURCE_DIR}/resources\"")
