#include "test_util.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

namespace dexwrench::testing {

GradientCheck check_gradient(const GradientFunction& f, const std::vector<double>& x, double h,
                             double scale) {
  GradientCheck result;
  result.analytic.assign(x.size(), 0.0);
  f(x, &result.analytic);
  result.numeric.resize(x.size());
  std::vector<double> probe = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    probe[i] = x[i] + h;
    const double up = f(probe, nullptr);
    probe[i] = x[i] - h;
    const double down = f(probe, nullptr);
    probe[i] = x[i];
    result.numeric[i] = (up - down) / (2 * h);
    const double abs_error = std::abs(result.analytic[i] - result.numeric[i]);
    const double rel_error = abs_error / std::max(std::abs(result.numeric[i]), scale);
    if (rel_error > result.max_rel_error) {
      result.max_rel_error = rel_error;
      result.worst = static_cast<std::int64_t>(i);
    }
    result.max_abs_error = std::max(result.max_abs_error, abs_error);
  }
  return result;
}

std::string make_temp_dir(const std::string& prefix) {
  static std::mt19937_64 rng(std::random_device{}());
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto dir = std::filesystem::temp_directory_path() /
               (prefix + "-" + std::to_string(rng() % 1000000000));
    if (std::filesystem::create_directories(dir)) return dir.string();
  }
  return (std::filesystem::temp_directory_path() / prefix).string();
}

CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  const std::string full = command_line + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

CommandResult run_cli(const std::string& arguments) {
  return run_command(std::string("DEXWRENCH_PLUGIN_PATH= '") + DEXWRENCH_CLI + "' " + arguments);
}

bool plugin_built(const std::string& name) {
  return std::filesystem::exists(std::string(DEXWRENCH_TEST_PLUGIN_DIR) + "/libdexwrench_" + name + ".so");
}

void write_text(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace dexwrench::testing
