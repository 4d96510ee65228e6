// Benchmark of energy.bodex_qp: time of one batched evaluation (cost and gradient: B poses x
// W wrenches QPs) on the CPU and on the GPU, side by side in one run.
//
//   dexwrench_bench_bodex_qp [--batch 100,1000,10000] [--m 5] [--repeats 5] [--json OUT.json]
//
// Contacts are random points on a sphere of radius 4 cm with inward normals; the wrench set is
// BODex's force closure (W = 6) with its Shadow pressure constraints. CPU: median wall time of
// `evaluate` (OpenMP over poses: OMP_NUM_THREADS sets the threads). GPU: median wall time of
// `evaluate_cuda` and a stream synchronize, the batch already on the device.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../../core/src/test_hand.h"
#include "bodex_qp.h"
#include "bodex_qp_device_case.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/gws.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/random.h"
#include "dexwrench/task.h"
#include "pcf.h"

using namespace dexwrench;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double seconds_of(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long long> batches = {100, 1000, 10000};
  int m = 5, repeats = 5;
  std::string json_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--batch") {
      batches.clear();
      std::stringstream in(value);
      std::string item;
      while (std::getline(in, item, ',')) batches.push_back(std::stoll(item));
    } else if (key == "--m") {
      m = std::stoi(value);
    } else if (key == "--repeats") {
      repeats = std::stoi(value);
    } else if (key == "--json") {
      json_path = value;
    } else {
      std::fprintf(stderr, "usage: %s [--batch B1,B2] [--m M] [--repeats R] [--json OUT]\n", argv[0]);
      return 2;
    }
  }
  HandModel hand = testing::make_test_hand();
  hand.fingers.push_back({"middle", 2, {0.0, 0.0, 0.01}, 0.009});
  hand.fingers.push_back({"ring", 4, {0.0, 0.0, 0.01}, 0.006});
  hand.fingers.push_back({"little", 4, {0.0, 0.01, 0.01}, 0.006});
  const Kinematics kinematics(hand);
  std::vector<int> fingers;
  for (int i = 0; i < m; ++i) fingers.push_back(i);
  const TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0}, 180);
  const PcfModel contact(15 * 3.141592653589793 / 180);
  const Directions directions = sample_directions(8, 1);
  const SynthesisSetup setup{hand, kinematics, fingers, tws, Friction{0.5, 0.0}, contact, directions, true};
  const Config config = Config::parse(nlohmann::json{{"length", 0.05}}, BodexQpEnergy::keys(), "bench");
  BodexQpEnergy energy(config);
  energy.prepare(setup);
  const bool gpu = cuda_available();
  std::printf("energy.bodex_qp, m = %d, W = %zu wrenches, %s\n", m, energy.wrenches().size() / 6,
              gpu ? cuda_device_description().c_str() : "no CUDA device");
  std::printf("| poses | QPs | CPU (ms) | GPU (ms) | CPU / GPU |\n| --- | --- | --- | --- | --- |\n");
  nlohmann::json rows = nlohmann::json::array();
  for (const long long B : batches) {
    std::vector<double> p, n;
    Rng rng(7);
    for (long long b = 0; b < B; ++b)
      for (int i = 0; i < m; ++i) {
        double v[3], len = 0;
        for (double& x : v) {
          x = rng.normal();
          len += x * x;
        }
        len = std::sqrt(len);
        for (int c = 0; c < 3; ++c) {
          p.push_back(static_cast<float>(0.04 * v[c] / len));
          n.push_back(static_cast<float>(-v[c] / len));
        }
      }
    PoseBatch poses;
    poses.batch = B;
    poses.contacts = m;
    poses.surface_points = p.data();
    poses.surface_normals = n.data();
    std::vector<double> cost(B), gp(p.size()), gn(n.size());
    PoseBatchGradient gradient;
    gradient.surface_points = gp.data();
    gradient.surface_normals = gn.data();
    std::vector<double> cpu;
    for (int r = 0; r < repeats; ++r) cpu.push_back(seconds_of([&] { energy.evaluate(poses, cost.data(), &gradient); }));
    double gpu_time = 0;
    if (gpu) {
      energy.prepare_cuda(setup, B);
      bodex::DeviceCase device(p, n, m, B);
      DeviceStream stream;
      energy.evaluate_cuda(device.poses, device.cost.data(), &device.gradient, stream.get());  // warm-up
      stream.synchronize();
      std::vector<double> times;
      for (int r = 0; r < repeats; ++r)
        times.push_back(seconds_of([&] {
          energy.evaluate_cuda(device.poses, device.cost.data(), &device.gradient, stream.get());
          stream.synchronize();
        }));
      gpu_time = median(times);
    }
    const double cpu_time = median(cpu);
    std::printf("| %lld | %lld | %.2f | %s | %s |\n", B, B * static_cast<long long>(energy.wrenches().size() / 6),
                1e3 * cpu_time, gpu ? std::to_string(1e3 * gpu_time).c_str() : "-",
                gpu ? std::to_string(cpu_time / gpu_time).c_str() : "-");
    rows.push_back({{"poses", B}, {"cpu_seconds", cpu_time}, {"gpu_seconds", gpu ? nlohmann::json(gpu_time) : nlohmann::json()}});
  }
  if (!json_path.empty()) {
    std::ofstream(json_path + ".tmp") << nlohmann::json{{"benchmark", "energy.bodex_qp"}, {"m", m}, {"rows", rows}}.dump(2);
    std::rename((json_path + ".tmp").c_str(), json_path.c_str());
  }
  return 0;
}
