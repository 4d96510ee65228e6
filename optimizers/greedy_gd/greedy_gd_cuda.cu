// The CUDA twin of GreedyGd::minimize: the same iteration, every stage a kernel, the
// iteration captured once in a CUDA graph and replayed; the host only looks every
// kProgressEvery iterations (progress, patience).
#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dexwrench/optimizer_cuda.cuh"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "greedy_gd.h"

namespace dexwrench {
namespace {

constexpr int kThreads = 128;
constexpr std::int64_t kProgressEvery = 10;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess) throw Error(std::string("optimizer.greedy_gd (cuda): ") + what + ": " + cudaGetErrorString(status));
}

// Iteration bookkeeping that lives on the device, so that a replayed graph advances it.
struct LoopState {
  long long iteration;  // of the iteration now running
  float scale;          // step decay so far
  int reset;            // this iteration decays the step: every pose searches again
  int improved;         // some pose improved in this iteration
  long long idle;       // iterations in a row without improvement
  long long stopped_at; // patience ran out after this iteration (0: running); later ones change nothing
};

__global__ void begin_iteration(LoopState* state, float decay, long long decay_every) {
  LoopState& s = *state;
  if (s.stopped_at) return;
  s.iteration += 1;
  s.reset = decay_every > 0 && s.iteration > 1 && (s.iteration - 1) % decay_every == 0 && decay != 1.0f;
  if (s.reset) s.scale *= decay;
  s.improved = 0;
}

// direction = grad normalized per group; candidate s steps -scale * multiplier[s] * base.
__global__ void candidate_steps(const LoopState* state, GroupSizes groups, bool normalize, const float* grad,
                                const float* base, const float* multipliers, int S, std::int64_t B, int T,
                                unsigned char* searching, float* delta) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= B) return;
  if (state->reset) searching[b] = 1;
  const float* g = grad + T * b;
  int start = 0;
  for (int group = 0; group < groups.count; ++group) {
    const int end = start + groups.size[group];
    float norm2 = 0;
    for (int k = start; k < end; ++k) norm2 += g[k] * g[k];
    const float scale = !normalize ? 1.0f : (norm2 > 0 ? 1.0f / sqrtf(norm2) : 0.0f);
    for (int s = 0; s < S; ++s) {
      const float factor = -state->scale * multipliers[s];
      float* d = delta + (s * B + b) * T;
      for (int k = start; k < end; ++k) d[k] = factor * base[k] * (scale * g[k]);
    }
    start = end;
  }
}

// Per pose keep the best candidate if it lowers the cost (NaN never wins).
__global__ void keep_best(LoopState* state, bool monotone, const float* candidate_q, const float* candidate_cost,
                          int S, std::int64_t B, int D, unsigned char* searching, float* cost, float* q) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= B || !searching[b] || state->stopped_at) return;
  const float current = cost[b];
  float best_cost = monotone && !isnan(current) ? current : INFINITY;
  int best = -1;
  for (int s = 0; s < S; ++s) {
    const float c = candidate_cost[s * B + b];
    if (c < best_cost) {
      best_cost = c;
      best = s;
    }
  }
  if (best < 0) {
    searching[b] = 0;
    return;
  }
  const float* from = candidate_q + (best * B + b) * D;
  for (int i = 0; i < D; ++i) q[D * b + i] = from[i];
  if (best_cost < current || isnan(current)) state->improved = 1;
  cost[b] = best_cost;
}

// mean_cost[iteration] = mean of cost [B] (one block, fixed order); idle count; the stop
// latched once no pose improved for `patience` iterations, as the CPU twin stops.
__global__ void record_mean(LoopState* state, const float* cost, std::int64_t B, double* mean_cost,
                            long long patience) {
  const double sum = block_sum<kThreads>(cost, B);
  if (threadIdx.x == 0 && !state->stopped_at) {
    mean_cost[state->iteration] = B > 0 ? sum / static_cast<double>(B) : 0.0;
    state->idle = state->improved ? 0 : state->idle + 1;
    if (patience > 0 && state->idle >= patience) state->stopped_at = state->iteration;
  }
}

}  // namespace

