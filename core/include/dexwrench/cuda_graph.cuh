// One optimizer iteration captured in a CUDA graph and replayed (include from .cu files
// only; optimizer.greedy_gd and optimizer.bodex).
//
//   IterationGraph graph(stream, use_graph, "optimizer.x (cuda)");
//   for (...) graph.step(iteration);  // iteration: a callable that only queues work on stream
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "dexwrench/error.h"

namespace dexwrench {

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
