# Installation layout and the Debian package (CPack):
#   cmake --build build --target package   ->  build/camloc_<version>_amd64.deb
#
#   /usr/bin/camloc, /usr/bin/camloc-cli          (install rules of app/ and tools/)
#   /usr/share/camloc/                            resources/ (configs, models/ when present);
#                                                 found by camloc::ResourceDir()
#   /usr/share/applications/camloc.desktop
#   /usr/share/icons/hicolor/scalable/apps/camloc.svg, .../256x256/apps/camloc.png
#
# The package depends on the Debian runtime packages of the libraries the binaries link
# (found with `dpkg -S` on each NEEDED library; tests/packaging/check_deb.sh fails when a
# linked library's package is missing from this list).

set(CAMLOC_PACKAGING_DIR ${CMAKE_CURRENT_LIST_DIR})

if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/resources)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/ DESTINATION share/camloc)
endif()
install(FILES ${CAMLOC_PACKAGING_DIR}/camloc.desktop DESTINATION share/applications)
install(FILES ${CAMLOC_PACKAGING_DIR}/camloc.svg DESTINATION share/icons/hicolor/scalable/apps)

# The PNG icon is rendered from the SVG at build time (Qt5 Svg), when the GUI is built.
if(CAMLOC_BUILD_GUI AND NOT CAMLOC_BUILD_FUZZERS)
  find_package(Qt5 QUIET COMPONENTS Gui Svg)
  if(Qt5Svg_FOUND)
    add_executable(camloc_render_icon ${CAMLOC_PACKAGING_DIR}/render_icon.cc)
    target_link_libraries(camloc_render_icon PRIVATE Qt5::Gui Qt5::Svg)
    set_target_properties(camloc_render_icon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/packaging)
    set(icon_png ${CMAKE_BINARY_DIR}/packaging/camloc.png)
    add_custom_command(OUTPUT ${icon_png}
      COMMAND camloc_render_icon ${CAMLOC_PACKAGING_DIR}/camloc.svg ${icon_png} 256
      DEPENDS camloc_render_icon ${CAMLOC_PACKAGING_DIR}/camloc.svg
      COMMENT "Rendering the 256x256 icon")
    add_custom_target(camloc_icon_png ALL DEPENDS ${icon_png})
    install(FILES ${icon_png} DESTINATION share/icons/hicolor/256x256/apps)
  endif()
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME camloc)
set(CPACK_PACKAGE_VENDOR "camloc")
set(CPACK_PACKAGE_CONTACT "camloc maintainers <camloc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Monocular camera localization in sparse LiDAR maps")
set(CPACK_PACKAGE_DESCRIPTION
    "camloc localizes a monocular camera inside a sparse LiDAR point-cloud map with a learned \
iterative localizer (EnforceNet) or a mutual-information baseline. It ships the camloc GUI, \
the camloc-cli command line tool and the bundled default model.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/camloc")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)  # xz takes minutes on the LibTorch-sized binaries
# Runtime packages (Debian 12, bookworm) of the libraries the binaries link directly; libraries
# those pull in (pcl_common, Boost, TBB, ...) come with these packages' own dependencies.
set(CAMLOC_DEB_DEPENDS
    libc6 libgcc-s1 libstdc++6
    libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-photo406
    libpcl-io1.13 libembree3-3 libtorch1.13)
get_property(camloc_links_openmp GLOBAL PROPERTY CAMLOC_LINKS_OPENMP)
if(camloc_links_openmp)
  list(APPEND CAMLOC_DEB_DEPENDS libgomp1)
endif()
if(CAMLOC_BUILD_GUI)
  list(APPEND CAMLOC_DEB_DEPENDS libqt5core5a libqt5gui5 libqt5widgets5 libqt5charts5
       libvtk9.1 libvtk9.1-qt)
endif()
string(REPLACE ";" ", " CPACK_DEBIAN_PACKAGE_DEPENDS "${CAMLOC_DEB_DEPENDS}")
# LibTorch's matrix products go through libblas.so.3; Debian's reference BLAS (libblas3)
# makes the network several times slower than OpenBLAS (README, "The pose network").
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopenblas0-openmp")
include(CPack)

# tests/packaging: ResourceDir() unit test and the .deb check (label "package").
if(CAMLOC_BUILD_TESTS AND NOT CAMLOC_BUILD_FUZZERS)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/packaging ${CMAKE_BINARY_DIR}/tests/packaging)
endif()
