# Objects for experiments: object.mesh (a user's file) and object.procedural (a seeded set).
dexwrench_add_plugin(NAME objects REGISTER register_objects
  SOURCES register.cc object_mesh.cc object_procedural.cc object_shape.cc object_parts.cc procedural_objects.cc
          convex_hull.cc object_physics.cc object_set.cc self_intersection.cc volume_repair.cc mesh_import.cc)

# OpenVDB (Debian: libopenvdb-dev), optional: the volume repair and simplification of meshes
# (volume_repair.cc, the only file that includes it). Without it those meshes are refused.
find_path(DW_OPENVDB_INCLUDE openvdb/openvdb.h)
find_library(DW_OPENVDB_LIBRARY openvdb)
find_package(TBB QUIET CONFIG)
# OpenVDB's headers include Boost's (libopenvdb-dev does not pull libboost-dev in Debian 12).
find_path(DW_BOOST_CONVERSION_INCLUDE boost/numeric/conversion/conversion_traits.hpp)
if(DW_OPENVDB_INCLUDE AND DW_OPENVDB_LIBRARY AND TBB_FOUND AND DW_BOOST_CONVERSION_INCLUDE)
  message(STATUS "dexwrench: OpenVDB volume repair ON (${DW_OPENVDB_LIBRARY})")
  set_source_files_properties(volume_repair.cc PROPERTIES COMPILE_DEFINITIONS DEXWRENCH_HAVE_OPENVDB=1)
  target_include_directories(dw_objects SYSTEM PRIVATE ${DW_OPENVDB_INCLUDE})
  target_link_libraries(dw_objects PRIVATE ${DW_OPENVDB_LIBRARY} TBB::tbb)
else()
  message(STATUS "dexwrench: OpenVDB volume repair OFF (libopenvdb-dev, libtbb-dev or libboost-dev not found)")
endif()

# assimp (Debian: libassimp-dev), optional: mesh formats beyond OBJ, STL and PLY (glTF/GLB,
# COLLADA, 3DS, FBX, ...; mesh_import.cc, the only file that includes it). Without it such
# files are refused with a message saying so.
find_package(assimp CONFIG QUIET)
if(TARGET assimp::assimp)
  message(STATUS "dexwrench: assimp mesh import ON (${assimp_VERSION})")
  set_source_files_properties(mesh_import.cc PROPERTIES COMPILE_DEFINITIONS DEXWRENCH_HAVE_ASSIMP=1)
  target_link_libraries(dw_objects PRIVATE assimp::assimp)
else()
  message(STATUS "dexwrench: assimp mesh import OFF (libassimp-dev not found: .obj, .stl, .ply only)")
endif()
