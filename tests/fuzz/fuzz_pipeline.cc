// Fuzz target: the pipeline loader with "extends" and --set. The input is three parts
// separated by "=====" lines: the pipeline (written as p.json), the file it may extend
// (base.json), and --set assignments, one a line. The result is then read as a config,
// as a job's keys would read it.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/error.h"
#include "dexwrench/pipeline.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dexwrench;
  const std::vector<std::string> parts = fuzz::split_parts(data, size, 3);
  const std::string dir = fuzz::scratch_dir();
  fuzz::write_part(dir + "/p.json", parts[0]);
  fuzz::write_part(dir + "/base.json", parts.size() > 1 ? parts[1] : "{}");
  std::vector<std::string> overrides;
  if (parts.size() > 2) {
    std::istringstream lines(parts[2]);
    for (std::string line; std::getline(lines, line) && overrides.size() < 16;) overrides.push_back(line);
  }
  try {
    const Pipeline pipeline = load_pipeline(dir + "/p.json", overrides);
    const nlohmann::json& json = *pipeline.json;
    const std::vector<ConfigKey> keys = {
        string_key("type", "job.synthesis", {}, ""),       int_key("batch", 8, 1, 100000, ""),
        number_key("mu", 0.5, 0, 10, ""),                  string_key("backend", "cpu", {"cpu", "cuda", "auto"}, ""),
        numbers_key("task_wrench", {0, 0, 0, 0, 0, 1}, 6, ""), bool_key("quiet", false, ""),
        json_key("optimizer", ""),                         json_key("energies", "")};
    const Config config = Config::parse(json, keys, pipeline.path + ":", {"name", "output", "hand", "object"});
    if (config.json("optimizer").is_object())
      Config::parse(config.json("optimizer"), {int_key("iterations", 100, 0, 1000000, "")},
                    config.where("optimizer"), {"type"});
  } catch (const Error&) {
  }
  return 0;
}
