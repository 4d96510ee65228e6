// The CUDA backend's device buffers and timing (built only with CUDA).
#include <cuda_runtime.h>

#include <algorithm>
#include <string>
#include <vector>

#include "dexwrench/cuda.h"
#include "dexwrench/error.h"

namespace dexwrench {
namespace {

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess)
    throw Error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(status));
}

template <class T>
struct DeviceArray {
  T* data = nullptr;
  std::size_t size = 0;
  void resize(std::size_t n) {
    if (n <= size) return;
    if (data) cudaFree(data);
    data = nullptr;
    check(cudaMalloc(&data, n * sizeof(T)), "cudaMalloc");
    size = n;
  }
  ~DeviceArray() {
    if (data) cudaFree(data);
  }
};

}  // namespace

bool cuda_available() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

std::string cuda_device_description() {
  int count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  if (status != cudaSuccess || count == 0)
    return std::string("no CUDA device (") + cudaGetErrorString(status) + ")";
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  return prop.name;
}

struct CudaGws::Impl {
  std::int64_t K = 0, max_batch = 1;
  DeviceArray<float> u, w, p, n;
  cudaStream_t stream = nullptr;
};

CudaGws::CudaGws(const Directions& u, std::int64_t max_batch) : impl_(std::make_unique<Impl>()) {
  if (!cuda_available()) throw Error("backend cuda: " + cuda_device_description());
  impl_->K = u.count;
  impl_->max_batch = max_batch;
  check(cudaStreamCreate(&impl_->stream), "cudaStreamCreate");
  impl_->u.resize(u.values.size());
  check(cudaMemcpy(impl_->u.data, u.values.data(), u.values.size() * sizeof(float),
                   cudaMemcpyHostToDevice),
        "upload directions");
  impl_->w.resize(6 * static_cast<std::size_t>(u.count * max_batch));
}

CudaGws::~CudaGws() {
  if (impl_ && impl_->stream) cudaStreamDestroy(impl_->stream);
}

namespace {

SupportArgs<float> upload(CudaGws::Impl& impl, const float* p, const float* n, int m) {
  impl.p.resize(3 * m);
  impl.n.resize(3 * m);
  check(cudaMemcpy(impl.p.data, p, 3 * m * sizeof(float), cudaMemcpyHostToDevice), "upload points");
  check(cudaMemcpy(impl.n.data, n, 3 * m * sizeof(float), cudaMemcpyHostToDevice), "upload normals");
  SupportArgs<float> args;
  args.m = m;
  args.p = impl.p.data;
  args.n = impl.n.data;
  args.u = impl.u.data;
  args.K = impl.K;
  args.w = impl.w.data;
  return args;
}

void launch(const ContactModel& model, const Friction& friction, const SupportArgs<float>& args,
            cudaStream_t stream) {
  if (!model.support_cuda(friction, args, stream))
    throw Error("backend cuda: this contact model was built without CUDA");
}

}  // namespace

void CudaGws::estimate(const ContactModel& model, const Friction& friction, const float* p,
                       const float* n, int m, float* w_host) {
  model.check(friction);
  const SupportArgs<float> args = upload(*impl_, p, n, m);
  launch(model, friction, args, impl_->stream);
  check(cudaMemcpyAsync(w_host, impl_->w.data, 6 * impl_->K * sizeof(float), cudaMemcpyDeviceToHost,
                        impl_->stream),
        "download points");
  check(cudaStreamSynchronize(impl_->stream), "support kernel");
}

double CudaGws::time_support_ms(const ContactModel& model, const Friction& friction, const float* p,
                                const float* n, int m, int repeats) {
  model.check(friction);
  const SupportArgs<float> args = upload(*impl_, p, n, m);
  cudaEvent_t begin, end;
  check(cudaEventCreate(&begin), "cudaEventCreate");
  check(cudaEventCreate(&end), "cudaEventCreate");
  for (int i = 0; i < 3; ++i) launch(model, friction, args, impl_->stream);  // warm up
  check(cudaStreamSynchronize(impl_->stream), "warm-up");
  std::vector<float> times;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    cudaEventRecord(begin, impl_->stream);
    launch(model, friction, args, impl_->stream);
    cudaEventRecord(end, impl_->stream);
    check(cudaEventSynchronize(end), "support kernel");
    float ms = 0;
    cudaEventElapsedTime(&ms, begin, end);
    times.push_back(ms);
  }
  cudaEventDestroy(begin);
  cudaEventDestroy(end);
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

}  // namespace dexwrench
