// The run page's bundled script and style sheet, generated at build time (tools/viewer/
// CMakeLists.txt, bundle.cmake): three.js and tools/viewer/web/src, minified by esbuild.
#pragma once

#include <string_view>

namespace dexwrench::viewer {

struct Assets {
  std::string_view script;       // one IIFE script, ASCII, no "</script"
  std::string_view style;        // CSS of the run page
  std::string_view three_version;
  std::string_view unavailable;  // non-empty when the build has no bundle: why, and how to fix it
};

const Assets& assets();

}  // namespace dexwrench::viewer
