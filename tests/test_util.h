// Helpers shared by every test: a gradient checker for energies and support
// mappings, temporary folders, and running the CLI.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dexwrench::testing {

// f(x, grad) returns the value and, when grad is non-null, writes df/dx.
using GradientFunction = std::function<double(const std::vector<double>& x, std::vector<double>* grad)>;

struct GradientCheck {
  double max_abs_error = 0;  // over components
  double max_rel_error = 0;  // |a - fd| / max(|fd|, scale)
  std::int64_t worst = -1;   // component index
  std::vector<double> analytic, numeric;
};

// Central differences with step h on every component of x.
GradientCheck check_gradient(const GradientFunction& f, const std::vector<double>& x,
                             double h = 1e-6, double scale = 1e-3);

// A fresh empty folder under the system temporary folder.
std::string make_temp_dir(const std::string& prefix);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing its output.
CommandResult run_command(const std::string& command_line);
// Runs the built CLI with arguments (appended verbatim).
CommandResult run_cli(const std::string& arguments);

// True when the build made the plugin library libdexwrench_<name>.so (CPU-only plugins
// are left out of GPU-machine builds, whose tests then skip what needs them).
bool plugin_built(const std::string& name);

// Writes text to a file (creating parents).
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

}  // namespace dexwrench::testing
