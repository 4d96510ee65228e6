// `dexwrench view`: self-contained HTML pages of results (docs/viewer.md).
//
//   run page    a run folder of job.synthesis: the object, the hand at each pose (collision
//               spheres), contacts with normals and friction cones, the GWS samples and the
//               TWS in force and torque space, per-pose metrics, the energy per iteration.
//               Needs the bundled script (three.js); see viewer_assets.h.
//   table page  an experiment table {"rows": [{"task", "method", "ss", ...}]}: a bar chart of
//               success per task and method, and the table. Plain SVG, no script.
//
// Both return the whole page; nothing is written here (the caller writes it atomically).
#pragma once

#include <cstdint>
#include <string>

namespace dexwrench {
class Registry;
}

namespace dexwrench::viewer {

struct RunPageOptions {
  std::int64_t pose = 0;             // the pose shown first (0-based)
  std::int64_t gws_samples = 2000;   // directions of the GWS scatter views, per pose
  std::uint64_t seed = 0;            // seed of those directions
};

struct Page {
  std::string html;
  std::string description;  // one line for the CLI: what the page shows
};

// Rebuilds hand, object and contact model from RUN_DIR/summary.json's "settings" (file paths
// in it are relative to the folder the run was started from) and reads the run's arrays.
// Throws Error naming the file at fault; also when this build has no bundled script.
Page run_page(const Registry& registry, const std::string& run_dir, const RunPageOptions& options);

struct TablePageOptions {
  std::string metric = "ss";  // the row key charted
};

// Throws Error naming the file and JSON path at fault ("t.json: rows[2].ss: expected a number").
Page table_page(const std::string& table_path, const TablePageOptions& options);

}  // namespace dexwrench::viewer
