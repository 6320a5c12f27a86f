# Failure-case annotations of a sequence: tags, severity, notes, bookmarks, suggestions
# from per-frame errors or confidences; the annotations.json sidecar with atomic saves and
# undo/redo.
camloc_add_library(NAME annotate CORE
  SRCS annotation_set.cc annotation_json.cc atomic_file.cc undo_stack.cc annotation_store.cc
       suggestions.cc
  PUBLIC_DEPS camloc::base
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