OptimizerReport minimize_greedy_cuda(const GreedyGdOptions& o, const std::vector<double>& base_steps,
                                     const std::vector<TangentGroup>& tangent_groups, DeviceBatchProblem& problem,
                                     float* q, const ProgressCallback& on_progress) {
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  const int S = static_cast<int>(o.multipliers.size());
  const GroupSizes groups = group_sizes(tangent_groups, "optimizer.greedy_gd (cuda)");
  cudaStream_t stream = static_cast<cudaStream_t>(problem.stream());

  // Every buffer once.
  problem.reserve(S * B);
  DeviceArray<float> cost(B), grad(B * T), delta(S * B * T), candidate_q(S * B * D), candidate_cost(S * B);
  DeviceArray<float> base(T), multipliers(S);
  DeviceArray<unsigned char> searching(B);
  DeviceArray<double> mean_cost(o.iterations + 1);
  DeviceArray<LoopState> state(1);
  base.upload(std::vector<float>(base_steps.begin(), base_steps.end()));
  multipliers.upload(std::vector<float>(o.multipliers.begin(), o.multipliers.end()));
  const LoopState start{0, 1.0f, 0, 0, 0, 0};
  state.upload(&start, 1);
  check(cudaMemsetAsync(searching.data(), 1, B, stream), "memset");

  OptimizerReport report;
  Termination why = Termination::kIterationLimit;
  report.message = std::to_string(o.iterations) + " iterations";
  problem.evaluate(q, B, cost.data(), grad.data());
  report.evaluations += B;
  report.calls += 1;
  std::vector<float> host_cost(B);
  check(cudaMemcpyAsync(host_cost.data(), cost.data(), B * sizeof(float), cudaMemcpyDeviceToHost, stream), "download");
  check(cudaStreamSynchronize(stream), "first evaluation");
  double first = 0;
  for (float c : host_cost) first += c;
  report.mean_cost.push_back(B > 0 ? first / static_cast<double>(B) : 0.0);

  // One iteration: steps, S retractions, one batched cost evaluation of all candidates,
  // selection, then the gradient at the poses kept.
  const auto iteration = [&] {
    begin_iteration<<<1, 1, 0, stream>>>(state.data(), static_cast<float>(o.decay), o.decay_every);
    candidate_steps<<<blocks_for(B), kThreads, 0, stream>>>(state.data(), groups, o.normalize, grad.data(),
                                                            base.data(), multipliers.data(), S, B, T,
                                                            searching.data(), delta.data());
    for (int s = 0; s < S; ++s) problem.retract(q, delta.data() + s * B * T, candidate_q.data() + s * B * D, B);
    problem.evaluate(candidate_q.data(), S * B, candidate_cost.data(), nullptr);
    keep_best<<<blocks_for(B), kThreads, 0, stream>>>(state.data(), o.monotone, candidate_q.data(),
                                                      candidate_cost.data(), S, B, D, searching.data(),
                                                      cost.data(), q);
    problem.evaluate(q, B, cost.data(), grad.data());
    record_mean<<<1, kThreads, 0, stream>>>(state.data(), cost.data(), B, mean_cost.data(), o.patience);
    check(cudaGetLastError(), "iteration kernels");
  };

  // One iteration run directly, then captured and replayed (dexwrench/optimizer_cuda.cuh).
  IterationGraph graph(stream, o.cuda_graph, "optimizer.greedy_gd (cuda)");

  std::int64_t done = 0;
  while (done < o.iterations) {
    const std::int64_t chunk = std::min(kProgressEvery - done % kProgressEvery, o.iterations - done);
    for (std::int64_t i = 0; i < chunk; ++i) {
      graph.step(iteration);
    }
    done += chunk;
    // The host looks: progress and patience.
    LoopState now{};
    double mean = 0;
    check(cudaMemcpyAsync(&now, state.data(), sizeof(LoopState), cudaMemcpyDeviceToHost, stream), "download");
    check(cudaStreamSynchronize(stream), "iterations");
    if (now.stopped_at) done = now.stopped_at;  // the iterations after it changed nothing
    check(cudaMemcpy(&mean, mean_cost.data() + done, sizeof(double), cudaMemcpyDeviceToHost), "download");
    if (on_progress) on_progress({done, o.iterations, mean, nullptr, q});
    if (now.stopped_at) {
      why = Termination::kNoProgress;
      report.message = "no pose improved for " + std::to_string(o.patience) + " iterations (stopped after " +
                           std::to_string(done) + ")";
      break;
    }
  }
  report.evaluations += done * (S + 1) * B;
  report.calls += done * (S + 1);
  report.iterations = done;
  std::vector<double> means(done + 1);
  check(cudaMemcpy(means.data(), mean_cost.data(), (done + 1) * sizeof(double), cudaMemcpyDeviceToHost), "download");
  for (std::int64_t i = 1; i <= done; ++i) report.mean_cost.push_back(means[i]);
  report.tally(why, B);  // the batch stops together
  return report;
}

}  // namespace dexwrench
