# evaluator.mujoco: physics evaluation of poses in MuJoCo 2.2.2 (Debian's libmujoco-dev),
# and the MJCF export of a pose (a CPU-only plugin).
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(mujoco REQUIRED)
dexwrench_add_plugin(NAME eval_mujoco REGISTER register_eval_mujoco
                     SOURCES mjcf_scene.cc mujoco_evaluator.cc register.cc
                     LIBS mujoco::mujoco)
