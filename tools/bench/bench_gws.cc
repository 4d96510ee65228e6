// Benchmark of the GWS boundary estimator: time per case of ours on the CPU and on
// the GPU and of the discretization baseline, measured side by side in one run.
//
//   dexwrench_bench_gws [--m 5,7] [--K 1000,...,1000000] [--repeats 20] [--baseline-d 4]
//                       [--baseline-cases 3] [--mu 0.5] [--json OUT.json]
//
// Contacts are random points on a sphere of radius 5 cm with inward normals (the
// estimator's cost does not depend on where they are). CPU time is the median wall
// time of `estimate_gws` (normalization, support mapping on all cores, epsilon);
// GPU time is the median CUDA-event time of the support kernel with the directions
// already on the device. Direction sampling is done once, outside the timings.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dexwrench/cuda.h"
#include "dexwrench/gws.h"
#include "dexwrench/gws_method.h"
#include "dexwrench/io.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"

using namespace dexwrench;

namespace {

std::vector<long long> parse_list(const std::string& text) {
  std::vector<long long> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(static_cast<long long>(std::stod(item)));
  return values;
}

double median(std::vector<double> xs) {
  std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
  return xs[xs.size() / 2];
}

// m random contacts on a sphere of radius 5 cm, normals pointing to its centre.
void random_contacts(int m, std::uint64_t seed, std::vector<double>& p, std::vector<double>& n) {
  Rng rng(seed);
  p.resize(3 * m);
  n.resize(3 * m);
  for (int i = 0; i < m; ++i) {
    double x[3], len = 0;
    for (double& xi : x) {
      xi = rng.normal();
      len += xi * xi;
    }
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) {
      p[3 * i + c] = 0.05 * x[c] / len;
      n[3 * i + c] = -x[c] / len;
    }
  }
}

template <class F>
double time_ms(F&& f, int repeats) {
  f();  // warm up
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  return median(times);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long long> ms = {5, 7}, Ks = {1000, 10000, 100000, 1000000};
  int repeats = 20, baseline_cases = 3;
  long long baseline_d = 4;
  double mu = 0.5, delta_deg = 15;
  std::string json_out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--m") ms = parse_list(value);
    else if (flag == "--K") Ks = parse_list(value);
    else if (flag == "--repeats") repeats = std::stoi(value);
    else if (flag == "--baseline-d") baseline_d = std::stoll(value);
    else if (flag == "--baseline-cases") baseline_cases = std::stoi(value);
    else if (flag == "--mu") mu = std::stod(value);
    else if (flag == "--delta") delta_deg = std::stod(value);
    else if (flag == "--json") json_out = value;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }

  Registry registry;
  load_plugins(registry, default_plugin_dirs());
  nlohmann::json pcf_block = {{"type", "contact.pcf"}, {"delta_deg", delta_deg}};
  const auto model = registry.create<ContactModel>(pcf_block, "bench: contact");
  const Friction friction{mu, 0.0};
  const bool gpu = cuda_available();
  const bool have_baseline = registry.find("gws.discretized") != nullptr;

  std::printf("# GWS estimator benchmark: PCF, mu = %g, delta = %g deg, %d repeats (medians)\n", mu,
              delta_deg, repeats);
  std::printf("# CPU threads: %s; GPU: %s\n", std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "all cores",
              cuda_device_description().c_str());
  nlohmann::json rows = nlohmann::json::array();

  for (long long m : ms) {
    std::vector<double> p, n;
    random_contacts(static_cast<int>(m), 7 + m, p, n);

    // The baseline once per m (its cost does not depend on K).
    double baseline_ms = NAN;
    if (have_baseline && baseline_cases > 0) {
      nlohmann::json block = {{"type", "gws.discretized"}, {"edges", baseline_d}};
      try {
        const auto baseline = registry.create<GwsMethod>(block, "bench: baseline");
        std::vector<double> times;
        for (int c = 0; c < baseline_cases; ++c) {
          std::vector<double> bp, bn;
          random_contacts(static_cast<int>(m), 100 + c, bp, bn);
          const auto start = std::chrono::steady_clock::now();
          baseline->estimate(bp.data(), bn.data(), static_cast<int>(m), friction);
          times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        baseline_ms = median(times);
      } catch (const Error& e) {
        std::printf("# baseline m=%lld skipped: %s\n", m, e.what());
      }
    }

    std::printf("\n%-3s %-9s %12s %12s %12s %14s %16s\n", "m", "K", "cpu_ms", "gpu_ms", "cpu/gpu",
                "baseline_ms", "baseline/cpu");
    for (long long K : Ks) {
      const Directions u = sample_directions(K, 0);
      const double cpu_ms = time_ms(
          [&] { estimate_gws(*model, friction, u, p.data(), n.data(), static_cast<int>(m), true); },
          repeats);
      double gpu_ms = NAN;
      if (gpu) {
        const Normalization frame = normalization_of(p.data(), static_cast<int>(m), true);
        std::vector<double> pn(3 * m);
        apply_normalization(frame, p.data(), static_cast<int>(m), pn.data());
        std::vector<float> pf(pn.begin(), pn.end()), nf(n.begin(), n.end());
        CudaGws cuda(u);
        gpu_ms = cuda.time_support_ms(*model, friction, pf.data(), nf.data(), static_cast<int>(m),
                                      std::max(repeats, 50));
      }
      std::printf("%-3lld %-9lld %12.4f %12.5f %12.1f %14.1f %16.0f\n", m, K, cpu_ms, gpu_ms,
                  cpu_ms / gpu_ms, baseline_ms, baseline_ms / cpu_ms);
      rows.push_back({{"m", m}, {"K", K}, {"cpu_ms", cpu_ms}, {"gpu_ms", gpu ? gpu_ms : -1.0},
                      {"baseline_d", baseline_d}, {"baseline_ms", std::isnan(baseline_ms) ? -1.0 : baseline_ms}});
    }
  }
  if (!json_out.empty()) {
    nlohmann::json doc = {{"gpu", cuda_device_description()}, {"mu", mu}, {"delta_deg", delta_deg},
                          {"rows", rows}};
    write_file_atomic(json_out, doc.dump(2) + "\n");
  }
  return 0;
}
