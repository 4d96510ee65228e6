#include "object_parts.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "procedural_objects.h"

namespace dexwrench::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<ConfigKey> part_keys() {
  return {required(string_key("shape", "", {"box", "cylinder", "sphere", "capsule"}, "the primitive")),
          numbers_key("size", {0.05, 0.05, 0.05}, 3, "box: edge lengths x, y, z (m)"),
          number_key("radius", 0.03, 1e-4, 10, "cylinder, sphere, capsule: radius (m)"),
          number_key("height", 0.05, 1e-4, 10, "cylinder: height; capsule: straight length, along the part's z (m)"),
          numbers_key("position", {0, 0, 0}, 3, "centre in the object frame (m)"),
          numbers_key("rotation_deg", {0, 0, 0}, 3, "rotations about x, then y, then z (fixed axes, degrees)"),
          bool_key("fixed", false, "part of the surroundings: does not move in simulation")};
}

// R = Rz * Ry * Rx, row-major.
std::array<double, 9> rotation_xyz(const std::vector<double>& deg) {
  const double a = deg[0] * kPi / 180, b = deg[1] * kPi / 180, c = deg[2] * kPi / 180;
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
               sc = std::sin(c);
  return {cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa,
          sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa,
          -sb,     cb * sa,                cb * ca};
}

TriangleMesh make_part(const Config& c) {
  const std::string& shape = c.string("shape");
  TriangleMesh mesh;
  if (shape == "box") {
    for (double s : c.numbers("size")) require(s > 0, c.where("size") + ": expected positive edge lengths");
    mesh = make_box(c.numbers("size")[0], c.numbers("size")[1], c.numbers("size")[2]);
  }
  if (shape == "cylinder") mesh = make_cylinder(c.number("radius"), c.number("height"), 32);
  if (shape == "sphere") mesh = make_sphere(c.number("radius"), 2);
  if (shape == "capsule") mesh = make_capsule(c.number("radius"), c.number("height"), 24);
  const auto R = rotation_xyz(c.numbers("rotation_deg"));
  const auto& t = c.numbers("position");
  for (std::size_t v = 0; v < mesh.vertices.size(); v += 3) {
    const double x = mesh.vertices[v], y = mesh.vertices[v + 1], z = mesh.vertices[v + 2];
    for (int r = 0; r < 3; ++r) mesh.vertices[v + r] = R[3 * r] * x + R[3 * r + 1] * y + R[3 * r + 2] * z + t[r];
  }
  return mesh;
}

}  // namespace

std::vector<ConfigKey> PartsObject::keys() {
  return {required(json_key("parts", "[{shape, size | radius, height, position, rotation_deg, fixed}, ...]")),
          string_key("name", "parts", {}, "mesh name")};
}

PartsObject::PartsObject(const Config& config) {
  const nlohmann::json& parts = config.json("parts");
  require(parts.is_array() && !parts.empty(), config.where("parts") + ": expected a non-empty array of parts");
  mesh_.name = config.string("name");
  bool any_moving = false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Config c = Config::parse(parts[i], part_keys(), index_path(config.where("parts"), i), {});
    const TriangleMesh part = make_part(c);
    const auto offset = static_cast<std::int32_t>(mesh_.vertex_count());
    mesh_.vertices.insert(mesh_.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (std::int32_t index : part.triangles) mesh_.triangles.push_back(index + offset);
    mesh_.pieces.push_back({part.vertices, part.triangles, c.boolean("fixed")});
    any_moving = any_moving || !c.boolean("fixed");
  }
  require(any_moving, config.where("parts") + ": every part is fixed; at least one must be the object");
}

}  // namespace dexwrench::objects
