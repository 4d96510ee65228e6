// `decomposition.planes`: approximate convex decomposition by recursive plane cuts.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/decomposition.h"
#include "dexwrench/geometry.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::decomposition {

struct PlaneSplitOptions {
  double concavity = 0.018;    // target, relative to the bounding diagonal
  int max_pieces = 32;
  int resolution = 64;         // distance-grid cells along the longest side
  int surface_samples = 20000; // points on the surface besides the vertices
  int cuts_per_axis = 9;       // candidate planes per direction and split
  int search = 1;              // cuts tried per split near the target (1: greedy)
  std::string cache;           // folder; "" = no cache
};

class PlaneSplit final : public ConvexDecomposer {
 public:
  static std::vector<ConfigKey> keys();
  // The geometry plugin (exact signed distances, and a grid for speed) comes from `registry`.
  PlaneSplit(const Config& config, const Registry& registry);
  PlaneSplit(const PlaneSplitOptions& options, std::unique_ptr<GeometryBuilder> builder);
  DecompositionResult decompose(const TriangleMesh& mesh) const override;
  const PlaneSplitOptions& options() const { return options_; }

 private:
  DecompositionResult compute(const TriangleMesh& mesh) const;
  PlaneSplitOptions options_;
  std::unique_ptr<GeometryBuilder> builder_;
};

// The cache folder `cache: "auto"` means: $DEXWRENCH_CACHE/decomposition, else
// $XDG_CACHE_HOME/dexwrench/decomposition, else $HOME/.cache/dexwrench/decomposition
// ("" when none of them is set).
std::string default_cache_folder();

// Largest distance from the pieces' surfaces to the mesh, exactly at points spaced at
// most `spacing` over each piece's triangles (0 where a point is inside the mesh).
double measure_concavity(const std::vector<ConvexPiece>& pieces, const ObjectGeometry& mesh, double spacing);

}  // namespace dexwrench::decomposition
