# camloc-cli: one file per subcommand (cmd_<name>.cc), each registering itself.
configure_file(version.h.in ${CMAKE_BINARY_DIR}/generated/tools/version.h @ONLY)
file(GLOB CAMLOC_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(camloc-cli cli_main.cc localize_chain.cc ${CAMLOC_CLI_COMMANDS})
target_include_directories(camloc-cli PRIVATE ${CMAKE_BINARY_DIR}/generated ${CAMLOC_SOURCE_DIR})
target_compile_options(camloc-cli PRIVATE -Wall -Wextra)
target_link_libraries(camloc-cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
# tools depend on core only.
foreach(module base geometry io map render sim dataset pairs model localize eval annotate calib)
  if(TARGET camloc_${module})
    target_link_libraries(camloc-cli PRIVATE camloc::${module})
  endif()
endforeach()
install(TARGETS camloc-cli RUNTIME DESTINATION bin)
