#include "mesh_import.h"

#include <algorithm>
#include <filesystem>

#include "dexwrench/error.h"

#ifdef DEXWRENCH_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace dexwrench::objects {
namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool own_format(const std::string& extension) {
  return extension == ".obj" || extension == ".stl" || extension == ".ply";
}

#ifdef DEXWRENCH_HAVE_ASSIMP
TriangleMesh read_with_assimp(const std::string& path, const std::string& extension) {
  Assimp::Importer importer;
  require(!extension.empty() && importer.IsExtensionSupported(extension),
          path + ": unsupported extension '" + extension +
              "' (dexwrench reads .obj, .stl and .ply; through assimp also .gltf, .glb, .dae, .3ds, .fbx, .off "
              "and the other formats assimp knows, but not this one)");
  std::error_code error;
  require(std::filesystem::exists(path, error), path + ": no such file");
  require(!std::filesystem::is_directory(path, error), path + ": is a folder, not a mesh file");
  // Points and lines are no surface: dropped by the import.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // The file's own axes (COLLADA's up axis would turn a Z-up scene to Y-up); its unit is
  // applied, so a COLLADA file in centimetres comes in metres.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType |
                aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw Error(path + ": cannot read it (assimp: " + importer.GetErrorString() + ")");
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const auto offset = static_cast<std::int64_t>(mesh.vertex_count());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.insert(mesh.vertices.end(), {p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines, if any are left
      for (int k = 0; k < 3; ++k) mesh.triangles.push_back(static_cast<std::int32_t>(offset + face.mIndices[k]));
    }
  }
  require(!mesh.triangles.empty(), path + ": no triangles (the file holds " + std::to_string(scene->mNumMeshes) +
                                       " meshes, none with faces)");
  return mesh;
}
#endif

}  // namespace

bool assimp_available() {
#ifdef DEXWRENCH_HAVE_ASSIMP
  return true;
#else
  return false;
#endif
}

bool listed_mesh_extension(const std::string& extension) {
  if (own_format(extension)) return true;
  static const char* const kCommon[] = {".gltf", ".glb", ".dae", ".3ds", ".fbx", ".off"};
  return assimp_available() && std::find(std::begin(kCommon), std::end(kCommon), extension) != std::end(kCommon);
}

TriangleMesh read_mesh_file(const std::string& path, MeshCleanReport* report) {
  const std::string extension = lower_extension(path);
  if (own_format(extension)) return load_mesh(path, report);
#ifdef DEXWRENCH_HAVE_ASSIMP
  TriangleMesh mesh = read_with_assimp(path, extension);
  // As load_mesh does for its own formats: a usable mesh, one vertex per position.
  check_mesh(mesh, path);
  const MeshCleanReport cleaned = clean_mesh(mesh, kWeldTolerance);
  if (report) *report = cleaned;
  check_mesh(mesh, path);
  mesh.name = std::filesystem::path(path).stem().string();
  return mesh;
#else
  throw Error(path + ": unsupported extension '" + extension +
              "': this build reads .obj, .stl and .ply; other formats (glTF, COLLADA, 3DS, FBX, ...) are read "
              "through assimp, which this build lacks (install libassimp-dev and build again)");
#endif
}

}  // namespace dexwrench::objects
