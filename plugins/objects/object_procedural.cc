#include "object_procedural.h"

#include "dexwrench/error.h"
#include "object_physics.h"
#include "procedural_objects.h"

namespace dexwrench::objects {

std::vector<ConfigKey> ProceduralObjects::keys() {
  return {
      int_key("count", 49, 1, 100000, "number of objects; families cycle every 7 (made on demand, one at a time, by job.dataset)"),
      int_key("seed", 0, 0, 1LL << 53, "random seed (the same seed gives the same meshes)"),
      number_key("min_size", 0.03, 0.001, 10.0, "smallest largest-dimension of an object, metres"),
      number_key("max_size", 0.15, 0.001, 10.0,
                 "largest largest-dimension of an object, metres (>= min_size)"),
      decomposition_key("for the torus family (the others are convex)")};
}

ProceduralObjects::ProceduralObjects(const Config& config, const Registry* registry)
    : count_(static_cast<int>(config.integer("count"))), seed_(static_cast<std::uint64_t>(config.integer("seed"))),
      min_size_(config.number("min_size")), max_size_(config.number("max_size")), registry_(registry),
      config_(config) {
  require(max_size_ >= min_size_, config.where("max_size") + ": expected a number >= min_size (" +
                                      std::to_string(min_size_) + "), got " + std::to_string(max_size_));
}

namespace {
bool is_torus(const TriangleMesh& mesh) { return mesh.name.rfind("torus", 0) == 0; }
}  // namespace

std::vector<TriangleMesh> ProceduralObjects::meshes() const {
  std::vector<TriangleMesh> meshes = make_procedural_objects(count_, seed_, min_size_, max_size_);
  decompose_meshes(registry_, config_, meshes, is_torus);
  return meshes;
}

TriangleMesh ProceduralObjects::mesh(std::int64_t index) const {
  std::vector<TriangleMesh> one = {make_procedural_object(static_cast<int>(index), count_, seed_, min_size_, max_size_)};
  decompose_meshes(registry_, config_, one, is_torus, /*quiet=*/true);
  return std::move(one.front());
}

}  // namespace dexwrench::objects
