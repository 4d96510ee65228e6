# penetration.fcl: exact hand-object penetration depth (the MP metric) through an
# FCL BVH of the object's triangles (a CPU-only plugin).
if(NOT DEXWRENCH_CPU_PLUGINS)
  return()
endif()
find_package(fcl REQUIRED)
dexwrench_add_plugin(NAME geometry_fcl REGISTER register_geometry_fcl
                     SOURCES fcl_penetration.cc register.cc
                     LIBS fcl)
