// Mesh files in whatever format the user has: OBJ, STL and PLY through dexwrench's own
// readers (mesh.h), every other format through assimp (Debian's libassimp-dev: glTF/GLB,
// COLLADA, 3DS, FBX, OFF, ...) where the build has it. The only file that includes assimp.
#pragma once

#include <string>

#include "dexwrench/mesh.h"
#include "dexwrench/mesh_clean.h"

namespace dexwrench::objects {

// Whether this build reads formats beyond OBJ, STL and PLY (assimp was found).
bool assimp_available();

// Extensions (lower case, with the dot) that object.set takes from a folder: .obj, .stl,
// .ply and, with assimp, the common interchange formats (.gltf, .glb, .dae, .3ds, .fbx,
// .off). A manifest may name a file in any format assimp reads.
bool listed_mesh_extension(const std::string& extension);

// Reads a mesh file: .obj, .stl, .ply with load_mesh; any other extension with assimp (every
// mesh of the scene, node transforms applied, polygons triangulated; points and lines
// dropped), then checked and cleaned as load_mesh does (clean_mesh with kWeldTolerance).
// Throws Error naming the file: an unknown extension, a build without assimp, a file assimp
// cannot read (its message), a scene without triangles.
TriangleMesh read_mesh_file(const std::string& path, MeshCleanReport* report);

}  // namespace dexwrench::objects
