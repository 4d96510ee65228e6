// dexwrench view: an HTML page of a run folder or of an experiment table (docs/viewer.md).
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.h"
#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "viewer.h"

namespace dexwrench::cli {

int run_view(const Registry& registry, const ViewOptions& o) {
  namespace fs = std::filesystem;
  // A folder is a run; a file is a table (or --table says so).
  const bool is_dir = fs::is_directory(o.input);
  if (!is_dir && !fs::exists(o.input)) throw Error(o.input + ": no such run folder or table file");
  const bool table = o.table || !is_dir;
  if (o.table && is_dir) throw Error(o.input + ": --table expects a JSON table file, got a folder");
  if (o.gws_samples < 1 || o.gws_samples > 100000)
    throw Error("--gws-samples: expected an integer in [1, 100000], got " + std::to_string(o.gws_samples));

  viewer::Page page;
  std::string out = o.out;
  if (table) {
    page = viewer::table_page(o.input, {o.metric});
    if (out.empty()) out = (fs::path(o.input).parent_path() / (fs::path(o.input).stem().string() + ".html")).string();
  } else {
    page = viewer::run_page(registry, o.input, {o.pose, o.gws_samples, o.seed});
    if (out.empty()) out = (fs::path(o.input) / "view.html").string();
  }
  // Whole page or nothing.
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) throw Error(out + ": the folder " + parent.string() + " does not exist");
  write_file_atomic(out, page.html);
  std::printf("view: %s -> %s (%.1f MB)\n", page.description.c_str(), out.c_str(), page.html.size() / 1e6);
  return 0;
}

}  // namespace dexwrench::cli
