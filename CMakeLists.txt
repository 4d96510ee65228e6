cmake_minimum_required(VERSION 3.25)
project(dexwrench VERSION 0.1.0 LANGUAGES C CXX)

# ---- options -----------------------------------------------------------------
option(DEXWRENCH_CUDA "Build the CUDA backends when nvcc is found" ON)
option(DEXWRENCH_CPU_PLUGINS "Build the CPU-only plugins (Qhull, NLopt, Ceres, FCL, Embree, MuJoCo)" ON)
option(DEXWRENCH_PHYSICS "Build evaluator.mujoco and decomposition.planes even without the other CPU-only plugins" OFF)
option(DEXWRENCH_NATIVE "Optimize for this machine's processor (-march=native)" ON)
option(BUILD_TESTING "Build the GoogleTest suite" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CUDA_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(DEXWRENCH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native DW_HAS_MARCH_NATIVE)
  if(DW_HAS_MARCH_NATIVE)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
  endif()
endif()
# -fno-math-errno: sqrt without an errno branch, so loops over directions vectorize.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)

# ---- CUDA (optional) -----------------------------------------------------------
set(DEXWRENCH_HAVE_CUDA OFF)
if(DEXWRENCH_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)  # Hopper (H100); override for other cards
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(DEXWRENCH_HAVE_CUDA ON)
  endif()
endif()
message(STATUS "dexwrench: CUDA backend ${DEXWRENCH_HAVE_CUDA}, CPU-only plugins ${DEXWRENCH_CPU_PLUGINS}")

# ---- dependencies shared by everything -------------------------------------------
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

set(DEXWRENCH_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
include(GNUInstallDirs)
include(cmake/DexwrenchPlugin.cmake)
include(cmake/DexwrenchFuzz.cmake)

# Before the plugins: a plugin folder may add whole-process tests of its own (add_test).
if(BUILD_TESTING)
  enable_testing()
endif()
add_subdirectory(core)

# Every plugin is one folder with its own CMakeLists.txt: adding one changes nothing here.
file(GLOB DW_PLUGIN_LISTS CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/contact_models/*/CMakeLists.txt
     ${CMAKE_SOURCE_DIR}/energies/*/CMakeLists.txt
     ${CMAKE_SOURCE_DIR}/optimizers/*/CMakeLists.txt
     ${CMAKE_SOURCE_DIR}/plugins/*/CMakeLists.txt)
list(SORT DW_PLUGIN_LISTS)
foreach(list_file ${DW_PLUGIN_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

add_subdirectory(tools)

# ---- install + CMake package (find_package(dexwrench) for plugins outside the tree) ----
include(cmake/DexwrenchPackage.cmake)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module (after the tests: it adds its pytest suite to ctest).
add_subdirectory(python)
