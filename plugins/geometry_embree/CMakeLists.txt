# geometry.embree: closest points, normals and signed distances on object meshes
# through an Embree 3 BVH (a CPU-only plugin).
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(embree 3 REQUIRED)
dexwrench_add_plugin(NAME geometry_embree REGISTER register_geometry_embree
                     SOURCES embree_geometry.cc register.cc
                     LIBS embree)
