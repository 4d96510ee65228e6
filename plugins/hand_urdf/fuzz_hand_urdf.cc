// Fuzz target: a hand's sidecar JSON and its URDF. The input is the sidecar, a line
// "=====", then the URDF; the sidecar's "urdf" key names the second part as hand.urdf.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../../tests/fuzz/fuzz_input.h"
#include "dexwrench/error.h"
#include "hand_urdf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dexwrench;
  const std::vector<std::string> parts = fuzz::split_parts(data, size, 2);
  const std::string dir = fuzz::scratch_dir();
  fuzz::write_part(dir + "/hand.json", parts[0]);
  fuzz::write_part(dir + "/hand.urdf", parts.size() > 1 ? parts[1] : "");
  try {
    (void)hands::load_hand(dir + "/hand.json");
  } catch (const Error&) {
  }
  return 0;
}
