# decomposition.planes: approximate convex decomposition of object meshes for physics
# (recursive plane cuts, Qhull hulls, distances through geometry.bvh). A CPU-only plugin.
# DEXWRENCH_PHYSICS (default: with the CPU-only plugins) builds it on its own too, e.g. for the
# GPU machine's datasets (tools/device/gpu_dataset.sh: MuJoCo and Qhull carried as Debian packages).
if(NOT DEXWRENCH_CPU_PLUGINS AND NOT DEXWRENCH_PHYSICS)
  return()
endif()
find_package(Qhull REQUIRED)
dexwrench_add_plugin(NAME decomposition REGISTER register_decomposition
                     SOURCES plane_split.cc register.cc
                     LIBS Qhull::qhull_r Eigen3::Eigen)
