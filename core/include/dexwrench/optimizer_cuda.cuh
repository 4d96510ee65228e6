// What the CUDA twins of the batched optimizers share (include from .cu files only;
// optimizer.greedy_gd and optimizer.bodex): the tangent group sizes as a kernel argument, a
// deterministic block sum, and one iteration captured in a CUDA graph and replayed.
//
//   IterationGraph graph(stream, use_graph, "optimizer.x (cuda)");
//   for (...) graph.step(iteration);  // iteration: a callable that only queues work on stream
#pragma once

#include <cuda_runtime.h>

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

// The sizes of the tangent groups, passed to kernels by value.
struct GroupSizes {
  static constexpr int kMax = 32;
  int count = 0;
  int size[kMax] = {};
};

inline GroupSizes group_sizes(const std::vector<TangentGroup>& groups, const std::string& who) {
  require(static_cast<int>(groups.size()) <= GroupSizes::kMax,
          who + ": at most " + std::to_string(GroupSizes::kMax) + " tangent groups");
  GroupSizes out;
  out.count = static_cast<int>(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) out.size[i] = groups[i].size;
  return out;
}

// Sum of x [n] by one block of kThreads threads (a power of two), in a fixed tree order so that
// it is deterministic; every thread of the block gets the result.
template <int kThreads>
__device__ double block_sum(const float* x, std::int64_t n) {
  __shared__ double partial[kThreads];
  double sum = 0;
  for (std::int64_t i = threadIdx.x; i < n; i += blockDim.x) sum += x[i];
  partial[threadIdx.x] = sum;
  __syncthreads();
  for (int stride = blockDim.x / 2; stride > 0; stride /= 2) {
    if (threadIdx.x < stride) partial[threadIdx.x] += partial[threadIdx.x + stride];
    __syncthreads();
  }
  return partial[0];
}

class IterationGraph {
 public:
  IterationGraph(cudaStream_t stream, bool enabled, std::string who)
      : stream_(stream), enabled_(enabled), who_(std::move(who)) {}
  ~IterationGraph() {
    if (exec_) cudaGraphExecDestroy(exec_);
  }
  IterationGraph(const IterationGraph&) = delete;
  IterationGraph& operator=(const IterationGraph&) = delete;

  // Runs one iteration. The first runs directly, so that CUDA (which loads modules lazily)
  // has loaded every kernel before the capture; it is then captured, and later calls replay
  // the graph. A failure while capturing ends the capture before the error travels on, so
  // that the stream stays usable.
  template <class F>
  void step(F&& iteration) {
    if (exec_) {
      check(cudaGraphLaunch(exec_, stream_), "graph launch");
      return;
    }
    iteration();
    if (!enabled_) return;
    cudaGraph_t captured = nullptr;
    check(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal), "begin capture");
    try {
      iteration();
    } catch (...) {
      if (cudaStreamEndCapture(stream_, &captured) == cudaSuccess && captured) cudaGraphDestroy(captured);
      cudaGetLastError();
      throw;
    }
    check(cudaStreamEndCapture(stream_, &captured), "end capture");
    const cudaError_t status = cudaGraphInstantiate(&exec_, captured, 0);
    cudaGraphDestroy(captured);
    check(status, "instantiate graph");
  }

 private:
  void check(cudaError_t status, const char* what) const {
    if (status != cudaSuccess) throw Error(who_ + ": " + what + ": " + cudaGetErrorString(status));
  }

  cudaStream_t stream_;
  bool enabled_;
  std::string who_;
  cudaGraphExec_t exec_ = nullptr;
};

}  // namespace dexwrench
