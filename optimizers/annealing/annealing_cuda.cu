// The CUDA twin of Annealing::minimize (annealing.cc): the same steps, with the poses, costs
// and gradients on the device, in float32.
//
// Design. The per-step bookkeeping is four small kernels of this file (the batch-shared
// running mean, the steps, the Metropolis test, keeping the accepted rows); the host keeps
// the schedules and the problem's random state. Each step the host downloads the accept mask
// and the costs (B bytes and B floats) and synchronizes once, because propose and settle run
// on the host with the host mask, before the next step's evaluation. We chose kernels over
// downloading every gradient and pose each step (about 1 MB a step at B = 2,000): on an
// H100 one evaluation of 2,000 poses takes about 0.15 ms, so those copies would cost as much
// as the evaluation and distort the time per grasp that issue 16 compares. The Metropolis
// test draws the CPU's numbers (metropolis_draw.h, the same bits on both), so the device
// decides as the CPU does up to the float rounding of the costs. No CUDA graph: the step
// size and temperature are kernel arguments that change, and the host waits every step.
#include <cuda_runtime.h>

#include <algorithm>
#include <string>
#include <vector>

#include "annealing.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/random.h"
#include "metropolis_draw.h"

namespace dexwrench {
namespace {

constexpr int kThreads = 128;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess)
    throw Error(std::string("optimizer.annealing (cuda): ") + what + ": " + cudaGetErrorString(status));
}

// ema[k] = mu * mean_b grad[b][k]^2 + (1 - mu) * ema[k]: one block per tangent coordinate k,
// summed in double in a fixed tree order (deterministic).
__global__ void running_mean(const float* grad, std::int64_t B, int T, double mu, double* ema) {
  __shared__ double partial[kThreads];
  const int k = blockIdx.x;
  double sum = 0;
  for (std::int64_t b = threadIdx.x; b < B; b += blockDim.x) {
    const double g = grad[b * T + k];
    sum += g * g;
  }
  partial[threadIdx.x] = sum;
  __syncthreads();
  for (int stride = blockDim.x / 2; stride > 0; stride /= 2) {
    if (threadIdx.x < stride) partial[threadIdx.x] += partial[threadIdx.x + stride];
    __syncthreads();
  }
  if (threadIdx.x == 0) ema[k] = mu * (partial[0] / static_cast<double>(B)) + (1 - mu) * ema[k];
}

// delta [B][T] = -s grad / (sqrt(ema) + epsilon), in double as the CPU, stored as float.
__global__ void rms_steps(const float* grad, const double* ema, std::int64_t B, int T, double s, double epsilon,
                          float* delta) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= B * T) return;
  delta[i] = static_cast<float>(-s * static_cast<double>(grad[i]) / (sqrt(ema[i % T]) + epsilon));
}

// Per pose: the Metropolis test of step t with the CPU's draw; an accepted pose takes the new
// pose, cost and gradient. accept [B]: the decisions, for the host's settle.
__global__ void metropolis(std::uint64_t seed, long long t, double temperature, const float* new_q,
                           const float* new_cost, const float* new_grad, std::int64_t B, int D, int T, float* q,
                           float* cost, float* grad, unsigned char* accept) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= B) return;
  const bool ok = metropolis_accepts(cost[b], new_cost[b], temperature, metropolis_uniform(seed, t, b));
  accept[b] = ok ? 1 : 0;
  if (!ok) return;
  cost[b] = new_cost[b];
  for (int i = 0; i < D; ++i) q[b * D + i] = new_q[b * D + i];
  for (int k = 0; k < T; ++k) grad[b * T + k] = new_grad[b * T + k];
}

}  // namespace

OptimizerReport minimize_annealing_cuda(const AnnealingOptions& o, DeviceBatchProblem& problem, float* q,
                                        const ProgressCallback& on_progress) {
  const std::int64_t B = problem.batch();
  const int D = problem.ambient_dim(), T = problem.tangent_dim();
  cudaStream_t stream = static_cast<cudaStream_t>(problem.stream());
  Resampling* resampling = problem.resampling();

  // Every buffer once.
  problem.reserve(B);
  DeviceArray<float> cost(B), grad(B * T), new_q(B * D), new_cost(B), new_grad(B * T), delta(B * T);
  DeviceArray<double> ema(T);
  DeviceArray<unsigned char> accept(B);
  check(cudaMemsetAsync(ema.data(), 0, T * sizeof(double), stream), "memset");  // all-zero bits: 0.0
  std::vector<float> host_cost(B);
  std::vector<unsigned char> host_accept(B);

  // The mean of the device's costs [B] (the stream synchronized), as mean_of on the CPU.
  const auto download_costs = [&] {
    check(cudaMemcpyAsync(host_cost.data(), cost.data(), B * sizeof(float), cudaMemcpyDeviceToHost, stream),
          "download");
    check(cudaStreamSynchronize(stream), "step");
    double sum = 0;
    for (const float c : host_cost) sum += c;
    return B > 0 ? sum / static_cast<double>(B) : 0.0;
  };

  OptimizerReport report;
  problem.evaluate(q, B, cost.data(), grad.data());
  report.evaluations += B;
  report.calls += 1;
  report.mean_cost.push_back(download_costs());
  std::int64_t accepted = 0;
  for (std::int64_t t = 0; t < o.iterations; ++t) {
    // try_step: the running mean, the step, the new pose; then new random state (on the host:
    // no evaluation is queued since the last synchronization).
    const double s = annealing_schedule(o.step_size, o.decay, t, o.step_period);
    if (B > 0) {
      running_mean<<<T, kThreads, 0, stream>>>(grad.data(), B, T, o.mu, ema.data());
      rms_steps<<<blocks_for(B * T), kThreads, 0, stream>>>(grad.data(), ema.data(), B, T, s, o.epsilon,
                                                             delta.data());
      check(cudaGetLastError(), "step kernels");
    }
    problem.retract(q, delta.data(), new_q.data(), B);
    if (resampling) resampling->propose(mix_seed(o.seed, static_cast<std::uint64_t>(t)), B);
    problem.evaluate(new_q.data(), B, new_cost.data(), new_grad.data());
    report.evaluations += B;
    report.calls += 1;
    // accept_step at the temperature after the step counter's increment.
    const double temperature = annealing_schedule(o.temperature, o.decay, t + 1, o.annealing_period);
    if (B > 0) {
      metropolis<<<blocks_for(B), kThreads, 0, stream>>>(o.seed, t, temperature, new_q.data(), new_cost.data(),
                                                         new_grad.data(), B, D, T, q, cost.data(), grad.data(),
                                                         accept.data());
      check(cudaGetLastError(), "metropolis kernel");
    }
    check(cudaMemcpyAsync(host_accept.data(), accept.data(), B, cudaMemcpyDeviceToHost, stream), "download");
    report.mean_cost.push_back(download_costs());
    accepted += std::count(host_accept.begin(), host_accept.end(), 1);
    if (resampling) resampling->settle(host_accept.data(), B);
    report.iterations = t + 1;
    if (on_progress && ((t + 1) % 10 == 0 || t + 1 == o.iterations))
      on_progress({t + 1, o.iterations, report.mean_cost.back(), nullptr, q});
  }
  report.tally(Termination::kIterationLimit, B);
  report.message = "annealing: " + std::to_string(o.iterations) + " steps, " + std::to_string(accepted) + " of " +
                   std::to_string(o.iterations * B) + " proposals accepted";
  return report;
}

}  // namespace dexwrench
