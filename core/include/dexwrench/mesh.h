// Triangle meshes of objects and what the experiments need from them.
//
// Convention: object frame, metres; triangles wound counter-clockwise seen from
// outside (right-hand rule gives the outward normal). Normals handed to the rest of
// dexwrench point *into* the object, as the paper's n_i.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dexwrench {

// A convex piece of a solid, for physics: the convex hull of its vertices. A fixed
// piece belongs to the surroundings (the panel around a button) and never moves.
struct ConvexPiece {
  std::vector<double> vertices;         // [V][3], object frame
  std::vector<std::int32_t> triangles;  // [T][3] into vertices: its closed surface (optional)
  bool fixed = false;
};

struct TriangleMesh {
  std::string name;
  std::vector<double> vertices;      // [V][3]
  std::vector<std::int32_t> triangles;  // [T][3], indices into vertices
  // How a physics engine should see the solid: convex pieces whose union it is.
  // Empty: the mesh is taken as convex (its hull). Geometry queries use the triangles.
  std::vector<ConvexPiece> pieces;
  std::int64_t vertex_count() const { return static_cast<std::int64_t>(vertices.size() / 3); }
  std::int64_t triangle_count() const { return static_cast<std::int64_t>(triangles.size() / 3); }
};

// The part of a solid that moves (its pieces not fixed), for contact queries: fingers
// touch the button, not the panel around it. The mesh itself when no piece is fixed or
// some piece has no triangles.
TriangleMesh moving_part(const TriangleMesh& mesh);

// Throws Error (prefixed by `where`) unless the mesh is non-empty, indices are in
// range and coordinates finite.
void check_mesh(const TriangleMesh& mesh, const std::string& where);

// True if every edge is shared by exactly two triangles with opposite orientation.
bool is_watertight(const TriangleMesh& mesh);

// Total surface area and enclosed signed volume (positive when wound outward).
double surface_area(const TriangleMesh& mesh);
double signed_volume(const TriangleMesh& mesh);

// Flips every triangle if the signed volume is negative, so normals face outward.
void orient_outward(TriangleMesh& mesh);

// Axis-aligned bounding box diagonal length.
double bounding_diagonal(const TriangleMesh& mesh);

struct SurfaceSamples {
  std::vector<double> points;   // [N][3]
  std::vector<double> normals;  // [N][3], inward unit normals
};

// N points uniform over the surface (triangles chosen by area), with inward face
// normals; seeded.
SurfaceSamples sample_surface(const TriangleMesh& mesh, std::int64_t count, std::uint64_t seed);

// Reads an OBJ, STL (ascii or binary) or PLY (ascii or binary little-endian) file by
// extension and cleans it (clean_mesh of mesh_clean.h: one vertex per position within
// 1e-6 x the diagonal, no repeated triangles, consistent winding). Throws Error naming
// the file and what was wrong (a UTF-16 file says so).
TriangleMesh load_mesh(const std::string& path);
// The same reader on data in memory; `extension` (".obj", ".stl", ".ply") picks the
// format and `path` names it in errors. The mesh is checked as load_mesh checks it.
TriangleMesh parse_mesh(std::string_view data, const std::string& extension, const std::string& path);

}  // namespace dexwrench
