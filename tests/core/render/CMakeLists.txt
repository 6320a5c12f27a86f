camloc_add_test(NAME render_depth_renderer_test SRCS depth_renderer_test.cc
  DEPS camloc::render camloc::testing)
camloc_add_test(NAME render_colormap_test SRCS colormap_test.cc DEPS camloc::render)
# Against real KITTI frames (needs core/io) and through camloc-cli.
if(TARGET camloc_io)
  camloc_add_test(NAME render_kitti_test SRCS kitti_test.cc DEPS camloc::render camloc::io camloc::testing)
  if(TARGET camloc-cli)
    camloc_add_test(NAME render_cli_test SRCS cli_test.cc DEPS camloc::render camloc::io camloc::testing)
    target_compile_definitions(render_cli_test PRIVATE CAMLOC_CLI_PATH="$<TARGET_FILE:camloc-cli>")
    add_dependencies(render_cli_test camloc-cli)
  endif()
endif()
