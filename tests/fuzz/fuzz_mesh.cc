// Fuzz target: the OBJ, STL and PLY readers. The first byte picks the format; the rest
// is the file. Any exception but dexwrench::Error (a clear message) is a defect.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dexwrench/error.h"
#include "dexwrench/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".obj", ".stl", ".ply"};
  const char* extension = kExtensions[data[0] % 3];
  const std::string_view body(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const dexwrench::TriangleMesh mesh = dexwrench::parse_mesh(body, extension, std::string("fuzz") + extension);
    // What the rest of dexwrench does first with a loaded mesh.
    (void)dexwrench::is_watertight(mesh);
    (void)dexwrench::signed_volume(mesh);
    (void)dexwrench::bounding_diagonal(mesh);
  } catch (const dexwrench::Error&) {
  }
  return 0;
}
