# dexwrench_add_external_plugin(NAME name SOURCES ... [REGISTER fn] [LIBS ...]
#                               [OUTPUT_DIRECTORY dir] [INSTALL_DESTINATION dir | NO_INSTALL])
#
# Builds a plugin outside the dexwrench tree into one loadable module,
# libdexwrench_<name>.so (the name the plugin loader looks for), compiled as C++20 with
# position-independent code and linked against dexwrench::core. Installed with the
# package (find_package(dexwrench) includes this file).
#
#   NAME                 [a-z0-9_]+; the file is libdexwrench_<NAME>.so, the target dexwrench_<NAME>
#   SOURCES              the plugin's sources; one of them holds DEXWRENCH_PLUGIN_ENTRY(fn) ...
#   REGISTER fn          ... or name `void fn(dexwrench::Registry&)` (declared at global scope,
#                        or qualified: my_lab::register_plugins) and the entry point is generated
#   LIBS                 more libraries to link (PRIVATE)
#   OUTPUT_DIRECTORY     where the module is built (default ${CMAKE_BINARY_DIR}/plugins): point
#                        DEXWRENCH_PLUGIN_PATH at it to load the plugin from the build tree
#   INSTALL_DESTINATION  install folder (default ${CMAKE_INSTALL_LIBDIR}/dexwrench/plugins
#                        under the project's own prefix); NO_INSTALL: none
#
# The module's RPATH names the folder of libdexwrench.so, so it loads from any host.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(dexwrench_add_external_plugin)
  cmake_parse_arguments(P "NO_INSTALL" "NAME;REGISTER;OUTPUT_DIRECTORY;INSTALL_DESTINATION"
                        "SOURCES;LIBS" ${ARGN})
  if(NOT P_NAME MATCHES "^[a-z0-9_]+$")
    message(FATAL_ERROR "dexwrench_add_external_plugin: NAME must match [a-z0-9_]+, got '${P_NAME}'")
  endif()
  if(NOT P_SOURCES)
    message(FATAL_ERROR "dexwrench_add_external_plugin(${P_NAME}): SOURCES is empty")
  endif()
  if(P_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dexwrench_add_external_plugin(${P_NAME}): unknown arguments ${P_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET dexwrench::core)
    message(FATAL_ERROR "dexwrench_add_external_plugin(${P_NAME}): call find_package(dexwrench) first")
  endif()
  set(target dexwrench_${P_NAME})
  set(sources ${P_SOURCES})

  # The C entry point, when the plugin names its register function instead of writing it.
  if(P_REGISTER)
    set(entry ${CMAKE_CURRENT_BINARY_DIR}/${target}_entry.cc)
    string(REGEX REPLACE "::[^:]+$" "" register_ns "${P_REGISTER}")
    string(REGEX REPLACE "^.*::" "" register_fn "${P_REGISTER}")
    if(register_ns STREQUAL P_REGISTER)
      set(declaration "void ${register_fn}(::dexwrench::Registry&);")
    else()
      set(declaration "namespace ${register_ns} { void ${register_fn}(::dexwrench::Registry&); }")
    endif()
    file(CONFIGURE OUTPUT ${entry} CONTENT
         "#include \"dexwrench/registry.h\"\n${declaration}\nDEXWRENCH_PLUGIN_ENTRY(::${P_REGISTER})\n")
    list(APPEND sources ${entry})
  endif()

  add_library(${target} MODULE ${sources})
  target_link_libraries(${target} PRIVATE dexwrench::core ${P_LIBS})
  target_compile_features(${target} PRIVATE cxx_std_20)
  if(NOT P_OUTPUT_DIRECTORY)
    set(P_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
  endif()
  # The core's folder in the RPATH: hosts other than the dexwrench CLI (Python, a test)
  # need not have loaded libdexwrench.so already.
  get_target_property(core_location dexwrench::core LOCATION)
  get_filename_component(core_dir "${core_location}" DIRECTORY)
  set_target_properties(${target} PROPERTIES
      PREFIX "lib" SUFFIX ".so"
      POSITION_INDEPENDENT_CODE ON
      CXX_EXTENSIONS OFF
      LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIRECTORY}
      INSTALL_RPATH "${core_dir}")

  if(NOT P_NO_INSTALL)
    if(NOT P_INSTALL_DESTINATION)
      set(P_INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/dexwrench/plugins)
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${P_INSTALL_DESTINATION})
  endif()
endfunction()
