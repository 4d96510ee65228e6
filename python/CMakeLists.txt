# The Python module `dexwrench` (pybind11 + numpy, Debian's packages), built when they are
# found. The package goes to BUILD/python/dexwrench (PYTHONPATH=BUILD/python) and is installed
# into DEXWRENCH_PYTHON_INSTALL_DIR.
option(DEXWRENCH_PYTHON "Build the Python module when pybind11 and numpy are found" ON)
if(NOT DEXWRENCH_PYTHON)
  message(STATUS "dexwrench: Python module OFF (DEXWRENCH_PYTHON=OFF)")
  return()
endif()

# Debian's interpreter: pybind11-dev and python3-numpy belong to it (a pyenv python3 on PATH
# would lack them). Another one can be named, e.g. on a machine with pip's torch and pybind11.
set(dw_default_python python3)
if(EXISTS /usr/bin/python3)
  set(dw_default_python /usr/bin/python3)
endif()
set(DEXWRENCH_PYTHON_EXECUTABLE ${dw_default_python} CACHE FILEPATH "Python interpreter of the module")
set(Python_EXECUTABLE ${DEXWRENCH_PYTHON_EXECUTABLE})
set(Python3_EXECUTABLE ${DEXWRENCH_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE dw_numpy_missing
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND OR dw_numpy_missing)
  message(STATUS "dexwrench: Python module OFF (needs pybind11-dev, python3-dev and python3-numpy for "
                 "${DEXWRENCH_PYTHON_EXECUTABLE})")
  return()
endif()
message(STATUS "dexwrench: Python module ON (${Python_EXECUTABLE}, Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

set(dw_py_package ${CMAKE_BINARY_DIR}/python/dexwrench)
# NO_EXTRAS: no LTO (a faster build; the work is done in the core and the plugins).
pybind11_add_module(dexwrench_python MODULE NO_EXTRAS src/module.cc src/energy.cc src/pipelines.cc)
target_link_libraries(dexwrench_python PRIVATE dexwrench_core nlohmann_json::nlohmann_json)
target_compile_definitions(dexwrench_python PRIVATE DEXWRENCH_VERSION_STRING="${PROJECT_VERSION}")
# The exact metrics (ray length) come from the sanity-check plugin's library when it is built.
if(TARGET dw_gws_sanity)
  target_link_libraries(dexwrench_python PRIVATE dw_gws_sanity)
  target_compile_definitions(dexwrench_python PRIVATE DEXWRENCH_PY_EXACT_METRICS=1)
endif()
set_target_properties(dexwrench_python PROPERTIES
    OUTPUT_NAME _core
    LIBRARY_OUTPUT_DIRECTORY ${dw_py_package}
    # PREFIX/lib/python3/dist-packages/dexwrench -> PREFIX/lib (libdexwrench.so)
    INSTALL_RPATH "$ORIGIN/../../..")
# Importing the module loads the plugins: build them with it.
get_property(dw_plugin_targets GLOBAL PROPERTY DW_PLUGIN_TARGETS)
if(dw_plugin_targets)
  add_dependencies(dexwrench_python ${dw_plugin_targets})
endif()

# The pure-Python part, copied beside the module (edits re-run the copy).
file(GLOB dw_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dexwrench/*.py)
foreach(source ${dw_py_sources})
  get_filename_component(file_name ${source} NAME)
  configure_file(${source} ${dw_py_package}/${file_name} COPYONLY)
endforeach()

set(DEXWRENCH_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "Where `cmake --install` puts the dexwrench package (relative to the prefix)")
install(TARGETS dexwrench_python LIBRARY DESTINATION ${DEXWRENCH_PYTHON_INSTALL_DIR}/dexwrench)
install(FILES ${dw_py_sources} DESTINATION ${DEXWRENCH_PYTHON_INSTALL_DIR}/dexwrench)

# pytest through ctest: exit 5 ("no tests collected") fails too, so a suite that lost its
# tests cannot pass silently.
if(BUILD_TESTING)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE dw_pytest_missing
                  OUTPUT_QUIET ERROR_QUIET)
  if(dw_pytest_missing)
    message(STATUS "dexwrench: Python tests skipped (no pytest for ${Python_EXECUTABLE}: python3-pytest)")
  else()
    add_test(NAME python_tests
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python_tests PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEXWRENCH_PLUGIN_PATH=;DEXWRENCH_CLI=$<TARGET_FILE:dexwrench>"
        TIMEOUT 600)
  endif()
endif()
