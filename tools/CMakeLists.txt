find_package(CLI11 REQUIRED)

add_subdirectory(viewer)
add_executable(dexwrench cli/main.cc cli/gws_command.cc cli/new_command.cc cli/plugins_command.cc cli/view_command.cc)
target_link_libraries(dexwrench PRIVATE dexwrench_core dexwrench_viewer CLI11::CLI11)
target_compile_definitions(dexwrench PRIVATE DEXWRENCH_VERSION_STRING="${PROJECT_VERSION}"
                           DEXWRENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(dexwrench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS dexwrench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# What `dexwrench new` copies, and the tasks and hands its pipelines start from.
install(DIRECTORY scaffold DESTINATION ${CMAKE_INSTALL_DATADIR}/dexwrench)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/tasks ${CMAKE_SOURCE_DIR}/hands DESTINATION ${CMAKE_INSTALL_DATADIR}/dexwrench)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
