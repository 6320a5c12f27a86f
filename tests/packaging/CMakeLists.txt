# camloc::ResourceDir() and the Debian package.
camloc_add_test(NAME packaging_resources_test SRCS resources_test.cc DEPS camloc::base camloc::testing)

# Builds the .deb with cpack from this build tree (needs the binaries built: run after the
# build, as scripts/test does), checks its metadata and contents, unpacks it into a temporary
# root and runs camloc-cli from there.
find_program(CAMLOC_DPKG_DEB dpkg-deb)
if(CAMLOC_DPKG_DEB AND TARGET camloc-cli)
  add_test(NAME package_deb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh ${CMAKE_BINARY_DIR} ${CAMLOC_REAL_DATA_DIR}
            $<BOOL:${CAMLOC_BUILD_GUI}>)
  set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 300 RUN_SERIAL TRUE)
endif()
