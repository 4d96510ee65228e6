// `object.parts`: a solid made of posed primitives (a lever on a hub, a bag with a strap,
// a button in a panel). The triangles of all parts make the mesh the geometry queries
// see; each part is also a convex piece for physics, and a part marked "fixed" belongs to
// the surroundings (it does not move with the object in simulation).
//
//   {"type": "object.parts", "name": "drawer", "parts": [
//      {"shape": "box", "size": [0.3, 0.02, 0.12]},
//      {"shape": "capsule", "radius": 0.006, "height": 0.1, "position": [0, 0.03, 0],
//       "rotation_deg": [0, 90, 0]}]}
//
// Parts should touch or be apart, not overlap deeply: inside an overlap the sign of the
// distance to the union is not defined by the triangles.
#pragma once

#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench::objects {

class PartsObject final : public ObjectSource {
 public:
  static std::vector<ConfigKey> keys();
  explicit PartsObject(const Config& config);
  std::vector<TriangleMesh> meshes() const override { return {mesh_}; }

 private:
  TriangleMesh mesh_;
};

}  // namespace dexwrench::objects
