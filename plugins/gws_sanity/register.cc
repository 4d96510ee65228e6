// The only file of the GWS sanity check that talks to the registry. The exact
// metrics (exact_metrics.h) are plain functions used by the job.
#include <memory>

#include "dexwrench/registry.h"
#include "gws_table_job.h"

namespace dexwrench::plugins {

void register_gws_sanity(Registry& registry) {
  registry.add<Job>(
      {"job.gws_table",
       "sanity check of GWS estimators (paper Tables I-II): RLE, SP and time per method, beside the paper",
       {string_key("title", "GWS sanity check", {}, "table heading"),
        string_key("output", "results/gws_table", {}, "folder for table.md and table.json"),
        json_key("objects", "object block (default: object.procedural, the 49 stand-ins for YCB)"),
        numbers_key("mu", {0.2, 0.3, 0.5, 1.0}, -1, "friction coefficients, one per case in turn"),
        int_key("cases", 196, 1, 1000000, "test cases per contact count m"),
        int_key("rle_points", 100, 1, 1000000, "points per case whose exact ray length is solved for RLE"),
        int_key("sp_probes", 1000, 1, 1000000, "uniform probe directions per case for SP"),
        int_key("max_attempts", 200, 1, 100000, "contact resamplings per case to reach force closure"),
        bool_key("force_closure", true, "resample contacts until the case is force closure (as the paper)"),
        int_key("seed", 0, 0, 1LL << 53, "seed of contacts, RLE subsets and SP probes"),
        json_key("truth", "exact contact model the metrics measure against (default contact.pcf, delta 0)"),
        required(json_key("columns", "array of {label, m, method, cases?, paper?}"))},
       [&registry](const Config& config) { return std::make_unique<GwsTableJob>(registry, config); }});
}

}  // namespace dexwrench::plugins
