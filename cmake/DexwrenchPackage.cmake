# Install layout and the CMake package `dexwrench` (included once from the top-level
# CMakeLists.txt, after every target is defined).
#
#   cmake --install BUILD --prefix PREFIX   installs
#     PREFIX/bin/dexwrench                                  the CLI (RPATH $ORIGIN/../lib)
#     PREFIX/include/dexwrench/*.h                          the public headers
#     PREFIX/lib/libdexwrench.so                            the core
#     PREFIX/lib/dexwrench/plugins/libdexwrench_*.so        the plugins (RPATH $ORIGIN/../..)
#     PREFIX/lib/cmake/dexwrench/                           the package: find_package(dexwrench)
#
# The build tree is a package too (BUILD/dexwrenchConfig.cmake), for trying an outside
# plugin without installing: cmake -Ddexwrench_DIR=BUILD ...
include(CMakePackageConfigHelpers)

set(DW_PACKAGE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dexwrench)

# ---- installed package --------------------------------------------------------------
install(EXPORT dexwrenchTargets NAMESPACE dexwrench:: DESTINATION ${DW_PACKAGE_INSTALL_DIR})
set(DW_PACKAGE_EXECUTABLE ${CMAKE_INSTALL_BINDIR}/dexwrench)
set(DW_PACKAGE_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/dexwrench/plugins)
configure_package_config_file(
    ${CMAKE_CURRENT_LIST_DIR}/dexwrenchConfig.cmake.in
    ${CMAKE_BINARY_DIR}/package/dexwrenchConfig.cmake
    INSTALL_DESTINATION ${DW_PACKAGE_INSTALL_DIR}
    PATH_VARS DW_PACKAGE_EXECUTABLE DW_PACKAGE_PLUGIN_DIR)
# The ABI version (registry.h) is what plugins must match; the package version says
# which dexwrench this is: same major version (0.x: same minor) is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dexwrenchConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/dexwrenchConfig.cmake
              ${CMAKE_BINARY_DIR}/dexwrenchConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/DexwrenchExternalPlugin.cmake
        DESTINATION ${DW_PACKAGE_INSTALL_DIR})

# ---- build-tree package -------------------------------------------------------------
export(EXPORT dexwrenchTargets NAMESPACE dexwrench:: FILE ${CMAKE_BINARY_DIR}/dexwrenchTargets.cmake)
configure_file(${CMAKE_CURRENT_LIST_DIR}/DexwrenchExternalPlugin.cmake
               ${CMAKE_BINARY_DIR}/DexwrenchExternalPlugin.cmake COPYONLY)
set(DW_PACKAGE_EXECUTABLE ${CMAKE_BINARY_DIR}/dexwrench)
set(DW_PACKAGE_PLUGIN_DIR ${DEXWRENCH_PLUGIN_OUTPUT_DIR})
configure_package_config_file(
    ${CMAKE_CURRENT_LIST_DIR}/dexwrenchConfig.cmake.in
    ${CMAKE_BINARY_DIR}/dexwrenchConfig.cmake
    INSTALL_DESTINATION ${CMAKE_BINARY_DIR}
    INSTALL_PREFIX ${CMAKE_BINARY_DIR}
    PATH_VARS DW_PACKAGE_EXECUTABLE DW_PACKAGE_PLUGIN_DIR)
