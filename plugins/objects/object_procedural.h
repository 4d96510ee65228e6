// `object.procedural`: a seeded, varied set of closed shapes standing in for the
// 49 YCB objects (see procedural_objects.h for the shapes).
#pragma once

#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/object_source.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::objects {

class ProceduralObjects final : public ObjectSource {
 public:
  // count (1..100000, default 49), seed (default 0), min_size / max_size (metres).
  static std::vector<ConfigKey> keys();
  explicit ProceduralObjects(const Config& config, const Registry* registry = nullptr);
  std::vector<TriangleMesh> meshes() const override;
  // One object, made on demand (a dataset of thousands holds a batch at a time).
  std::int64_t count() const override { return count_; }
  TriangleMesh mesh(std::int64_t index) const override;

 private:
  int count_;
  std::uint64_t seed_;
  double min_size_, max_size_;
  const Registry* registry_;
  Config config_;  // for the decomposition key
};

}  // namespace dexwrench::objects
