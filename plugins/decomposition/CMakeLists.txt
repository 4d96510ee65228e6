# decomposition.planes: approximate convex decomposition of object meshes for physics
# (recursive plane cuts, Qhull hulls, distances through geometry.bvh). A CPU-only plugin.
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(Qhull REQUIRED)
dexwrench_add_plugin(NAME decomposition REGISTER register_decomposition
                     SOURCES plane_split.cc register.cc
                     LIBS Qhull::qhull_r Eigen3::Eigen)
