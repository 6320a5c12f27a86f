camloc_add_test(NAME render_depth_renderer_test SRCS depth_renderer_test.cc
  DEPS camloc::render camloc::testing)
camloc_add_test(NAME render_colormap_test SRCS colormap_test.cc DEPS camloc::render)
