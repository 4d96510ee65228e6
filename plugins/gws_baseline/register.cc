// The only file of gws.discretized that talks to the registry.
#include <memory>

#include "discretized.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_gws_baseline(Registry& registry) {
  registry.add<GwsMethod>(
      {"gws.discretized",
       "classic baseline (Table I): L-infinity GWS of d-edge friction pyramids, convex hull by Qhull",
       {int_key("edges", 4, 3, 32, "edges d of each contact's friction pyramid"),
        bool_key("normalize", true,
                 "contact position normalization p' = (p - mean) / d, the same frame as ours"),
        int_key("max_points", 2000000, 1, 2147483647,
                "refuse cases whose Minkowski sum has more than this many points, (d + 1)^m")},
       [](const Config& config) {
         DiscretizedOptions options;
         options.edges = static_cast<int>(config.integer("edges"));
         options.normalize = config.boolean("normalize");
         options.max_points = config.integer("max_points");
         return std::make_unique<DiscretizedGws>(options);
       }});
}

}  // namespace dexwrench::plugins
