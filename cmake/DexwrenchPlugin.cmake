# dexwrench_add_plugin(NAME name REGISTER fn SOURCES ... [CUDA_SOURCES ...] [LIBS ...])
#
# Builds one plugin folder into
#   dw_<name>              a static (PIC) library with the plugin's code, linked by tests
#   libdexwrench_<name>.so the loadable plugin: the library plus the C entry point that
#                          calls `void dexwrench::plugins::<fn>(dexwrench::Registry&)`
# and adds the folder's *_test.cc files to the test suite.
function(dexwrench_add_plugin)
  cmake_parse_arguments(P "" "NAME;REGISTER" "SOURCES;CUDA_SOURCES;LIBS" ${ARGN})
  set(lib dw_${P_NAME})
  set(sources ${P_SOURCES})
  if(DEXWRENCH_HAVE_CUDA AND P_CUDA_SOURCES)
    list(APPEND sources ${P_CUDA_SOURCES})
  endif()
  add_library(${lib} STATIC ${sources})
  target_include_directories(${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${lib} PUBLIC dexwrench_core ${P_LIBS})
  if(DEXWRENCH_HAVE_CUDA AND P_CUDA_SOURCES)
    target_compile_definitions(${lib} PUBLIC DEXWRENCH_WITH_CUDA=1)
    target_link_libraries(${lib} PUBLIC CUDA::cudart_static)
    set_target_properties(${lib} PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  endif()

  set(entry ${CMAKE_CURRENT_BINARY_DIR}/${P_NAME}_entry.cc)
  file(WRITE ${entry}.in
       "#include \"dexwrench/registry.h\"\n"
       "namespace dexwrench::plugins { void ${P_REGISTER}(::dexwrench::Registry&); }\n"
       "DEXWRENCH_PLUGIN_ENTRY(::dexwrench::plugins::${P_REGISTER})\n")
  configure_file(${entry}.in ${entry} COPYONLY)
  add_library(dexwrench_${P_NAME} MODULE ${entry})
  target_link_libraries(dexwrench_${P_NAME} PRIVATE ${lib})
  set_target_properties(dexwrench_${P_NAME} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${DEXWRENCH_PLUGIN_OUTPUT_DIR}
      INSTALL_RPATH "$ORIGIN/../..")  # lib/dexwrench/plugins -> lib (libdexwrench.so)
  install(TARGETS dexwrench_${P_NAME} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/dexwrench/plugins)

  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  set_property(GLOBAL APPEND PROPERTY DW_TEST_SOURCES ${tests})
  set_property(GLOBAL APPEND PROPERTY DW_TEST_LIBS ${lib})
  set_property(GLOBAL APPEND PROPERTY DW_PLUGIN_TARGETS dexwrench_${P_NAME})
endfunction()
