#include "object_shape.h"

#include "dexwrench/error.h"
#include "object_physics.h"
#include "procedural_objects.h"

namespace dexwrench::objects {

std::vector<ConfigKey> ShapeObject::keys() {
  return {required(string_key("shape", "", {"box", "cylinder", "sphere", "capsule", "torus"}, "the primitive")),
          numbers_key("size", {0.05, 0.05, 0.05}, 3, "box: edge lengths x, y, z (m)"),
          number_key("radius", 0.03, 1e-4, 10, "cylinder, sphere, capsule: radius; torus: tube radius (m)"),
          number_key("height", 0.05, 1e-4, 10, "cylinder: height; capsule: length of the straight part (m)"),
          number_key("ring_radius", 0.04, 1e-4, 10, "torus: radius of the ring's centre line (m)"),
          numbers_key("position", {0, 0, 0}, 3, "where the shape's centre sits in the object frame (m)"),
          string_key("name", "", {}, "mesh name (default: the shape)"),
          decomposition_key("for the torus (the other shapes are convex)")};
}

ShapeObject::ShapeObject(const Config& c, const Registry* registry) {
  const std::string& shape = c.string("shape");
  const auto& size = c.numbers("size");
  for (double s : size) require(s > 0, c.where("size") + ": expected positive edge lengths");
  // Axis of revolution shapes: z.
  if (shape == "box") mesh_ = make_box(size[0], size[1], size[2]);
  if (shape == "cylinder") mesh_ = make_cylinder(c.number("radius"), c.number("height"), 48);
  if (shape == "sphere") mesh_ = make_sphere(c.number("radius"), 3);
  if (shape == "capsule") mesh_ = make_capsule(c.number("radius"), c.number("height"), 32);
  if (shape == "torus") {
    require(c.number("ring_radius") > c.number("radius"),
            c.where("ring_radius") + ": expected a ring radius larger than the tube radius");
    mesh_ = make_torus(c.number("ring_radius"), c.number("radius"), 48, 24);
  }
  const auto& at = c.numbers("position");
  translate_mesh(mesh_, at[0], at[1], at[2]);
  mesh_.name = c.string("name").empty() ? shape : c.string("name");
  std::vector<TriangleMesh> meshes = {std::move(mesh_)};
  decompose_meshes(registry, c, meshes, [&](const TriangleMesh&) { return shape == "torus"; });
  mesh_ = std::move(meshes[0]);
}

}  // namespace dexwrench::objects
