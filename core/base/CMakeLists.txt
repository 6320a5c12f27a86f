camloc_add_library(NAME base CORE
  SRCS progress.cc
  PUBLIC_DEPS Threads::Threads)
