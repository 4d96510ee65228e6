# Objects for experiments: object.mesh (a user's file) and object.procedural (a seeded set).
dexwrench_add_plugin(NAME objects REGISTER register_objects
  SOURCES register.cc object_mesh.cc object_procedural.cc object_shape.cc object_parts.cc procedural_objects.cc convex_hull.cc object_physics.cc object_set.cc)
