// The CUDA twin of BodexOptimizer::minimize: the same step, every stage a kernel on one
// stream, one iteration captured in a CUDA graph and replayed; the decay lives on the
// device so that a replayed graph advances it. The host looks every kProgressEvery steps.
#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bodex_optimizer.h"
#include "dexwrench/optimizer_cuda.cuh"
#include "dexwrench/device.h"
#include "dexwrench/error.h"

namespace dexwrench {
namespace {

constexpr int kThreads = 128;
constexpr std::int64_t kProgressEvery = 10;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess) throw Error(std::string("optimizer.bodex (cuda): ") + what + ": " + cudaGetErrorString(status));
}

// step k = (*counter) + 1; buffer = (momentum * buffer - unit grad) / 2; delta = scale * base * buffer.
__global__ void momentum_step(const long long* counter, GroupSizes groups, bool normalize, float momentum, float decay,
                              long long decay_every, const float* grad, const float* base, std::int64_t B, int T,
                              float* buffer, float* delta) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= B) return;
  const long long k = *counter + 1;
  const float scale = decay_every > 0 ? powf(decay, static_cast<float>(k / decay_every)) : 1.0f;
  const float* g = grad + T * b;
  int start = 0;
  for (int group = 0; group < groups.count; ++group) {
    const int end = start + groups.size[group];
    float norm2 = 0;
    for (int j = start; j < end; ++j) norm2 += g[j] * g[j];
    const float unit = !normalize ? 1.0f : (norm2 > 0 ? 1.0f / sqrtf(norm2) : 0.0f);
    for (int j = start; j < end; ++j) {
      float& m = buffer[T * b + j];
      m = (momentum * m - unit * g[j]) / 2;
      delta[T * b + j] = scale * base[j] * m;
    }
    start = end;
  }
}

__global__ void copy_poses(const float* from, std::int64_t n, float* to) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) to[i] = from[i];
}

// mean_cost[k] (one block, fixed order), then the counter advances.
__global__ void record_mean(long long* counter, const float* cost, std::int64_t B, double* mean_cost) {
  const double sum = block_sum<kThreads>(cost, B);
  if (threadIdx.x == 0) {
    *counter += 1;
    mean_cost[*counter] = B > 0 ? sum / static_cast<double>(B) : 0.0;
  }
}

}  // namespace

OptimizerReport minimize_bodex_cuda(const BodexOptions& o, const std::vector<double>& base_steps,
                                    const std::vector<TangentGroup>& tangent_groups, DeviceBatchProblem& problem,
                                    float* q, const ProgressCallback& on_progress) {
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  const GroupSizes groups = group_sizes(tangent_groups, "optimizer.bodex (cuda)");
  cudaStream_t stream = static_cast<cudaStream_t>(problem.stream());
  const std::int64_t steps = o.iterations - 1;

  problem.reserve(B);
  DeviceArray<float> cost(B), grad(B * T), buffer(B * T), delta(B * T), next(B * D), base(T);
  DeviceArray<double> mean_cost(steps + 1);
  DeviceArray<long long> counter(1);
  base.upload(std::vector<float>(base_steps.begin(), base_steps.end()));
  const long long zero = 0;
  counter.upload(&zero, 1);
  check(cudaMemsetAsync(buffer.data(), 0, B * T * sizeof(float), stream), "memset");

  OptimizerReport report;
  problem.evaluate(q, B, cost.data(), grad.data());
  std::vector<float> host_cost(B);
  check(cudaMemcpyAsync(host_cost.data(), cost.data(), B * sizeof(float), cudaMemcpyDeviceToHost, stream), "download");
  check(cudaStreamSynchronize(stream), "first evaluation");
  double first = 0;
  for (float c : host_cost) first += c;
  report.mean_cost.push_back(B > 0 ? first / static_cast<double>(B) : 0.0);

  const auto iteration = [&] {
    momentum_step<<<blocks_for(B), kThreads, 0, stream>>>(counter.data(), groups, o.normalize,
                                                          static_cast<float>(o.momentum), static_cast<float>(o.decay),
                                                          o.decay_every, grad.data(), base.data(), B, T,
                                                          buffer.data(), delta.data());
    problem.retract(q, delta.data(), next.data(), B);
    copy_poses<<<blocks_for(B * D), kThreads, 0, stream>>>(next.data(), B * D, q);
    problem.evaluate(q, B, cost.data(), grad.data());
    record_mean<<<1, kThreads, 0, stream>>>(counter.data(), cost.data(), B, mean_cost.data());
    check(cudaGetLastError(), "iteration kernels");
  };

  // One iteration run directly, then captured and replayed (dexwrench/optimizer_cuda.cuh).
  IterationGraph graph(stream, o.cuda_graph, "optimizer.bodex (cuda)");

  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t chunk = std::min(kProgressEvery - done % kProgressEvery, steps - done);
    for (std::int64_t i = 0; i < chunk; ++i) {
      graph.step(iteration);
    }
    done += chunk;
    double mean = 0;
    check(cudaStreamSynchronize(stream), "iterations");
    check(cudaMemcpy(&mean, mean_cost.data() + done, sizeof(double), cudaMemcpyDeviceToHost), "download");
    if (on_progress) on_progress({done, steps, mean, nullptr, q});
  }
  report.evaluations = (done + 1) * B;
  report.calls = done + 1;
  report.iterations = done;
  std::vector<double> means(done + 1);
  check(cudaMemcpy(means.data(), mean_cost.data(), (done + 1) * sizeof(double), cudaMemcpyDeviceToHost), "download");
  for (std::int64_t i = 1; i <= done; ++i) report.mean_cost.push_back(means[i]);
  report.message = std::to_string(o.iterations) + " evaluations (" + std::to_string(steps) + " steps)";
  report.tally(Termination::kIterationLimit, B);
  return report;
}

}  // namespace dexwrench
