# evaluator.mujoco: physics evaluation of poses in MuJoCo 2.2.2 (Debian's libmujoco-dev),
# and the MJCF export of a pose (a CPU-only plugin).
# DEXWRENCH_PHYSICS (default: with the CPU-only plugins) builds it on its own too, e.g. for the
# GPU machine's datasets (tools/device/gpu_dataset.sh: MuJoCo and Qhull carried as Debian packages).
if(NOT DEXWRENCH_CPU_PLUGINS AND NOT DEXWRENCH_PHYSICS)
  return()
endif()
# The header and the library directly: Debian's mujocoConfig.cmake also demands OpenGL
# development files, which physics alone does not need.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(dexwrench_mujoco INTERFACE)
target_include_directories(dexwrench_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(dexwrench_mujoco INTERFACE ${MUJOCO_LIBRARY})
dexwrench_add_plugin(NAME eval_mujoco REGISTER register_eval_mujoco
                     SOURCES mjcf_scene.cc mujoco_evaluator.cc register.cc
                     LIBS dexwrench_mujoco)
# An independent re-reading of exported scenes (docs/evaluation.md, "Export = evaluation").
add_executable(dexwrench_mjcf_check mjcf_check.cc)
target_link_libraries(dexwrench_mjcf_check PRIVATE dexwrench_mujoco)
set_target_properties(dexwrench_mjcf_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
