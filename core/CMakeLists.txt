# The core library: registry, configs, pipelines, GWS building blocks, metrics, I/O.
file(GLOB core_sources CONFIGURE_DEPENDS src/*.cc)
list(FILTER core_sources EXCLUDE REGEX "_test\\.cc$")
if(DEXWRENCH_HAVE_CUDA)
  file(GLOB core_cuda_sources CONFIGURE_DEPENDS src/*.cu)
  list(APPEND core_sources ${core_cuda_sources})
endif()

add_library(dexwrench_core SHARED ${core_sources})
add_library(dexwrench::core ALIAS dexwrench_core)
target_include_directories(dexwrench_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dexwrench_core PUBLIC cxx_std_20)  # the headers are C++20, for users too
target_link_libraries(dexwrench_core
    PUBLIC OpenMP::OpenMP_CXX
    PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen ${CMAKE_DL_LIBS})
target_compile_definitions(dexwrench_core PRIVATE
    DEXWRENCH_BUILD_PLUGIN_DIR="${DEXWRENCH_PLUGIN_OUTPUT_DIR}"
    DEXWRENCH_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/dexwrench/plugins"
    DEXWRENCH_VERSION="${PROJECT_VERSION}")
if(DEXWRENCH_HAVE_CUDA)
  target_compile_definitions(dexwrench_core PUBLIC DEXWRENCH_WITH_CUDA=1)
  target_link_libraries(dexwrench_core PRIVATE CUDA::cudart_static)
endif()
# Plugins and tools use nlohmann::json in their .cc files; headers only see json_fwd.
target_link_libraries(dexwrench_core INTERFACE nlohmann_json::nlohmann_json)
set_target_properties(dexwrench_core PROPERTIES OUTPUT_NAME dexwrench
                      EXPORT_NAME core)  # dexwrench::core in the installed package

# The testing kit for plugin authors (dexwrench/testing.h), installed as dexwrench::testing.
add_library(dexwrench_testing STATIC testing/energy_case.cc testing/conformance.cc)
add_library(dexwrench::testing ALIAS dexwrench_testing)
target_link_libraries(dexwrench_testing PUBLIC dexwrench_core PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(dexwrench_testing PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME testing)

file(GLOB core_tests CONFIGURE_DEPENDS src/*_test.cc)
set_property(GLOBAL APPEND PROPERTY DW_TEST_SOURCES ${core_tests})

# Installed with the CMake package of cmake/DexwrenchPackage.cmake (export set dexwrenchTargets).
install(TARGETS dexwrench_core dexwrench_testing EXPORT dexwrenchTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
