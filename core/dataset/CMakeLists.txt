# The data set layout on disk: reader, splits, and the generator (which drives core/sim).
camloc_add_library(NAME dataset CORE
  SRCS layout.cc splits.cc dataset.cc generate.cc
  PUBLIC_DEPS camloc::io camloc::geometry camloc::sim opencv_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Training pairs rendered on the fly; separate so the data set reader needs no LibTorch.
camloc_add_library(NAME pairs CORE
  SRCS pair_sampler.cc training_set.cc
  PUBLIC_DEPS camloc::dataset camloc::render camloc::model camloc::io)
