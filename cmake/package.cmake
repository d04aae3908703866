# `cpack -G DEB` in build/ (docs/model.md §15; scripts/check_deb.sh checks the package): one .deb
# with the program, the headers, the static libraries, the CMake package and the Python module,
# installed under /usr. Depends: the Debian 12 run-time libraries of the program and the module,
# and the -dev packages a consumer of the CMake package links against.
set(CPACK_PACKAGE_NAME vacts)
set(CPACK_PACKAGE_VENDOR "vacts developers")
set(CPACK_PACKAGE_CONTACT "vacts developers <vacts@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the program and the module need, found by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
string(CONCAT VACTS_DEB_DEPENDS
       "libeigen3-dev, libyaml-cpp-dev, nlohmann-json3-dev, libtbb-dev, libssl-dev, "
       "libnlopt-cxx-dev, coinor-libipopt-dev, libcgal-dev, libsuitesparse-dev, zlib1g-dev, "
       "libzstd-dev")
if(VACTS_PYTHON)
  string(APPEND VACTS_DEB_DEPENDS ", python3 (>= 3.11), python3 (<< 3.12), python3-pandas, "
                "python3-zstandard")
endif()
if(VACTS_MPI)
  string(APPEND VACTS_DEB_DEPENDS ", libopenmpi-dev")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${VACTS_DEB_DEPENDS}")
include(CPack)
