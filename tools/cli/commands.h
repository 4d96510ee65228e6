// Subcommands of the dexwrench CLI. Each returns the process exit code and throws
// dexwrench::Error on bad input (main prints it and exits 1).
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace dexwrench {
class Registry;

namespace cli {

struct GwsOptions {
  std::string contacts, out, model = "pcf", backend = "cpu";
  double mu = 0.5, mu2 = 0.0, delta_deg = 15.0;
  long long samples = 100000;
  unsigned long long seed = 0;
  bool no_normalize = false, npy = false;
  std::vector<double> tws;  // empty, or the TWS direction w_t [6] (with gamma_deg): epsilon_t too
  double gamma_deg = 180.0;
};
int run_gws(const Registry& registry, const GwsOptions& options);

int run_plugins(const Registry& registry, const std::string& name);

struct ViewOptions {
  std::string input, out, metric = "ss";  // a run folder or a table file; default out beside it
  long long pose = 0, gws_samples = 2000;
  unsigned long long seed = 0;
  bool table = false;
};
int run_view(const Registry& registry, const ViewOptions& options);

struct NewOptions {
  std::string kind, name, out;  // energy|optimizer|contact, the plugin's name, its folder (default NAME)
};
int run_new(const NewOptions& options);

}  // namespace cli
}  // namespace dexwrench
